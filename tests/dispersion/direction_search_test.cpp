// The fast all-directions search (deviating_point_all_directions: lattice phasors instead of a
// sin and a cos per term, scans capped at the smallest k*dx so far, second-order steps of the
// acoustic form) against the reference it replaced: every direction of the same grid scanned
// to its own crossing with the phases by std::sin / std::cos (PhaseEvaluation::direct), and the
// minimum taken in grid order. k*dx agrees to 1e-9 (3D cubic and 2D hex, acoustic and
// directional, abs / phase / group), and the fast phases agree with the direct ones to 1e-13.
// An independent scan (first-order steps from the global bound, bisection) checks the
// crossing of single directions.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/dispersion/deviating_point.hpp"
#include "sphdrp/dispersion/gradient_operator.hpp"
#include "sphdrp/dispersion/modified_wavenumber.hpp"
#include "sphdrp/kernels/kernel.hpp"
#include "sphdrp/lattice/lattice.hpp"

namespace sphdrp {
namespace {

DeviationSettings search_settings(Criterion c, double tol = 0.005) {
  DeviationSettings s;
  s.criterion = c;
  s.tol = tol;
  return s;
}

// The reference minimum: every direction uncapped, direct phases, in grid order.
DirectionalMinimum reference_minimum(const GradientOperator& op, const Lattice& lattice, SymbolForm form,
                                     const DeviationSettings& s) {
  DirectionalMinimum best;
  best.point.kstar_dx = std::numeric_limits<double>::infinity();
  auto consider = [&](double th, double el) {
    const DeviatingPoint p =
        deviating_point(ModifiedWavenumber(op, direction_vector(th, el), form, PhaseEvaluation::direct), s);
    if (p.kstar_dx < best.point.kstar_dx) best = {p, th, el};
    return p.kstar_dx;
  };
  if (lattice.dim() == 3) {
    for (const auto& d : cubic_direction_grid()) consider(d[0], d[1]);
    return best;
  }
  // 2D: the samples every 0.5 degrees and the golden-section refinement of direction_search.hpp.
  const double sector = lattice.symmetry_sector_deg();
  const int n = static_cast<int>(std::lround(sector / 0.5));
  for (int i = 0; i <= n; ++i) consider(sector * i / n, 0.0);
  double lo = std::max(0.0, best.theta_deg - sector / n), hi = std::min(sector, best.theta_deg + sector / n);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
  double fa = consider(a, 0.0), fb = consider(b, 0.0);
  for (int it = 0; it < 40 && hi - lo > 1e-6; ++it) {
    if (fa < fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - g * (hi - lo);
      fa = consider(a, 0.0);
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + g * (hi - lo);
      fb = consider(b, 0.0);
    }
  }
  return best;
}

TEST(DirectionSearch, GridIsTheCubicFundamentalDomain) {
  const auto grid = cubic_direction_grid();
  EXPECT_EQ(grid.size(), 972U);
  for (const auto& d : grid) {
    const Vec3 e = direction_vector(d[0], d[1]);
    EXPECT_GE(e[0] + 1e-12, e[1]);
    EXPECT_GE(e[1] + 1e-12, e[2]);
    EXPECT_GE(e[2], 0.0);
  }
}

TEST(DirectionSearch, FastPhasesEqualDirectOnes) {
  struct Case {
    std::string kernel;
    double q;
    LatticeKind lattice;
    Vec3 e;
  };
  const std::vector<Case> cases = {{"cubic", 2.3, LatticeKind::cubic, direction_vector(23.0, 11.0)},
                                   {"quintic", 1.7, LatticeKind::cubic, direction_vector(44.0, 30.0)},
                                   {"wendland_c2", 1.9, LatticeKind::hex, direction_vector(17.0)},
                                   {"cubic", 1.3, LatticeKind::square, direction_vector(31.0)}};
  for (const auto& c : cases) {
    const GradientOperator op = sph_gradient(builtin_kernel(c.kernel), c.q, Lattice(c.lattice));
    for (const SymbolForm form : {SymbolForm::directional, SymbolForm::acoustic}) {
      const ModifiedWavenumber fast(op, c.e, form), direct(op, c.e, form, PhaseEvaluation::direct);
      ASSERT_FALSE(fast.integer_harmonics());
      for (double x = 0.0; x <= pi; x += 0.0137) {
        const auto jf = fast.jet(x), jd = direct.jet(x);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(jf[i], jd[i], 1e-13 * (1.0 + std::abs(jd[i]))) << c.kernel << " " << x;
        EXPECT_NEAR(fast.at(x).kbar, direct.at(x).kbar, 1e-13);
        EXPECT_NEAR(fast.at(x).dkbar, direct.at(x).dkbar, 1e-13);
        EXPECT_NEAR(fast.phase_ratio(x), direct.phase_ratio(x), 1e-13);
        EXPECT_NEAR(fast.phase_ratio_derivative(x), direct.phase_ratio_derivative(x), 1e-12);
      }
    }
  }
}

TEST(DirectionSearch, FastMinimumEqualsTheReference) {
  struct Case {
    std::string kernel;
    double q;
    LatticeKind lattice;
  };
  const std::vector<Case> cases = {{"cubic", 1.0, LatticeKind::cubic},
                                   {"cubic", 1.3, LatticeKind::cubic},
                                   {"wendland_c2", 1.5, LatticeKind::hex},
                                   {"quintic", 1.1, LatticeKind::hex}};
  for (const auto& c : cases) {
    const Lattice lattice(c.lattice);
    const GradientOperator op = sph_gradient(builtin_kernel(c.kernel), c.q, lattice);
    for (const SymbolForm form : {SymbolForm::acoustic, SymbolForm::directional})
      for (const Criterion cr : {Criterion::abs, Criterion::phase, Criterion::group}) {
        // phase and group: a tolerance the kernel meets at the origin at these q.
        const DeviationSettings s = search_settings(cr, cr == Criterion::abs ? 0.005 : 0.05);
        const DirectionalMinimum fast = deviating_point_all_directions(op, lattice, form, s);
        const DirectionalMinimum ref = reference_minimum(op, lattice, form, s);
        const std::string label =
            c.kernel + " q " + std::to_string(c.q) + " " + lattice.name() + " " + to_string(form) + " " + to_string(cr);
        EXPECT_NEAR(fast.point.kstar_dx, ref.point.kstar_dx, 1e-9) << label;
        EXPECT_EQ(fast.point.status, ref.point.status) << label;
        // The direction too, unless another direction's k*dx is within the tolerance.
        if (fast.theta_deg != ref.theta_deg || fast.elevation_deg != ref.elevation_deg) {
          const DeviatingPoint there =
              deviating_point(ModifiedWavenumber(op, direction_vector(fast.theta_deg, fast.elevation_deg), form,
                                                 PhaseEvaluation::direct),
                              s);
          EXPECT_NEAR(there.kstar_dx, ref.point.kstar_dx, 1e-9) << label;
        }
      }
  }
}

// First failure of |c| <= tol by first-order steps from the global bound |c'| <= L1 (abs: the
// acoustic form's |Ghat'| + 1; phase: |d(Ghat/x)/dx| <= B2 / 2), then bisection to 1e-13.
double independent_crossing(const ModifiedWavenumber& mw, Criterion c, double tol) {
  const double l1 = c == Criterion::abs ? mw.derivative_bound(1) + 1.0 : mw.derivative_bound(2) / 2.0;
  auto value = [&](double x) { return c == Criterion::abs ? mw.at(x).kbar - x : mw.phase_ratio(x) - 1.0; };
  double x = 0.0;
  while (x < pi) {
    const double m = tol - std::abs(value(x));
    const double xn = std::min(pi, x + std::max(m / l1, 1e-9));
    if (std::abs(value(xn)) > tol) {
      double lo = x, hi = xn;
      while (hi - lo > 1e-13) {
        const double mid = 0.5 * (lo + hi);
        (std::abs(value(mid)) > tol ? hi : lo) = mid;
      }
      return 0.5 * (lo + hi);
    }
    x = xn;
  }
  return pi;
}

TEST(DirectionSearch, AcousticScanFindsTheFirstCrossing) {
  const Lattice cubic(LatticeKind::cubic);
  const GradientOperator op = sph_gradient(builtin_kernel("cubic"), 1.4, cubic);
  for (const auto& d : std::vector<std::array<double, 2>>{{0, 0}, {45, 0}, {30, 12}, {45, 35}})
    for (const Criterion cr : {Criterion::abs, Criterion::phase}) {
      const double tol = cr == Criterion::abs ? 0.005 : 0.05;
      const ModifiedWavenumber mw(op, direction_vector(d[0], d[1]), SymbolForm::acoustic);
      const ModifiedWavenumber ref(op, direction_vector(d[0], d[1]), SymbolForm::acoustic, PhaseEvaluation::direct);
      const DeviatingPoint p = deviating_point(mw, search_settings(cr, tol));
      EXPECT_NEAR(p.kstar_dx, independent_crossing(ref, cr, tol), 1e-9) << d[0] << " " << d[1] << " " << to_string(cr);
    }
}

}  // namespace
}  // namespace sphdrp
