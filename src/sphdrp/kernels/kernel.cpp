#include "sphdrp/kernels/kernel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/kernels/builtin.hpp"
#include "sphdrp/kernels/kernel_file.hpp"

namespace sphdrp {
namespace {

void check_dim(int dim) {
  if (dim < 1 || dim > 3) throw invalid_input("dim", fmt::format("{} is outside 1..3", dim));
}

std::string pick(int dim, const char* d1, const char* d2, const char* d3) { return dim == 1 ? d1 : dim == 2 ? d2 : d3; }

// Cubic spline M4 in Monaghan's form; see shapes::cubic_w.
class CubicShape final : public KernelShape {
 public:
  explicit CubicShape(bool literal_eq4) : literal_(literal_eq4) {}
  std::string name() const override { return literal_ ? "cubic_eq4" : "cubic"; }
  double support_factor() const override { return 2.0; }
  bool supports_dim(int dim) const override { return dim >= 1 && dim <= 3; }
  double w(double q, int) const override { return shapes::cubic_w(q); }
  double dwdq(double q, int) const override { return shapes::cubic_dwdq(q); }
  double d2wdq2(double q, int) const override { return shapes::cubic_d2wdq2(q); }
  double sigma(int dim) const override {
    check_dim(dim);
    if (literal_) {
      // Eq. 4 of the paper: Liu & Liu's constants 1, 15/(7 pi), 3/(2 pi) on Monaghan's shape.
      // Integrates to 1.5, not 1: kept to show the consequence.
      constexpr double s[] = {1.0, 15.0 / (7.0 * pi), 3.0 / (2.0 * pi)};
      return s[dim - 1];
    }
    // Monaghan (1992): 2/3, 10/(7 pi), 1/pi.
    constexpr double s[] = {2.0 / 3.0, 10.0 / (7.0 * pi), 1.0 / pi};
    return s[dim - 1];
  }
  std::string sigma_text(int dim) const override {
    check_dim(dim);
    if (literal_) return pick(dim, "1", "15/(7 pi)", "3/(2 pi)");
    return pick(dim, "2/3", "10/(7 pi)", "1/pi");
  }
  std::string source() const override {
    return literal_ ? "paper Eq. 4 taken literally: Monaghan shape with Liu & Liu constants (integral 1.5)"
                    : "Monaghan (1992), M4 B-spline";
  }

 private:
  bool literal_;
};

class QuinticShape final : public KernelShape {
 public:
  std::string name() const override { return "quintic"; }
  double support_factor() const override { return 3.0; }
  bool supports_dim(int dim) const override { return dim >= 1 && dim <= 3; }
  double w(double q, int) const override { return shapes::quintic_w(q); }
  double dwdq(double q, int) const override { return shapes::quintic_dwdq(q); }
  double d2wdq2(double q, int) const override { return shapes::quintic_d2wdq2(q); }
  double sigma(int dim) const override {
    check_dim(dim);
    // Morris (1996): 1/120, 7/(478 pi), 1/(120 pi) (the often copied 3D 3/(359 pi) is 0.28 % off).
    constexpr double s[] = {1.0 / 120.0, 7.0 / (478.0 * pi), 1.0 / (120.0 * pi)};
    return s[dim - 1];
  }
  std::string sigma_text(int dim) const override {
    check_dim(dim);
    return pick(dim, "1/120", "7/(478 pi)", "1/(120 pi)");
  }
  std::string source() const override { return "Morris (1996), M6 B-spline"; }
};

class WendlandShape final : public KernelShape {
 public:
  explicit WendlandShape(int order) : order_(order) {}
  std::string name() const override { return fmt::format("wendland_c{}", order_); }
  double support_factor() const override { return 2.0; }
  bool supports_dim(int dim) const override { return dim >= 1 && dim <= 3; }
  double w(double q, int dim) const override { return shapes::wendland_w(order_, dim == 1, q); }
  double dwdq(double q, int dim) const override { return shapes::wendland_dwdq(order_, dim == 1, q); }
  double d2wdq2(double q, int dim) const override { return shapes::wendland_d2wdq2(order_, dim == 1, q); }
  double sigma(int dim) const override {
    check_dim(dim);
    // Dehnen & Aly (2012) Table 1, rescaled to support 2h (docs/references.md).
    switch (order_) {
      case 2: {
        constexpr double s[] = {5.0 / 8.0, 7.0 / (4.0 * pi), 21.0 / (16.0 * pi)};
        return s[dim - 1];
      }
      case 4: {
        constexpr double s[] = {3.0 / 4.0, 9.0 / (4.0 * pi), 495.0 / (256.0 * pi)};
        return s[dim - 1];
      }
      default: {
        constexpr double s[] = {55.0 / 64.0, 39.0 / (14.0 * pi), 1365.0 / (512.0 * pi)};
        return s[dim - 1];
      }
    }
  }
  std::string sigma_text(int dim) const override {
    check_dim(dim);
    switch (order_) {
      case 2:
        return pick(dim, "5/8", "7/(4 pi)", "21/(16 pi)");
      case 4:
        return pick(dim, "3/4", "9/(4 pi)", "495/(256 pi)");
      default:
        return pick(dim, "55/64", "39/(14 pi)", "1365/(512 pi)");
    }
  }
  std::string source() const override {
    return fmt::format("Wendland (1995) C{}, Dehnen & Aly (2012); 1D form in 1D", order_);
  }

 private:
  int order_;
};

class GaussianShape final : public KernelShape {
 public:
  std::string name() const override { return "gaussian"; }
  double support_factor() const override { return 3.0; }
  bool supports_dim(int dim) const override { return dim >= 1 && dim <= 3; }
  double w(double q, int) const override { return shapes::gaussian_w(q); }
  double dwdq(double q, int) const override { return shapes::gaussian_dwdq(q); }
  double d2wdq2(double q, int) const override { return shapes::gaussian_d2wdq2(q); }
  double sigma(int dim) const override {
    check_dim(dim);
    // Renormalised over the truncated support q < R = 3:
    // 1D sqrt(pi) erf(R); 2D pi (1 - e^-R^2); 3D pi^1.5 erf(R) - 2 pi R e^-R^2.
    constexpr double R = 3.0;
    const double e = std::exp(-R * R);
    switch (dim) {
      case 1:
        return 1.0 / (std::sqrt(pi) * std::erf(R));
      case 2:
        return 1.0 / (pi * (1.0 - e));
      default:
        return 1.0 / (std::pow(pi, 1.5) * std::erf(R) - 2.0 * pi * R * e);
    }
  }
  std::string sigma_text(int dim) const override {
    check_dim(dim);
    return pick(dim, "1/(sqrt(pi) erf(3))", "1/(pi (1 - e^-9))", "1/(pi^1.5 erf(3) - 6 pi e^-9)");
  }
  std::string source() const override { return "Gaussian exp(-q^2) truncated at 3h, renormalised over its support"; }
};

}  // namespace

Kernel::Kernel(std::shared_ptr<const KernelShape> shape) : shape_(std::move(shape)) {
  if (!shape_) throw invalid_input("", "kernel: null shape");
  kappa_ = shape_->support_factor();
}

double Kernel::sigma(int dim) const {
  check_dim(dim);
  if (!shape_->supports_dim(dim))
    throw invalid_input("", fmt::format("dim: kernel '{}' is not defined in {}D", name(), dim));
  return shape_->sigma(dim);
}

double Kernel::value(double r, double h, int dim) const {
  if (!(h > 0.0) || !std::isfinite(h)) throw invalid_input("", fmt::format("h: {} must be finite and > 0", h));
  // Zero at and beyond kappa h exactly as the neighbour search sees it (r / h can round to
  // just below kappa at r = kappa h, which matters for the truncated Gaussian).
  const double s = sigma(dim);  // validates dim first
  if (std::abs(r) >= support_radius(h)) return 0.0;
  return s / std::pow(h, dim) * shape_->w(std::abs(r) / h, dim);
}

double Kernel::derivative(double r, double h, int dim) const {
  if (!(h > 0.0) || !std::isfinite(h)) throw invalid_input("", fmt::format("h: {} must be finite and > 0", h));
  const double s = sigma(dim);
  if (std::abs(r) >= support_radius(h)) return 0.0;  // see value()
  return s / std::pow(h, dim + 1) * shape_->dwdq(std::abs(r) / h, dim);
}

double Kernel::second_derivative(double r, double h, int dim) const {
  if (!(h > 0.0) || !std::isfinite(h)) throw invalid_input("", fmt::format("h: {} must be finite and > 0", h));
  const double s = sigma(dim);
  if (std::abs(r) >= support_radius(h)) return 0.0;  // see value()
  return s / std::pow(h, dim + 2) * shape_->d2wdq2(std::abs(r) / h, dim);
}

std::vector<std::string> builtin_kernel_names() {
  return {"cubic", "quintic", "wendland_c2", "wendland_c4", "wendland_c6", "gaussian", "cubic_eq4"};
}

Kernel builtin_kernel(std::string_view name) {
  if (name == "cubic") return Kernel(std::make_shared<CubicShape>(false));
  if (name == "cubic_eq4") return Kernel(std::make_shared<CubicShape>(true));
  if (name == "quintic") return Kernel(std::make_shared<QuinticShape>());
  if (name == "wendland_c2") return Kernel(std::make_shared<WendlandShape>(2));
  if (name == "wendland_c4") return Kernel(std::make_shared<WendlandShape>(4));
  if (name == "wendland_c6") return Kernel(std::make_shared<WendlandShape>(6));
  if (name == "gaussian") return Kernel(std::make_shared<GaussianShape>());
  throw invalid_input("kernel",
                      fmt::format("unknown kernel '{}'; valid: cubic, quintic, wendland_c2, wendland_c4, wendland_c6, "
                                  "gaussian, cubic_eq4, or a kernel file *.json",
                                  name));
}

Kernel resolve_kernel(std::string_view name_or_path) {
  const std::string s(name_or_path);
  const bool looks_like_file = s.size() > 5 && s.substr(s.size() - 5) == ".json";
  std::error_code ec;
  if (looks_like_file || (s.find('/') != std::string::npos && std::filesystem::exists(s, ec)))
    return load_kernel_file(s);
  return builtin_kernel(s);
}

bool differs_from_design(double given, double design) {
  return !(std::abs(given - design) <= 1e-12 * std::max(std::abs(given), std::abs(design)));
}

std::string off_design_warning(std::string_view what, std::string_view given, std::string_view design,
                               std::string_view file) {
  return fmt::format("{} = {} differs from {} = {}, the {} the kernel file '{}' was designed for", what, given, what,
                     design, what, file);
}

void require_design_lattice(const Kernel& kernel, std::string_view file, std::string_view used, std::string_view user) {
  const auto design = kernel.design_lattice();
  if (design && *design != used)
    throw invalid_input("kernel", fmt::format("'{}' was designed for the {} lattice; {} uses the {} lattice", file,
                                              *design, user, used));
}

}  // namespace sphdrp
