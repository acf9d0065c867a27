#pragma once
// The modified wavenumber kbar(k dx) of a gradient operator along a direction e (Eq. 20).
//
// Along e, k.o_j = (k dx) s_j with s_j = e.o_j, so the symbol reduces to a sine series over the
// distinct positive projections s_m (pairs o, -o merged, s = 0 terms dropped):
//   Ghat(x e) = sum_m C_m sin(s_m x),   x = k dx,   C_m a vector.
// Directional form (Eq. 20 itself): kbar = e.Ghat = sum_m c_m sin(s_m x), c_m = e.C_m.
// Acoustic form: the semi-discrete linearised Euler system propagates with
// omega = c0 |Ghat(k)|, so kbar = |Ghat|. On the axis of a square lattice the two coincide.
// When every s_m is an integer (the line, and the axes of square and cubic lattices) a dense
// grid costs one complex multiply per sample and term (Chebyshev-style rotation recurrence),
// not one call of sin per sample and neighbour.
// Otherwise, when every offset is an integer combination of the lattice's basis vectors a_a
// (the unit axes of line, square and cubic; a1 = (1, 0), a2 = (1/2, sqrt 3/2) of hex), the
// phases of one evaluation come from the powers of exp(i x u.a_a) (a table per axis, its
// entries recomputed directly every 16 powers): two complex multiplies per term instead of a
// sin and a cos (the 3D all-directions searches spent 84 % of their time in sincos). The
// values agree with the direct sin/cos to about 1e-14 (tests/dispersion/modified_wavenumber_test.cpp).

#include <array>
#include <complex>
#include <span>
#include <string>
#include <vector>

#include "sphdrp/dispersion/gradient_operator.hpp"

namespace sphdrp {

enum class SymbolForm { directional, acoustic };

[[nodiscard]] SymbolForm parse_form(const std::string& name);
[[nodiscard]] std::string to_string(SymbolForm f);

/// Unit vector of a direction: azimuth theta (degrees, from the x axis in the xy-plane) and,
/// in 3D, elevation (degrees above the xy-plane).
[[nodiscard]] Vec3 direction_vector(double theta_deg, double elevation_deg = 0.0);

/// Value and first derivative (d/d(k dx)) of kbar dx.
struct SymbolValue {
  double kbar = 0.0;
  double dkbar = 0.0;
};

/// The directional symbol and its derivative at a complex argument z = k dx.
struct ComplexSymbolValue {
  std::complex<double> kbar;
  std::complex<double> dkbar;
};

/// How a ModifiedWavenumber evaluates the phases of non-integer projections: `fast` from the
/// lattice phasors where the offsets allow it (see the top of this file), `direct` always by
/// std::sin / std::cos (the reference the fast path is tested against).
enum class PhaseEvaluation { fast, direct };

class ModifiedWavenumber {
 public:
  ModifiedWavenumber(const GradientOperator& op, const Vec3& direction, SymbolForm form,
                     PhaseEvaluation evaluation = PhaseEvaluation::fast);
  /// Directional form straight from its sine series kbar dx = sum_m c_m sin(s_m x): distinct
  /// s_m > 0 ascending, c_m = coefficients[m] (a sweep builds c_m(q) without the operator).
  /// Throws sphdrp::invalid_input when the sizes differ or an s_m is not finite and > 0.
  ModifiedWavenumber(std::vector<double> frequencies, std::vector<double> coefficients);

  [[nodiscard]] SymbolForm form() const { return form_; }
  [[nodiscard]] std::size_t terms() const { return s_.size(); }
  [[nodiscard]] const std::vector<double>& frequencies() const { return s_; }
  /// Directional coefficients c_m (e.C_m).
  [[nodiscard]] const std::vector<double>& coefficients() const { return c_; }
  [[nodiscard]] bool integer_harmonics() const { return integer_; }

  /// kbar dx and d kbar/dk at x = k dx.
  [[nodiscard]] SymbolValue at(double x) const;
  [[nodiscard]] double operator()(double x) const { return at(x).kbar; }
  /// The directional form's sine series continued to complex z: kbar = sum_m c_m sin(s_m z),
  /// dkbar = sum_m c_m s_m cos(s_m z) (a complex wavenumber of a damped mode). Throws
  /// sphdrp::invalid_input on parameter "form" for the acoustic form (|Ghat| is not analytic).
  [[nodiscard]] ComplexSymbolValue at(std::complex<double> z) const;
  /// kbar dx, d kbar/dk and d^2 kbar/dk^2 dx at x, in that order (acoustic form: of |Ghat|).
  [[nodiscard]] std::array<double, 3> jet(double x) const;
  /// kbar/k at x (stable as x -> 0; equals small_k_slope() at x = 0).
  [[nodiscard]] double phase_ratio(double x) const;
  /// d/dx (kbar/k) at x (stable as x -> 0).
  [[nodiscard]] double phase_ratio_derivative(double x) const;
  /// lim_{k -> 0} kbar/k: 1 for a consistent operator.
  [[nodiscard]] double small_k_slope() const;

  /// Fills kbar[i], dkbar[i] for every x[i]; fast for a uniform grid with integer harmonics.
  void evaluate(std::span<const double> x, std::span<double> kbar, std::span<double> dkbar) const;

  /// Bound on sum_m |C_m| s_m^n (Euclidean norm of C_m in the acoustic form): bounds the n-th
  /// derivative of kbar (directional) or of Ghat (acoustic).
  [[nodiscard]] double derivative_bound(int n) const { return bounds_[static_cast<std::size_t>(n)]; }

 private:
  void vector_at(double x, Vec3& g, Vec3& dg) const;
  /// sin(s_m x) and cos(s_m x) of every term, in buffers of this thread (valid until the next
  /// call on it): from the lattice phasors when the plan exists, else by std::sin/std::cos.
  struct Phases {
    const double* sn;
    const double* cs;
  };
  [[nodiscard]] Phases phases(double x) const;
  /// Finds the basis of `offsets` (one per term) and sets phasor_*; leaves no plan otherwise.
  void plan_phasors(const std::vector<Vec3>& offsets, const Vec3& u);

  SymbolForm form_;
  int dim_;
  std::vector<double> s_;       ///< distinct positive projections
  std::vector<double> c_;       ///< directional coefficients
  std::vector<Vec3> cv_;        ///< vector coefficients (acoustic form)
  std::vector<Vec3> dense_cv_;  ///< C by integer harmonic (acoustic, integer case)
  bool integer_ = false;
  int phasor_axes_ = 0;               ///< 0: no phasor plan (see the top of this file)
  std::array<double, 3> phasor_t_{};  ///< u.a_a
  std::array<int, 3> phasor_r_{};     ///< max |n_a| over the terms
  std::vector<int> phasor_n_;         ///< per term and axis: n_a + phasor_r_[a]
  double bounds_[4] = {0, 0, 0, 0};
};

}  // namespace sphdrp
