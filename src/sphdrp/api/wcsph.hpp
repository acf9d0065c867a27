#pragma once
// The request of `sphdrp wcsph` and the Document it produces (issue 12, items 1-2): the linear
// dispersion and damping of weakly-compressible SPH with moving particles on a lattice
// (sphdrp/wcsph/linear_wcsph.hpp; the derivation in src/sphdrp/wcsph/README.md), semi-discrete
// or through one time step of leapfrog, rk4 or verlet at a CFL number. Shared by
// apps/sphdrp/cmd_wcsph.cpp and the Python binding sphdrp.wcsph(), so both print the same doubles.
//
// Table `modes`: one row per k dx and physical mode (longitudinal; transverse in 2D; transverse
// and transverse2 in 3D; density with continuity density), columns kdx, mode, c_phase, c_group,
// growth_rate, unstable (and, with all_directions, the directions of the extremes).
//
// Every check throws sphdrp::invalid_input with one line naming the option and its range.

#include <optional>
#include <string>
#include <vector>

#include "sphdrp/api/analysis.hpp"
#include "sphdrp/api/document.hpp"
#include "sphdrp/common/fields.hpp"

namespace sphdrp::api {

struct WcsphRequest {
  OperatorRequest op = [] {
    OperatorRequest r;
    r.form = "acoustic";  // unused: the modes come from the full linear system
    return r;
  }();
  bool all_directions = false;
  double background_pressure = 0.0;  ///< R = P0 / (rho0 c0^2), in [-10, 10]
  std::string density = "continuity";
  std::string momentum = "symmetric";
  double alpha = 0.0;                     ///< [0, 10]
  double viscosity = 0.0;                 ///< nu / (c0 dx), [0, 100]
  std::optional<double> delta;            ///< [0, 10]; needs diffusion; default 0.1 with diffusion
  std::optional<std::string> diffusion;   ///< molteni | antuono (continuity density only)
  std::optional<std::string> integrator;  ///< leapfrog | rk4 | verlet; needs cfl
  std::optional<double> cfl;              ///< (0, 10]; needs integrator
  std::vector<double> kdx;                ///< each in (0, pi]; excludes n
  std::optional<int> n;                   ///< grid i pi / n, i = 1..n; default 100
};

/// Checks every option (ranges and relations); throws invalid_input naming the first bad one.
void validate(const WcsphRequest& req);

/// Runs the request and lays out its Document.
[[nodiscard]] Document wcsph(const WcsphRequest& req, const std::string& command_line);

/// The options of `sphdrp wcsph` (fields.hpp).
[[nodiscard]] const FieldTable<WcsphRequest>& wcsph_fields();

}  // namespace sphdrp::api
