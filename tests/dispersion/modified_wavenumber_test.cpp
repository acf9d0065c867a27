// Tests of sphdrp/dispersion/modified_wavenumber.hpp (Eq. 20): exact identities (cubic spline
// at q = 1 on the line is sin(k dx), the cd2 stencil), small-k slopes (B-spline partition of
// unity at integer q, the first-moment correction), derivatives, the fast evaluation path,
// extremes (q = 20, 50 against an independent long-double lattice sum; k dx from 1e-8 to pi),
// lattice symmetries and the directional vs acoustic forms.

#include "sphdrp/dispersion/modified_wavenumber.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/test_support.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/dispersion/gradient_operator.hpp"
#include "sphdrp/dispersion/stencil.hpp"
#include "sphdrp/kernels/builtin.hpp"
#include "sphdrp/kernels/kernel.hpp"
#include "sphdrp/lattice/lattice.hpp"

namespace sphdrp {
namespace {

using test::IsNear;
using test::unit_x;
using LD = long double;

/// k dx samples from 1e-8 to pi: 40 log-spaced below 1, 200 linear in [0, pi], and pi itself.
std::vector<double> kdx_samples() {
  std::vector<double> x;
  for (int i = 0; i < 40; ++i) x.push_back(std::pow(10.0, -8.0 + 8.0 * i / 40.0));
  for (int i = 1; i <= 200; ++i) x.push_back(pi * i / 200.0);
  return x;
}

ModifiedWavenumber mw_of(const std::string& kernel, double q, LatticeKind kind, const Vec3& e = unit_x,
                         SymbolForm form = SymbolForm::directional, Correction c = Correction::none) {
  return ModifiedWavenumber(with_correction(sph_gradient(builtin_kernel(kernel), q, Lattice(kind)), c), e, form);
}

TEST(ModifiedWavenumber, CubicAtQOneOnTheLineIsSine) {
  const ModifiedWavenumber mw = mw_of("cubic", 1.0, LatticeKind::line);
  for (double x : kdx_samples()) {
    const SymbolValue v = mw.at(x);
    // Relative at small x (sin x ~ x), absolute 1e-14 elsewhere.
    EXPECT_TRUE(IsNear(v.kbar, std::sin(x), 1e-14, 1e-14)) << "k dx = " << x;
    EXPECT_TRUE(IsNear(v.dkbar, std::cos(x), 1e-14)) << "k dx = " << x;
    EXPECT_TRUE(IsNear(mw.phase_ratio(x), std::sin(x) / x, 1e-14)) << "k dx = " << x;
  }
  EXPECT_TRUE(IsNear(mw.small_k_slope(), 1.0, 1e-15));
  // The same as the cd2 stencil's symbol, term by term.
  const ModifiedWavenumber cd2(stencil_gradient(stencil("cd2"), Lattice(LatticeKind::line)), unit_x,
                               SymbolForm::directional);
  ASSERT_EQ(mw.terms(), cd2.terms());
  for (std::size_t m = 0; m < mw.terms(); ++m) {
    EXPECT_EQ(mw.frequencies()[m], cd2.frequencies()[m]);
    EXPECT_TRUE(IsNear(mw.coefficients()[m], cd2.coefficients()[m], 1e-16));
  }
  for (double x : kdx_samples()) EXPECT_TRUE(IsNear(mw(x), cd2(x), 1e-15, 1e-15));
}

TEST(ModifiedWavenumber, UniformGridEvaluationMatchesPointwise) {
  // evaluate() rotates phasors across a uniform grid (re-seeded every 256 samples): it must
  // agree with at() over 10001 samples, for integer harmonics (axis) and not (off axis).
  std::vector<double> x(10001);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = pi * static_cast<double>(i) / 10000.0;
  std::vector<double> k(x.size()), dk(x.size());
  for (const auto& name : {"cubic", "quintic", "gaussian"}) {
    for (double theta : {0.0, 30.0}) {
      for (SymbolForm form : {SymbolForm::directional, SymbolForm::acoustic}) {
        const ModifiedWavenumber mw = mw_of(name, 1.7, LatticeKind::square, direction_vector(theta), form);
        EXPECT_EQ(mw.integer_harmonics(), theta == 0.0);
        mw.evaluate(x, k, dk);
        for (std::size_t i = 0; i < x.size(); i += 7) {
          const SymbolValue v = mw.at(x[i]);
          EXPECT_TRUE(IsNear(k[i], v.kbar, 1e-13)) << name << " theta " << theta << " at " << x[i];
          EXPECT_TRUE(IsNear(dk[i], v.dkbar, 1e-13)) << name << " theta " << theta << " at " << x[i];
        }
      }
    }
  }
  // The integer-harmonic fast path against the explicit sine series.
  const ModifiedWavenumber mw = mw_of("quintic", 2.3, LatticeKind::line);
  mw.evaluate(x, k, dk);
  for (std::size_t i = 0; i < x.size(); i += 11) {
    double s = 0.0;
    for (std::size_t m = 0; m < mw.terms(); ++m) s += mw.coefficients()[m] * std::sin(mw.frequencies()[m] * x[i]);
    EXPECT_TRUE(IsNear(k[i], s, 1e-13));
  }
  // A long grid: 200001 samples, where phasor rotation without re-seeding would drift by
  // ~1e-11; the tail must still match the pointwise values to 1e-13.
  {
    std::vector<double> xl(200001), kl(xl.size()), dkl(xl.size());
    for (std::size_t i = 0; i < xl.size(); ++i) xl[i] = pi * static_cast<double>(i) / 200000.0;
    mw.evaluate(xl, kl, dkl);
    for (std::size_t i = xl.size() - 2000; i < xl.size(); i += 3) {
      EXPECT_TRUE(IsNear(kl[i], mw.at(xl[i]).kbar, 1e-13)) << "sample " << i;
      EXPECT_TRUE(IsNear(dkl[i], mw.at(xl[i]).dkbar, 1e-13)) << "sample " << i;
    }
  }
  std::vector<double> bad(3);
  EXPECT_THROW(mw.evaluate(x, bad, dk), std::invalid_argument);
}

TEST(ModifiedWavenumber, DerivativesMatchFiniteDifferences) {
  const double d = 1e-5;
  for (const auto& name : builtin_kernel_names()) {
    for (LatticeKind kind : all_lattice_kinds) {
      for (SymbolForm form : {SymbolForm::directional, SymbolForm::acoustic}) {
        const Vec3 e = kind == LatticeKind::cubic ? direction_vector(20.0, 10.0)
                                                  : direction_vector(kind == LatticeKind::line ? 0.0 : 17.0);
        const ModifiedWavenumber mw = mw_of(name, 1.3, kind, e, form);
        for (double x : {0.05, 0.4, 1.1, 2.2, 3.0}) {
          const double fd = (mw(x + d) - mw(x - d)) / (2 * d);
          EXPECT_TRUE(IsNear(mw.at(x).dkbar, fd, 1e-8)) << name << " at " << x;
          const double pfd = (mw.phase_ratio(x + d) - mw.phase_ratio(x - d)) / (2 * d);
          EXPECT_TRUE(IsNear(mw.phase_ratio_derivative(x), pfd, 1e-8)) << name << " at " << x;
          EXPECT_TRUE(IsNear(mw.phase_ratio(x), mw(x) / x, 1e-14)) << name << " at " << x;
        }
        // Small-x limits: kbar/k -> slope, d(kbar/k)/dx -> 0.
        EXPECT_TRUE(IsNear(mw.phase_ratio(1e-9), mw.small_k_slope(), 1e-12));
        EXPECT_TRUE(IsNear(mw.phase_ratio(0.0), mw.small_k_slope(), 0.0));
        EXPECT_TRUE(IsNear(mw.phase_ratio_derivative(1e-9), 0.0, 1e-8));
        EXPECT_TRUE(IsNear(mw(1e-8) / 1e-8, mw.small_k_slope(), 1e-8));
      }
    }
  }
}

TEST(ModifiedWavenumber, CubicSplineSlopeIsOneAtIntegerQOnly) {
  // B-spline partition of unity: at integer q the 1D cubic spline's discrete first moment is 1.
  for (double q : {1.0, 2.0, 3.0, 4.0, 5.0}) {
    const ModifiedWavenumber mw = mw_of("cubic", q, LatticeKind::line);
    EXPECT_TRUE(IsNear(mw.small_k_slope(), 1.0, 1e-13)) << "q = " << q;
    EXPECT_TRUE(IsNear(mw.phase_ratio(1e-6), 1.0, 1e-11)) << "q = " << q;
  }
  for (double q : {1.02, 1.5}) {
    const ModifiedWavenumber mw = mw_of("cubic", q, LatticeKind::line);
    EXPECT_GT(std::abs(mw.small_k_slope() - 1.0), 1e-4) << "q = " << q;
  }
  // docs/conventions.md: the raw cubic spline at q = 1.02 on the square lattice is about 1.1 % fast at small k.
  EXPECT_TRUE(IsNear(mw_of("cubic", 1.02, LatticeKind::square).small_k_slope(), 1.011, 1.5e-3));
}

TEST(ModifiedWavenumber, FirstMomentCorrectionMakesTheSlopeOne) {
  for (const auto& name : builtin_kernel_names()) {
    for (LatticeKind kind : all_lattice_kinds) {
      std::vector<Vec3> dirs = {unit_x};
      if (Lattice(kind).dim() >= 2) {
        dirs.push_back(direction_vector(30.0));
        dirs.push_back(direction_vector(45.0));
        dirs.push_back(direction_vector(77.0));
      }
      if (Lattice(kind).dim() == 3) dirs.push_back(direction_vector(20.0, 35.0));
      for (double q : {0.8, 1.02, 1.5, 2.6}) {
        for (const Vec3& e : dirs) {
          for (SymbolForm form : {SymbolForm::directional, SymbolForm::acoustic}) {
            const ModifiedWavenumber mw = mw_of(name, q, kind, e, form, Correction::first_moment);
            EXPECT_TRUE(IsNear(mw.small_k_slope(), 1.0, 1e-13)) << name << " " << Lattice(kind).name() << " q = " << q;
          }
        }
      }
    }
  }
}

/// Independent long-double lattice sum of e.Ghat(x e) for the cubic spline on the square
/// lattice: sum over (i, j) with i^2 + j^2 < (2q)^2 of V sigma/q^3 (-w'(r/q)) (o.e)/r sin(x o.e),
/// with w' from the long-double template and sigma = 10/(7 pi) in long double.
LD cubic_square_sum_ld(LD q, LD theta_deg, LD x) {
  const LD pil = std::numbers::pi_v<LD>;
  const LD th = theta_deg * pil / 180.0L;
  const LD ex_ = std::cos(th), ey = std::sin(th);
  const LD sigma = 10.0L / (7.0L * pil);
  const LD scale = sigma / (q * q * q);
  const int n = static_cast<int>(std::ceil(2.0L * q)) + 1;
  LD s = 0.0L;
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      const LD r2 = LD(i) * i + LD(j) * j;
      if (r2 == 0.0L || r2 >= 4.0L * q * q) continue;
      const LD r = std::sqrt(r2);
      const LD proj = i * ex_ + j * ey;
      s += -scale * shapes::cubic_dwdq(r / q) * proj / r * std::sin(x * proj);
    }
  return s;
}

TEST(ModifiedWavenumber, LargeQAgainstLongDoubleLatticeSum) {
  // q = 20 and 50: about 5000 and 31000 neighbours. The relative error allowed grows with
  // the round-off of summing N terms of both signs in double.
  for (double q : {20.0, 50.0}) {
    for (double theta : {0.0, 45.0, 90.0}) {
      const ModifiedWavenumber mw = mw_of("cubic", q, LatticeKind::square, direction_vector(theta));
      for (double x : {1e-8, 1e-4, 0.01, 0.1, 0.3, 1.0, 2.0, pi}) {
        const LD ref = cubic_square_sum_ld(q, theta, x);
        // kbar is tiny at large k dx for large q (the kernel smooths the wave away): absolute
        // floor 1e-13, relative 1e-11 at small k dx.
        EXPECT_TRUE(IsNear(mw(x), ref, 1e-13L, 1e-11L)) << "q = " << q << ", theta = " << theta << ", k dx = " << x;
      }
    }
    // 0 and 90 degrees are equivalent on the square lattice.
    const ModifiedWavenumber a = mw_of("cubic", q, LatticeKind::square, direction_vector(0.0));
    const ModifiedWavenumber b = mw_of("cubic", q, LatticeKind::square, direction_vector(90.0));
    for (double x : kdx_samples()) EXPECT_TRUE(IsNear(a(x), b(x), 1e-15, 1e-13)) << "q = " << q << ", k dx = " << x;
    // At large q the lattice sum approaches the continuum: slope -> 1.
    EXPECT_TRUE(IsNear(a.small_k_slope(), 1.0, 1e-3)) << "q = " << q;
  }
}

TEST(ModifiedWavenumber, HexagonalLatticeSymmetries) {
  // Six-fold rotation (theta, theta + 60) and the mirror theta -> -theta (and so the mirror
  // about 30 degrees: theta -> 60 - theta).
  for (const auto& name : {"cubic", "quintic", "wendland_c4"}) {
    for (SymbolForm form : {SymbolForm::directional, SymbolForm::acoustic}) {
      for (double theta : {0.0, 7.0, 20.0, 33.0, 51.0}) {
        const ModifiedWavenumber base = mw_of(name, 1.37, LatticeKind::hex, direction_vector(theta), form);
        const ModifiedWavenumber rot = mw_of(name, 1.37, LatticeKind::hex, direction_vector(theta + 60.0), form);
        const ModifiedWavenumber rot2 = mw_of(name, 1.37, LatticeKind::hex, direction_vector(theta + 240.0), form);
        const ModifiedWavenumber mir = mw_of(name, 1.37, LatticeKind::hex, direction_vector(-theta), form);
        const ModifiedWavenumber mir30 = mw_of(name, 1.37, LatticeKind::hex, direction_vector(60.0 - theta), form);
        for (double x : {0.1, 0.7, 1.5, 2.5, pi}) {
          EXPECT_TRUE(IsNear(rot(x), base(x), 1e-13)) << name << " theta " << theta << " x " << x;
          EXPECT_TRUE(IsNear(rot2(x), base(x), 1e-13)) << name << " theta " << theta << " x " << x;
          EXPECT_TRUE(IsNear(mir(x), base(x), 1e-13)) << name << " theta " << theta << " x " << x;
          EXPECT_TRUE(IsNear(mir30(x), base(x), 1e-13)) << name << " theta " << theta << " x " << x;
        }
      }
      // Not isotropic: 0 and 30 degrees differ at large k dx (a test that cannot pass by accident).
      const double d = mw_of(name, 1.37, LatticeKind::hex, direction_vector(0.0), form)(2.5) -
                       mw_of(name, 1.37, LatticeKind::hex, direction_vector(30.0), form)(2.5);
      EXPECT_GT(std::abs(d), 1e-6) << name;
    }
  }
}

TEST(ModifiedWavenumber, DirectionalAndAcousticForms) {
  for (const auto& name : builtin_kernel_names()) {
    // On the axis of the square lattice Ghat is parallel to e: the forms coincide.
    const ModifiedWavenumber d0 = mw_of(name, 1.3, LatticeKind::square, unit_x, SymbolForm::directional);
    const ModifiedWavenumber a0 = mw_of(name, 1.3, LatticeKind::square, unit_x, SymbolForm::acoustic);
    // Along the diagonal too, by the mirror symmetry about it.
    const ModifiedWavenumber d45 =
        mw_of(name, 1.3, LatticeKind::square, direction_vector(45.0), SymbolForm::directional);
    const ModifiedWavenumber a45 = mw_of(name, 1.3, LatticeKind::square, direction_vector(45.0), SymbolForm::acoustic);
    // Off these symmetry axes Ghat is not parallel to e: |Ghat| > |e.Ghat|.
    const ModifiedWavenumber d30 =
        mw_of(name, 1.3, LatticeKind::square, direction_vector(30.0), SymbolForm::directional);
    const ModifiedWavenumber a30 = mw_of(name, 1.3, LatticeKind::square, direction_vector(30.0), SymbolForm::acoustic);
    EXPECT_EQ(a0.form(), SymbolForm::acoustic);
    for (double x : {0.2, 1.0, 2.0, 3.0}) {
      EXPECT_TRUE(IsNear(a0(x), std::abs(d0(x)), 1e-15)) << name << " axis, x " << x;
      EXPECT_TRUE(IsNear(a0.at(x).dkbar, d0.at(x).dkbar, 1e-14)) << name << " axis, x " << x;
      EXPECT_TRUE(IsNear(a45(x), std::abs(d45(x)), 1e-14)) << name << " diagonal, x " << x;
      EXPECT_GE(a30(x), std::abs(d30(x)) - 1e-15) << name << " Cauchy-Schwarz, x " << x;
    }
    // The difference is second order in the transverse part G_perp of Ghat
    // (|Ghat| - e.Ghat ~ |G_perp|^2 / 2|Ghat|), so assert on G_perp/|Ghat| = sqrt(a^2 - d^2)/a:
    // 1e-4 (Gaussian) to 4e-3 (cubic) at k dx = 1.5, far above round-off (~1e-8 here).
    const double a = a30(1.5), dd = d30(1.5);
    EXPECT_GT(std::sqrt(a * a - dd * dd) / a, 5e-5) << name << ": off-axis forms must differ";
  }
}

TEST(ModifiedWavenumber, DirectionsAndParsing) {
  const Vec3 y = direction_vector(90.0);
  EXPECT_EQ(y[0], 0.0);
  EXPECT_EQ(y[1], 1.0);
  EXPECT_EQ(direction_vector(0.0, 90.0)[2], 1.0);
  const Vec3 d = direction_vector(33.0, 12.0);
  EXPECT_TRUE(IsNear(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 1.0, 1e-15));
  EXPECT_TRUE(test::StartsWith(test::cli_message([] { (void)direction_vector(std::nan("")); }), "--theta:"));
  EXPECT_TRUE(test::StartsWith(test::cli_message([] { (void)direction_vector(0.0, INFINITY); }), "--elevation:"));
  EXPECT_EQ(parse_form("directional"), SymbolForm::directional);
  EXPECT_EQ(parse_form("acoustic"), SymbolForm::acoustic);
  EXPECT_EQ(to_string(SymbolForm::acoustic), "acoustic");
  EXPECT_TRUE(test::StartsWith(test::cli_message([] { (void)parse_form("radial"); }), "--form:"));
  const GradientOperator op = sph_gradient(builtin_kernel("cubic"), 1.0, Lattice(LatticeKind::line));
  EXPECT_THROW(ModifiedWavenumber(op, Vec3{0, 0, 0}, SymbolForm::directional), std::invalid_argument);
  // A non-unit direction is normalised.
  const ModifiedWavenumber a(op, Vec3{3.0, 0, 0}, SymbolForm::directional);
  EXPECT_TRUE(IsNear(a(1.0), std::sin(1.0), 1e-15));
}

TEST(ModifiedWavenumber, JetMatchesValueSlopeAndFiniteDifferenceCurvature) {
  const double d = 1e-4;
  for (SymbolForm form : {SymbolForm::directional, SymbolForm::acoustic}) {
    for (LatticeKind kind : all_lattice_kinds) {
      const Vec3 e = kind == LatticeKind::cubic ? direction_vector(20.0, 10.0)
                                                : direction_vector(kind == LatticeKind::line ? 0.0 : 17.0);
      const ModifiedWavenumber mw = mw_of("quintic", 1.3, kind, e, form);
      for (double x : {0.05, 0.4, 1.1, 2.2, 3.0}) {
        const auto j = mw.jet(x);
        EXPECT_TRUE(IsNear(j[0], mw.at(x).kbar, 1e-14)) << "x " << x;
        EXPECT_TRUE(IsNear(j[1], mw.at(x).dkbar, 1e-13)) << "x " << x;
        const double fd2 = (mw.at(x + d).dkbar - mw.at(x - d).dkbar) / (2 * d);
        EXPECT_TRUE(IsNear(j[2], fd2, 1e-6)) << "x " << x;
      }
    }
  }
}

TEST(ModifiedWavenumber, SeriesConstructorEqualsTheOperatorPath) {
  // The cd4 stencil along x: kbar dx = 2 (2/3 sin x - 1/12 sin 2x).
  const ModifiedWavenumber from_op(stencil_gradient(stencil("cd4"), Lattice(LatticeKind::line)), direction_vector(0.0),
                                   SymbolForm::directional);
  const ModifiedWavenumber from_series({1.0, 2.0}, {4.0 / 3.0, -1.0 / 6.0});
  for (double x : {1e-8, 0.3, 1.0, 2.5, 3.1}) {
    EXPECT_TRUE(IsNear(from_series(x), from_op(x), 1e-15)) << "x " << x;
    EXPECT_TRUE(IsNear(from_series.at(x).dkbar, from_op.at(x).dkbar, 1e-15)) << "x " << x;
  }
  EXPECT_THROW(ModifiedWavenumber({1.0, 2.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(ModifiedWavenumber({0.0}, {1.0}), std::invalid_argument);
}

TEST(ModifiedWavenumber, ComplexArgumentContinuesTheDirectionalSymbol) {
  const Lattice square(LatticeKind::square);
  const GradientOperator op = sph_gradient(builtin_kernel("quintic"), 1.3, square);
  const Vec3 e = direction_vector(20.0);
  const ModifiedWavenumber mw(op, e, SymbolForm::directional);
  // On the real axis: the real symbol.
  for (double x : {0.0, 0.3, 1.1, 2.9}) {
    const ComplexSymbolValue v = mw.at(std::complex<double>(x, 0.0));
    EXPECT_NEAR(v.kbar.real(), mw.at(x).kbar, 1e-14) << x;
    EXPECT_NEAR(v.dkbar.real(), mw.at(x).dkbar, 1e-13) << x;
    EXPECT_EQ(v.kbar.imag(), 0.0);
  }
  // Off it: the sine series summed independently over the operator's offsets (sin is odd, so
  // sum_j e.w_j sin(z e.o_j) over all j is the merged series), and dkbar its complex derivative.
  for (const std::complex<double> z : {std::complex<double>(0.8, -0.2), std::complex<double>(2.0, 0.5)}) {
    std::complex<double> ref = 0.0;
    for (std::size_t j = 0; j < op.offsets.size(); ++j) {
      const double s = e[0] * op.offsets[j][0] + e[1] * op.offsets[j][1] + e[2] * op.offsets[j][2];
      const double c = e[0] * op.weights[j][0] + e[1] * op.weights[j][1] + e[2] * op.weights[j][2];
      ref += c * std::sin(s * z);
    }
    EXPECT_LT(std::abs(mw.at(z).kbar - ref), 1e-12 * std::abs(ref)) << z;
    const double h = 1e-6;
    const std::complex<double> fd = (mw.at(z + h).kbar - mw.at(z - h).kbar) / (2 * h);
    EXPECT_LT(std::abs(fd - mw.at(z).dkbar), 1e-7) << z;
  }
  // |Ghat| is not analytic: the acoustic form refuses, naming the form.
  const ModifiedWavenumber ac(op, e, SymbolForm::acoustic);
  try {
    (void)ac.at(std::complex<double>(0.5, 0.1));
    FAIL() << "the acoustic form continued to a complex argument";
  } catch (const invalid_input& err) {
    EXPECT_EQ(err.parameter(), "form");
  }
}

}  // namespace
}  // namespace sphdrp
