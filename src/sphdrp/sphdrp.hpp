#pragma once
// Umbrella header: the public surface of sphdrp::core.
#include "sphdrp/dispersion/deviating_point.hpp"
#include "sphdrp/dispersion/fully_discrete.hpp"
#include "sphdrp/dispersion/gradient_operator.hpp"
#include "sphdrp/dispersion/modified_wavenumber.hpp"
#include "sphdrp/dispersion/spectral_radius.hpp"
#include "sphdrp/dispersion/stencil.hpp"
#include "sphdrp/dispersion/sweep.hpp"
#include "sphdrp/dispersion/time_integrator.hpp"
#include "sphdrp/kernels/kernel.hpp"
#include "sphdrp/kernels/kernel_file.hpp"
#include "sphdrp/lattice/lattice.hpp"
