#pragma once
// Kernel shapes for the plan tests: the cubic spline restricted to some dimensions, and one
// whose evaluation fails (a computation_error or memory exhausted) as a valid run could.
#include <memory>
#include <new>
#include <set>
#include <string>

#include "sphdrp/common/errors.hpp"
#include "sphdrp/kernels/kernel.hpp"

namespace sphdrp::plan::test {

/// The built-in cubic spline, defined only in `dims`.
class RestrictedCubic : public KernelShape {
 public:
  explicit RestrictedCubic(std::set<int> dims) : cubic_(builtin_kernel("cubic")), dims_(std::move(dims)) {}
  std::string name() const override { return "restricted_cubic"; }
  double support_factor() const override { return cubic_.support_factor(); }
  bool supports_dim(int d) const override { return dims_.count(d) > 0; }
  double w(double q, int d) const override { return cubic_.w(q, d); }
  double dwdq(double q, int d) const override { return cubic_.dwdq(q, d); }
  double d2wdq2(double q, int d) const override { return cubic_.d2wdq2(q, d); }
  double sigma(int d) const override { return cubic_.shape().sigma(d); }
  std::string sigma_text(int d) const override { return cubic_.sigma_text(d); }
  std::string source() const override { return "test"; }

 private:
  Kernel cubic_;
  std::set<int> dims_;
};

/// A kernel whose derivative fails on valid input: with `memory` as std::bad_alloc, otherwise
/// as a computation_error.
class FailingKernel : public KernelShape {
 public:
  explicit FailingKernel(bool memory) : memory_(memory) {}
  std::string name() const override { return "failing"; }
  double support_factor() const override { return 2.0; }
  bool supports_dim(int) const override { return true; }
  double w(double, int) const override { return 0.0; }
  double dwdq(double, int) const override {
    if (memory_) throw std::bad_alloc();
    throw computation_error("failing kernel: no convergence");
  }
  double d2wdq2(double q, int dim) const override { return dwdq(q, dim); }  // fails the same way
  double sigma(int) const override { return 1.0; }
  std::string sigma_text(int) const override { return "1"; }
  std::string source() const override { return "test"; }

 private:
  bool memory_;
};

inline KernelChoice shape_choice(std::shared_ptr<const KernelShape> shape, std::vector<double> qs) {
  Kernel k(std::move(shape));
  return {k.name(), k, Correction::none, false, std::move(qs)};
}

}  // namespace sphdrp::plan::test
