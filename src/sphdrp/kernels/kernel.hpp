#pragma once
// SPH smoothing kernels as immutable value types.
//
// A kernel is written in q = r/h as a shape w(q) kept apart from its normalisation:
//   W(r, h) = sigma_d / h^d * w(r/h),   dW/dr = sigma_d / h^(d+1) * w'(r/h),
// with support radius kappa*h (kappa = support_factor()). sigma_d makes the integral of W over
// its actual support equal to 1 in dimension d (a truncated kernel too), except for the named
// variant `cubic_eq4`, the paper's Eq. 4 taken literally, which integrates to 1.5.
//
// Kernel holds a shared pointer to an immutable shape, so copies are cheap, two kernels with
// different h coexist (h is an argument, never state), and shapes loaded from a file
// (design/kernel_file.hpp) are used exactly like the built-in ones.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sphdrp {

/// The polymorphic shape behind a Kernel. Implement it to add a kernel family.
class KernelShape {
 public:
  virtual ~KernelShape() = default;
  /// Registry name ("cubic", "quintic", ... or a file kernel's own name).
  [[nodiscard]] virtual std::string name() const = 0;
  /// kappa: the support radius is kappa*h.
  [[nodiscard]] virtual double support_factor() const = 0;
  /// Whether the shape is defined in dimension dim (1, 2 or 3).
  [[nodiscard]] virtual bool supports_dim(int dim) const = 0;
  /// w(q) for 0 <= q; zero for q >= kappa.
  [[nodiscard]] virtual double w(double q, int dim) const = 0;
  /// dw/dq; zero for q >= kappa.
  [[nodiscard]] virtual double dwdq(double q, int dim) const = 0;
  /// d^2w/dq^2; zero for q >= kappa (the kernel's Hessian, for the moving-particle analysis of
  /// sphdrp/wcsph: a background pressure acts through it).
  [[nodiscard]] virtual double d2wdq2(double q, int dim) const = 0;
  /// sigma_d in W = sigma_d/h^d w(r/h).
  [[nodiscard]] virtual double sigma(int dim) const = 0;
  /// sigma_d written as a formula, for listings ("10/(7 pi)").
  [[nodiscard]] virtual std::string sigma_text(int dim) const = 0;
  /// Where the formula comes from.
  [[nodiscard]] virtual std::string source() const = 0;
  /// The q = h/dx a designed kernel was optimised for; empty for built-in kernels.
  [[nodiscard]] virtual std::optional<double> design_q() const { return std::nullopt; }
  /// The lattice a designed kernel was optimised for; empty for built-in kernels.
  [[nodiscard]] virtual std::optional<std::string> design_lattice() const { return std::nullopt; }
  /// A fully discrete design's time integrator ("leapfrog", "rk4"); empty otherwise.
  [[nodiscard]] virtual std::optional<std::string> design_integrator() const { return std::nullopt; }
  /// A fully discrete design's Courant number C = c0 dt/dx; empty otherwise.
  [[nodiscard]] virtual std::optional<double> design_cfl() const { return std::nullopt; }
};

/// A smoothing kernel: a cheap, immutable value.
class Kernel {
 public:
  explicit Kernel(std::shared_ptr<const KernelShape> shape);

  [[nodiscard]] std::string name() const { return shape_->name(); }
  [[nodiscard]] double support_factor() const { return kappa_; }
  [[nodiscard]] double support_radius(double h) const { return kappa_ * h; }
  [[nodiscard]] bool supports_dim(int dim) const { return shape_->supports_dim(dim); }
  [[nodiscard]] std::string source() const { return shape_->source(); }
  [[nodiscard]] std::string sigma_text(int dim) const { return shape_->sigma_text(dim); }
  [[nodiscard]] std::optional<double> design_q() const { return shape_->design_q(); }
  [[nodiscard]] std::optional<std::string> design_lattice() const { return shape_->design_lattice(); }
  [[nodiscard]] std::optional<std::string> design_integrator() const { return shape_->design_integrator(); }
  [[nodiscard]] std::optional<double> design_cfl() const { return shape_->design_cfl(); }

  /// Shape w(q) and its derivative (unnormalised).
  [[nodiscard]] double w(double q, int dim) const { return shape_->w(q, dim); }
  [[nodiscard]] double dwdq(double q, int dim) const { return shape_->dwdq(q, dim); }
  [[nodiscard]] double d2wdq2(double q, int dim) const { return shape_->d2wdq2(q, dim); }
  /// Normalisation sigma_d. Throws sphdrp::invalid_input if dim is not supported.
  [[nodiscard]] double sigma(int dim) const;

  /// W(r, h) in dimension dim. Throws sphdrp::invalid_input for h <= 0 or unsupported dim.
  [[nodiscard]] double value(double r, double h, int dim) const;
  /// dW/dr (r, h) in dimension dim.
  [[nodiscard]] double derivative(double r, double h, int dim) const;
  /// d^2W/dr^2 (r, h) in dimension dim.
  [[nodiscard]] double second_derivative(double r, double h, int dim) const;

  [[nodiscard]] const KernelShape& shape() const { return *shape_; }

 private:
  std::shared_ptr<const KernelShape> shape_;
  double kappa_;
};

/// Names of the built-in kernels, in listing order.
[[nodiscard]] std::vector<std::string> builtin_kernel_names();

/// A built-in kernel by name. Throws sphdrp::invalid_input on "kernel" naming the valid names.
[[nodiscard]] Kernel builtin_kernel(std::string_view name);

/// A built-in kernel by name, or a kernel file (a name ending in ".json" or an existing path).
/// Throws sphdrp::invalid_input on "kernel" (unknown name, bad file).
[[nodiscard]] Kernel resolve_kernel(std::string_view name_or_path);

// ---- a kernel file run as designed ----------------------------------------------------------
// Every front end defaults to what a kernel file was designed for (its lattice, q and, for a fully
// discrete design, integrator and C); a value given explicitly that differs runs with one warning
// line, the same in every command and in Python.

/// Whether an explicit value departs from the design's (relative difference above 1e-12).
[[nodiscard]] bool differs_from_design(double given, double design);

/// The one-line warning "<what> = <given> differs from <what> = <design>, the <what> the kernel
/// file '<file>' was designed for".
[[nodiscard]] std::string off_design_warning(std::string_view what, std::string_view given, std::string_view design,
                                             std::string_view file);

/// Refuses a kernel file designed for another lattice than `used` (a built-in kernel passes):
/// throws invalid_input on "kernel" with "'<file>' was designed for the <design> lattice; <user> uses
/// the <used> lattice".
void require_design_lattice(const Kernel& kernel, std::string_view file, std::string_view used, std::string_view user);

}  // namespace sphdrp
