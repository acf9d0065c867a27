#pragma once
// The conventions of other SPH codes (PySPH, DualSPHysics, SPlisHSPlasH) beside sphdrp's, the
// conversion of a smoothing length between them, and the export of a kernel (built-in or a kernel
// file) as code those codes can use: `sphdrp kernels conventions|convert|export`.
//
// Smoothing length (docs/conventions.md, "Other SPH codes"): sphdrp's q = h/dx with the support
// radius kappa h.
//  - PySPH: particles are made with h = hdx dx and a kernel's support is radius_scale h, with
//    radius_scale = kappa for every kernel both codes have (and for an exported one): hdx = q.
//  - DualSPHysics: h = coefh sqrt(d dp^2) = coefh sqrt(d) dp (d = 2 or 3; dp the particle spacing),
//    or h = hdp dp; both its kernels (Cubic spline, Wendland) have support 2h as in sphdrp:
//    coefh = q / sqrt(d), hdp = q.
//  - SPlisHSPlasH: a kernel is given its support radius R itself (CubicKernel::setRadius(R)), and
//    the code fixes R = 4 particleRadius with particles 2 particleRadius apart, i.e. R = 2 dx:
//    R = kappa q dx, so its fixed choice is q = 2 / kappa.
//
// Export formats:
//  - pysph: a self-contained Python file (module math only) with one class in the form of PySPH's
//    kernels (pysph/base/kernels.py): Kernel(dim=D); attributes radius_scale, dim, fac; methods
//    kernel(xij, rij, h), dwdq(rij, h), gradient(xij, rij, h, grad), gradient_h(xij, rij, h) and
//    get_deltap(), with PySPH's argument names, defaults and conventions (xij = xi - xj, grad is
//    the gradient with respect to xi, zero for rij <= 1e-12), written in the plain scalar Python
//    PySPH's code generator translates. It evaluates the same arithmetic as sphdrp, in the same
//    order, so it agrees with `sphdrp kernels eval` to rounding.
//  - c: a self-contained C header (C99, C++ and CUDA): static inline functions w(q, dim),
//    dwdq(q, dim), sigma(dim), W(r, h, dim), dWdr(r, h, dim), the support factor and deltap as
//    macros; a kernel file's spline coefficients as literals of 17 significant digits.
//  - csv: the table q, w, dwdq of `sphdrp kernels eval` on n points of [0, kappa].

#include <optional>
#include <string>
#include <vector>

#include "sphdrp/api/document.hpp"
#include "sphdrp/common/fields.hpp"
#include "sphdrp/kernels/kernel.hpp"

namespace sphdrp::api {

// ---- conventions ----------------------------------------------------------------------------

struct KernelConventionsRequest {};

/// The conventions table: one row per built-in kernel (kappa; the class or kernel of the same
/// formula in PySPH, DualSPHysics and SPlisHSPlasH; how its normalisation differs), and each
/// code's definition of h as fields.
[[nodiscard]] Document kernel_conventions_document(const std::string& command_line);
[[nodiscard]] const FieldTable<KernelConventionsRequest>& kernel_conventions_fields();

// ---- conversion -----------------------------------------------------------------------------

struct KernelConvertRequest {
  std::string kernel = "cubic";          ///< built-in name or kernel file
  std::optional<int> dim;                ///< 1..3; default 2, or a kernel file's design dimension
  std::optional<double> q;               ///< sphdrp's h/dx
  std::optional<double> hdx;             ///< PySPH's h/dx
  std::optional<double> coefh;           ///< DualSPHysics's coefh (dim 2 or 3)
  std::optional<double> hdp;             ///< DualSPHysics's hdp = h/dp
  std::optional<double> support_radius;  ///< SPlisHSPlasH's support radius in units of dx
};

/// One smoothing length in every code's convention.
struct KernelConversion {
  std::string kernel;  ///< the kernel's name
  int dim = 2;
  double kappa = 2.0;
  std::string given;  ///< the field it was given as (q, hdx, coefh, hdp, support_radius) or "design q"
  double q = 0.0;
  double support_radius_dx = 0.0;  ///< kappa q
  std::string pysph_class;         ///< PySPH's class of the same formula, or "" (export it)
  double pysph_hdx = 0.0;
  double pysph_radius_scale = 0.0;
  std::string dualsphysics_kernel;           ///< "Cubic spline (Kernel=1)", "Wendland (Kernel=2)" or ""
  std::optional<double> dualsphysics_coefh;  ///< none in 1D (DualSPHysics runs 2D and 3D)
  double dualsphysics_hdp = 0.0;
  std::string splishsplash_kernel;  ///< "CubicKernel2D", ... or ""
  double splishsplash_support_radius_dx = 0.0;
  double splishsplash_support_radius_particle_radii = 0.0;  ///< 2 kappa q
  double splishsplash_default_q = 0.0;                      ///< 2 / kappa: its fixed R = 4 particleRadius
  std::vector<std::string> notes;                           ///< differences of normalisation, support
};

/// Exactly one of q, hdx, coefh, hdp, support_radius (a kernel file: none gives its design q);
/// each in (0, 1e6]; coefh needs dim 2 or 3. Throws invalid_input naming the field.
[[nodiscard]] KernelConversion kernel_convert(const KernelConvertRequest& req);
[[nodiscard]] Document kernel_convert_document(const KernelConversion& c, const std::string& command_line);
[[nodiscard]] const FieldTable<KernelConvertRequest>& kernel_convert_fields();

// ---- export ---------------------------------------------------------------------------------

struct KernelExportRequest {
  std::string kernel;      ///< built-in name or kernel file (required)
  std::string format;      ///< pysph | c | csv (required)
  std::string out;         ///< output file; empty: standard output
  std::string name;        ///< pysph: the class name; c: the prefix of every name; default from the kernel
  std::optional<int> dim;  ///< csv only: the dimension sampled
  std::optional<int> n;    ///< csv only: points on [0, kappa] (default 201)
};

struct KernelExport {
  std::string format;
  std::string name;  ///< the class name or C prefix (empty for csv)
  std::string text;  ///< the file's contents
};

/// Checks the request (before any output is touched) and makes the file's text.
[[nodiscard]] KernelExport kernel_export(const KernelExportRequest& req, const std::string& command_line);
[[nodiscard]] const FieldTable<KernelExportRequest>& kernel_export_fields();

/// The first inflection point of the shape w (the smallest q in (0, kappa) where w'' changes
/// sign; PySPH's get_deltap()), or none. Exact to rounding for the built-in shapes (w'' by
/// forward-mode differentiation of dw/dq) and for kernel files (the spline's own w'').
[[nodiscard]] std::optional<double> first_inflection(const Kernel& kernel, int dim);

}  // namespace sphdrp::api
