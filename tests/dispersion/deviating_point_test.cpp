// Tests of sphdrp/dispersion/deviating_point.hpp: the mechanics (the returned k* sits on
// |c| = tol, is the FIRST failure: checked by an independent 1e5-sample brute force), the
// statuses fails_at_origin and holds_to_limit, validation, the paper's reference values and the
// minimum over directions.

#include "sphdrp/dispersion/deviating_point.hpp"

#include <gsl/gsl_errno.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/test_support.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/dispersion/gradient_operator.hpp"
#include "sphdrp/dispersion/modified_wavenumber.hpp"
#include "sphdrp/dispersion/stencil.hpp"
#include "sphdrp/kernels/kernel.hpp"
#include "sphdrp/lattice/lattice.hpp"

namespace sphdrp {
namespace {

using test::IsNear;
using test::unit_x;

DeviationSettings settings(Criterion c, double tol, double kdx_max = pi) {
  DeviationSettings s;
  s.criterion = c;
  s.tol = tol;
  s.kdx_max = kdx_max;
  return s;
}

GradientOperator sph(const std::string& kernel, double q, LatticeKind kind, Correction c = Correction::none) {
  return with_correction(sph_gradient(builtin_kernel(kernel), q, Lattice(kind)), c);
}

/// The criterion written from its definition with the symbol's value and slope only
/// (not criterion_value / phase_ratio): abs kbar - x, phase kbar/x - 1, group kbar' - 1.
double own_criterion(const ModifiedWavenumber& mw, Criterion c, double x) {
  const SymbolValue v = mw.at(x);
  switch (c) {
    case Criterion::abs:
      return v.kbar - x;
    case Criterion::phase:
      return v.kbar / x - 1.0;
    case Criterion::group:
      return v.dkbar - 1.0;
  }
  return 0.0;
}

struct MechanicsCase {
  std::string label;
  GradientOperator op;
  Vec3 e;
  SymbolForm form;
  Criterion criterion;
  double tol;
};

std::vector<MechanicsCase> mechanics_cases() {
  const Vec3 e30 = direction_vector(30.0), e17 = direction_vector(17.0), e3d = direction_vector(20.0, 10.0);
  const Lattice line(LatticeKind::line);
  return {
      {"cubic 1.02 line abs", sph("cubic", 1.02, LatticeKind::line), unit_x, SymbolForm::directional, Criterion::abs,
       0.005},
      {"cubic 1.02 square abs", sph("cubic", 1.02, LatticeKind::square), unit_x, SymbolForm::directional,
       Criterion::abs, 0.005},
      {"cubic 1.02 square phase", sph("cubic", 1.02, LatticeKind::square), unit_x, SymbolForm::directional,
       Criterion::phase, 0.02},
      {"cubic 1.02 square group", sph("cubic", 1.02, LatticeKind::square), unit_x, SymbolForm::directional,
       Criterion::group, 0.05},
      {"quintic 1.5 hex 17 abs", sph("quintic", 1.5, LatticeKind::hex), e17, SymbolForm::directional, Criterion::abs,
       0.005},
      {"quintic 1.5 hex 17 phase corr", sph("quintic", 1.5, LatticeKind::hex, Correction::first_moment), e17,
       SymbolForm::directional, Criterion::phase, 0.005},
      {"wendland_c4 2.2 square 30 acoustic abs", sph("wendland_c4", 2.2, LatticeKind::square), e30,
       SymbolForm::acoustic, Criterion::abs, 0.005},
      {"wendland_c2 1.3 square 30 acoustic phase corr",
       sph("wendland_c2", 1.3, LatticeKind::square, Correction::first_moment), e30, SymbolForm::acoustic,
       Criterion::phase, 0.01},
      {"gaussian 1.3 cubic acoustic group corr", sph("gaussian", 1.3, LatticeKind::cubic, Correction::first_moment),
       e3d, SymbolForm::acoustic, Criterion::group, 0.01},
      {"cubic 2.02 square group corr", sph("cubic", 2.02, LatticeKind::square, Correction::first_moment), unit_x,
       SymbolForm::directional, Criterion::group, 0.003},
      {"drp_tw1993 abs", stencil_gradient(stencil("drp_tw1993"), line), unit_x, SymbolForm::directional, Criterion::abs,
       0.005},
      {"drp_tw1993 abs 0.011 (past the overshoot)", stencil_gradient(stencil("drp_tw1993"), line), unit_x,
       SymbolForm::directional, Criterion::abs, 0.011},
      {"cd6 phase", stencil_gradient(stencil("cd6"), line), unit_x, SymbolForm::directional, Criterion::phase, 0.001},
      {"bb_fdo13p group", stencil_gradient(stencil("bb_fdo13p"), line), unit_x, SymbolForm::directional,
       Criterion::group, 0.003},
      // Tam & Webb's overshoot peaks at +0.010587 near k dx 1.18: with tol just below it the
      // first failure is a window a few 1e-3 wide, which a scan with too long steps jumps over.
      {"drp_tw1993 abs 0.0105 (narrow window)", stencil_gradient(stencil("drp_tw1993"), line), unit_x,
       SymbolForm::directional, Criterion::abs, 0.0105},
      {"drp_tw1993 abs 0.01058 (window 0.016 wide)", stencil_gradient(stencil("drp_tw1993"), line), unit_x,
       SymbolForm::directional, Criterion::abs, 0.01058},
      {"drp_tw1993 abs 0.0105868 (window ~0.002 wide)", stencil_gradient(stencil("drp_tw1993"), line), unit_x,
       SymbolForm::directional, Criterion::abs, 0.0105868},
      // The same kind of narrow windows for the general scan (phase, group, acoustic form):
      // humps of |c| at 0.0091439 (tw phase, k dx 1.133), 0.0223899 (tw group, 0.943),
      // 0.0027603 (tam7 group, 0.680) and 0.0018472 (bb_fdo13p group, 1.311, after two lower humps).
      {"drp_tw1993 acoustic abs 0.0105868 (window)", stencil_gradient(stencil("drp_tw1993"), line), unit_x,
       SymbolForm::acoustic, Criterion::abs, 0.0105868},
      {"drp_tw1993 phase 0.009143 (window)", stencil_gradient(stencil("drp_tw1993"), line), unit_x,
       SymbolForm::directional, Criterion::phase, 0.009143},
      {"drp_tw1993 group 0.022389 (window)", stencil_gradient(stencil("drp_tw1993"), line), unit_x,
       SymbolForm::directional, Criterion::group, 0.022389},
      {"drp_tam7 group 0.00276 (window)", stencil_gradient(stencil("drp_tam7"), line), unit_x, SymbolForm::directional,
       Criterion::group, 0.00276},
      {"bb_fdo13p group 0.001847 (window)", stencil_gradient(stencil("bb_fdo13p"), line), unit_x,
       SymbolForm::directional, Criterion::group, 0.001847},
      // Extremes: very wide supports (about 5000 and 31000 neighbours).
      {"cubic 20 square abs", sph("cubic", 20.0, LatticeKind::square), unit_x, SymbolForm::directional, Criterion::abs,
       0.005},
      {"cubic 20 square 45 acoustic abs", sph("cubic", 20.0, LatticeKind::square), direction_vector(45.0),
       SymbolForm::acoustic, Criterion::abs, 0.005},
      {"cubic 50 square abs", sph("cubic", 50.0, LatticeKind::square), unit_x, SymbolForm::directional, Criterion::abs,
       0.005},
      {"cubic 50 square group corr", sph("cubic", 50.0, LatticeKind::square, Correction::first_moment), unit_x,
       SymbolForm::directional, Criterion::group, 0.005},
  };
}

TEST(DeviatingPoint, IsOnTheToleranceAndIsTheFirstFailure) {
  constexpr int samples = 100000;
  for (const auto& c : mechanics_cases()) {
    const ModifiedWavenumber mw(c.op, c.e, c.form);
    const DeviatingPoint p = deviating_point(mw, settings(c.criterion, c.tol));
    ASSERT_EQ(p.status, DeviationStatus::found) << c.label << ": " << p.note;
    const double k = p.kstar_dx;
    ASSERT_GT(k, 0.0) << c.label;
    // |c(k*)| = tol to 1e-9, with the library's and with our own criterion.
    EXPECT_TRUE(IsNear(std::abs(criterion_value(mw, c.criterion, k)), c.tol, 1e-9)) << c.label << " k* = " << k;
    EXPECT_TRUE(IsNear(std::abs(own_criterion(mw, c.criterion, k)), c.tol, 1e-9)) << c.label << " k* = " << k;
    // Brute force: 1e5 samples below k* all satisfy the criterion ...
    int violations = 0;
    double worst = 0.0;
    for (int i = 1; i < samples; ++i) {
      const double x = k * i / samples;
      const double v = std::abs(own_criterion(mw, c.criterion, x));
      if (v > c.tol + 1e-12) ++violations;
      worst = std::max(worst, v);
    }
    EXPECT_EQ(violations, 0) << c.label << ": worst |c| below k* = " << worst;
    // ... and on a 1e5-point grid of (0, pi] the first failing sample is the one just past k*.
    int first = -1;
    for (int i = 1; i <= samples && first < 0; ++i)
      if (std::abs(own_criterion(mw, c.criterion, pi * i / samples)) > c.tol) first = i;
    ASSERT_GT(first, 0) << c.label;
    EXPECT_LE(pi * (first - 1) / samples, k + 1e-9) << c.label;
    EXPECT_GE(pi * first / samples, k - 1e-9) << c.label;
    EXPECT_TRUE(IsNear(p.ppw, 2.0 * pi / k, 0.0, 1e-15));
    EXPECT_TRUE(p.note.empty());
  }
}

TEST(DeviatingPoint, OperatorOverloadMatchesSymbolOverload) {
  for (const auto& c : mechanics_cases()) {
    const DeviatingPoint a = deviating_point(ModifiedWavenumber(c.op, c.e, c.form), settings(c.criterion, c.tol));
    const DeviatingPoint b = deviating_point(c.op, c.e, c.form, settings(c.criterion, c.tol));
    EXPECT_EQ(a.kstar_dx, b.kstar_dx) << c.label;
  }
}

TEST(DeviatingPoint, FailsAtOriginJustAboveTheSmallestQ) {
  // q in (0.5, 0.5 + 1e-9] for the cubic spline: the only neighbours sit at r/q -> 2 where
  // w' -> 0, so kbar/k -> 0 and the phase criterion fails as k dx -> 0.
  for (double q : {0.5 + 1e-10, 0.5 + 5e-10, 0.5 + 1e-9}) {
    for (LatticeKind kind : {LatticeKind::line, LatticeKind::square}) {
      const GradientOperator op = sph("cubic", q, kind);
      const DeviatingPoint p = deviating_point(op, unit_x, SymbolForm::directional, settings(Criterion::phase, 0.005));
      EXPECT_EQ(p.status, DeviationStatus::fails_at_origin) << q;
      EXPECT_EQ(p.kstar_dx, 0.0);
      EXPECT_EQ(p.ppw, std::numeric_limits<double>::infinity());
      EXPECT_TRUE(IsNear(p.error_at_origin, -1.0, 1e-6));
      EXPECT_TRUE(test::Contains(p.note, "phase")) << p.note;
      EXPECT_FALSE(p.note.empty());
      // The group criterion fails there too; the abs criterion does not fail at the origin but
      // at |kbar - k| = k = tol.
      EXPECT_EQ(deviating_point(op, unit_x, SymbolForm::directional, settings(Criterion::group, 0.005)).status,
                DeviationStatus::fails_at_origin);
      const DeviatingPoint a = deviating_point(op, unit_x, SymbolForm::directional, settings(Criterion::abs, 0.005));
      EXPECT_EQ(a.status, DeviationStatus::found);
      EXPECT_TRUE(IsNear(a.kstar_dx, 0.005, 1e-9));
    }
  }
  // The raw cubic spline at q = 1.02 on the square lattice is 1.1 % fast: phase with tol 0.005 fails at the origin.
  const DeviatingPoint p = deviating_point(sph("cubic", 1.02, LatticeKind::square), unit_x, SymbolForm::directional,
                                           settings(Criterion::phase, 0.005));
  EXPECT_EQ(p.status, DeviationStatus::fails_at_origin);
  EXPECT_TRUE(IsNear(p.error_at_origin, 0.011, 1.5e-3));
}

TEST(DeviatingPoint, HoldsToLimit) {
  const GradientOperator op = sph("cubic", 1.0, LatticeKind::line);
  const DeviatingPoint a = deviating_point(op, unit_x, SymbolForm::directional, settings(Criterion::abs, 0.005, 0.2));
  EXPECT_EQ(a.status, DeviationStatus::holds_to_limit);
  EXPECT_EQ(a.kstar_dx, 0.2);
  EXPECT_FALSE(a.note.empty());
  // |sin x - x| <= pi everywhere: a huge tolerance holds to Nyquist.
  const DeviatingPoint b = deviating_point(op, unit_x, SymbolForm::directional, settings(Criterion::abs, 10.0));
  EXPECT_EQ(b.status, DeviationStatus::holds_to_limit);
  EXPECT_EQ(b.kstar_dx, pi);
  EXPECT_TRUE(IsNear(b.ppw, 2.0, 1e-15));
}

TEST(DeviatingPoint, TinyTolerancesNearTheOrigin) {
  // kbar dx = sin x (cubic spline, q = 1, line): the crossings have closed forms, solved here
  // in long double (abs: x - sin x = tol by Newton on the series; phase: 1 - sin x / x = tol;
  // group: 1 - cos x = tol, x = 2 asin(sqrt(tol/2))). k* down to ~4e-5.
  const GradientOperator op = sph("cubic", 1.0, LatticeKind::line);
  for (double tol : {1e-4, 1e-6, 1e-9}) {
    using Wide = long double;
    auto f = [](Wide x) { return x - std::sin(x); };  // fine in long double for x >= 1e-3
    Wide x = std::cbrt(6.0L * tol);
    for (int it = 0; it < 50; ++it) x -= (f(x) - tol) / (1.0L - std::cos(x));
    const DeviatingPoint a = deviating_point(op, unit_x, SymbolForm::directional, settings(Criterion::abs, tol));
    EXPECT_TRUE(IsNear(a.kstar_dx, static_cast<double>(x), 0.0, 1e-8)) << "abs tol " << tol;
    Wide y = std::sqrt(6.0L * tol);
    for (int it = 0; it < 50; ++it) {
      const Wide g = 1.0L - std::sin(y) / y - tol, dg = (std::sin(y) - y * std::cos(y)) / (y * y);
      y -= g / dg;
    }
    const DeviatingPoint p = deviating_point(op, unit_x, SymbolForm::directional, settings(Criterion::phase, tol));
    EXPECT_TRUE(IsNear(p.kstar_dx, static_cast<double>(y), 0.0, 1e-6)) << "phase tol " << tol;
    const Wide z = 2.0L * std::asin(std::sqrt(static_cast<Wide>(tol) / 2.0L));
    const DeviatingPoint g = deviating_point(op, unit_x, SymbolForm::directional, settings(Criterion::group, tol));
    EXPECT_TRUE(IsNear(g.kstar_dx, static_cast<double>(z), 0.0, 1e-6)) << "group tol " << tol;
  }
}

TEST(DeviatingPoint, BadSettingsThrow) {
  const GradientOperator op = sph("cubic", 1.02, LatticeKind::square);
  const ModifiedWavenumber mw(op, unit_x, SymbolForm::directional);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double tol : {0.0, -0.005, nan, inf}) {
    const auto s = settings(Criterion::abs, tol);
    EXPECT_TRUE(test::StartsWith(test::cli_message([&] { validate(s); }), "--tol:")) << tol;
    EXPECT_TRUE(test::StartsWith(test::cli_message([&] { (void)deviating_point(mw, s); }), "--tol:")) << tol;
    EXPECT_TRUE(test::StartsWith(test::cli_message([&] {
                                   (void)deviating_point_all_directions(op, Lattice(LatticeKind::square),
                                                                        SymbolForm::directional, s);
                                 }),
                                 "--tol:"));
  }
  for (double kmax : {0.0, -1.0, pi + 1e-9, 4.0, nan, inf}) {
    const auto s = settings(Criterion::abs, 0.005, kmax);
    EXPECT_TRUE(test::StartsWith(test::cli_message([&] { validate(s); }), "--kdx-max:")) << kmax;
    EXPECT_TRUE(test::StartsWith(test::cli_message([&] { (void)deviating_point(mw, s); }), "--kdx-max:")) << kmax;
  }
  EXPECT_NO_THROW(validate(settings(Criterion::group, 1e-12, pi)));
  EXPECT_EQ(parse_criterion("abs"), Criterion::abs);
  EXPECT_EQ(parse_criterion("phase"), Criterion::phase);
  EXPECT_EQ(parse_criterion("group"), Criterion::group);
  EXPECT_EQ(to_string(Criterion::group), "group");
  const std::string msg = test::cli_message([] { (void)parse_criterion("rel"); });
  EXPECT_TRUE(test::StartsWith(msg, "--criterion:"));
  EXPECT_EQ(msg, "--criterion: unknown 'rel'; valid: abs, phase, group");
  EXPECT_EQ(test::invalid_input_parameter([] { (void)parse_criterion("rel"); }), "criterion");
  EXPECT_TRUE(test::Contains(msg, "abs, phase, group"));
}

TEST(DeviatingPoint, PaperReferenceValues) {
  // docs/references.md (computed; cubic spline, abs criterion, tol 0.005, along x), rounded to 3 decimals.
  const auto abs = settings(Criterion::abs, 0.005);
  auto kstar = [&](double q, LatticeKind kind) {
    return deviating_point(sph("cubic", q, kind), unit_x, SymbolForm::directional, abs).kstar_dx;
  };
  EXPECT_TRUE(IsNear(kstar(1.0, LatticeKind::line), 0.311, 1e-3));
  EXPECT_TRUE(IsNear(kstar(1.02, LatticeKind::line), 0.315, 1e-3));
  EXPECT_TRUE(IsNear(kstar(1.02, LatticeKind::square), 0.381, 1e-3));
  EXPECT_TRUE(IsNear(kstar(2.02, LatticeKind::square), 0.196, 1e-3));
  EXPECT_TRUE(IsNear(kstar(3.02, LatticeKind::square), 0.152, 1e-3));
  EXPECT_TRUE(IsNear(kstar(4.02, LatticeKind::square), 0.126, 1e-3));
  // The paper's 0.372 at q = 1.02 is neither: 0.009 below the square-lattice value.
  EXPECT_GT(kstar(1.02, LatticeKind::square) - 0.372, 0.005);
  // Cubic spline at q = 1 on the line is sin x: k* solves x - sin x = 0.005 exactly.
  const double k1 = kstar(1.0, LatticeKind::line);
  EXPECT_TRUE(IsNear(k1 - std::sin(k1), 0.005, 1e-12));
}

TEST(DeviatingPoint, AllDirectionsMinimumIsBelowEverySampledDirection) {
  struct Case {
    std::string kernel;
    double q;
    LatticeKind kind;
    SymbolForm form;
    Criterion crit;
    double tol;
  };
  const std::vector<Case> cases = {
      {"cubic", 1.02, LatticeKind::square, SymbolForm::directional, Criterion::abs, 0.005},
      {"wendland_c2", 1.5, LatticeKind::square, SymbolForm::acoustic, Criterion::abs, 0.005},
      {"quintic", 1.3, LatticeKind::hex, SymbolForm::directional, Criterion::abs, 0.005},
      {"cubic", 1.7, LatticeKind::hex, SymbolForm::acoustic, Criterion::abs, 0.01},
      {"cubic", 1.2, LatticeKind::cubic, SymbolForm::directional, Criterion::abs, 0.005},
  };
  for (const auto& c : cases) {
    const Lattice lat(c.kind);
    const GradientOperator op = sph(c.kernel, c.q, c.kind);
    const auto s = settings(c.crit, c.tol);
    const DirectionalMinimum m = deviating_point_all_directions(op, lat, c.form, s);
    const std::string ctx = fmt::format("{} q={} {}", c.kernel, c.q, lat.name());
    // Its own direction reproduces it.
    EXPECT_EQ(deviating_point(op, direction_vector(m.theta_deg, m.elevation_deg), c.form, s).kstar_dx, m.point.kstar_dx)
        << ctx;
    double sampled_min = std::numeric_limits<double>::infinity();
    if (lat.dim() == 2) {
      for (int t = 0; t < 360; ++t) {  // every degree over the full circle, not just the sector
        const double k = deviating_point(op, direction_vector(t + 0.25), c.form, s).kstar_dx;
        EXPECT_LE(m.point.kstar_dx, k + 1e-12) << ctx << " theta " << t + 0.25;
        sampled_min = std::min(sampled_min, k);
      }
    } else {
      for (int t = 0; t < 360; t += 7)
        for (int el = -84; el <= 84; el += 7) {
          const double k = deviating_point(op, direction_vector(t + 0.5, el + 0.5), c.form, s).kstar_dx;
          EXPECT_LE(m.point.kstar_dx, k + 1e-12) << ctx << " theta " << t << " elevation " << el;
          sampled_min = std::min(sampled_min, k);
        }
    }
    // And it is the minimum, not just any small value: within 1e-3 of the sampled minimum.
    EXPECT_GE(m.point.kstar_dx, sampled_min - 1e-3) << ctx;
    // The axis is one of the sampled directions' neighbours: the min is also <= the axis value.
    EXPECT_LE(m.point.kstar_dx, deviating_point(op, unit_x, c.form, s).kstar_dx + 1e-12) << ctx;
  }
}

// GSL's error handler is the process's: the library leaves it alone (no
// gsl_set_error_handler_off), and checks every precondition of a GSL call itself, so that a
// recording handler installed here is never called over a range of kernels, q values,
// criteria and forms, the Brent refinement included.
int gsl_handler_calls = 0;
void recording_handler(const char*, const char*, int, int) { ++gsl_handler_calls; }

TEST(DeviatingPoint, NeverCallsGslsErrorHandlerNorSwitchesItOff) {
  gsl_error_handler_t* const before = gsl_set_error_handler(&recording_handler);
  gsl_handler_calls = 0;
  int found = 0;
  for (const char* kernel : {"cubic", "quintic", "wendland_c2", "gaussian"})
    for (double q = 0.55; q <= 3.0; q += 0.15)
      for (Criterion c : {Criterion::abs, Criterion::phase, Criterion::group})
        for (SymbolForm form : {SymbolForm::directional, SymbolForm::acoustic})
          for (double tol : {1e-4, 5e-3, 0.05}) {
            GradientOperator op;
            try {
              op = sph(kernel, q, LatticeKind::square);
            } catch (const std::invalid_argument&) {
              continue;  // no neighbour inside the support
            }
            const DeviatingPoint p = deviating_point(op, direction_vector(17.0), form, settings(c, tol));
            found += p.status == DeviationStatus::found;
          }
  EXPECT_GT(found, 100);  // the Brent refinement ran
  EXPECT_EQ(gsl_handler_calls, 0);
  // Still our handler: nothing switched it (gsl_set_error_handler_off would install GSL's no-op one).
  EXPECT_EQ(gsl_set_error_handler(before), &recording_handler);
}

}  // namespace
}  // namespace sphdrp
