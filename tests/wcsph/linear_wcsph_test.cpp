// The moving-particle WCSPH analysis (sphdrp/wcsph/linear_wcsph.hpp) against what it must
// reproduce: the fixed-particle acoustic symbol |Ghat|/k (R = 0, continuity density, no
// dissipation), ndspmhd's closed-form 1D relation (summation density, R = 1), the continuum
// limits of the viscous and diffusive terms, the exactness of continuity = summation on a
// lattice, the RK4 spectral mapping, the unit modulus of the symplectic schemes, and the
// conservative route against the general eigen-decomposition.
#include "sphdrp/wcsph/linear_wcsph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "common/test_support.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/dispersion/modified_wavenumber.hpp"

namespace sphdrp::wcsph {
namespace {

using test::IsNear;

struct Geometry {
  LatticeKind lattice;
  double theta, elevation;
};

const std::vector<Geometry>& geometries() {
  static const std::vector<Geometry> g = {{LatticeKind::line, 0, 0},
                                          {LatticeKind::square, 0, 0},
                                          {LatticeKind::square, 30, 0},
                                          {LatticeKind::hex, 17, 0},
                                          {LatticeKind::cubic, 20, 10}};
  return g;
}

const Mode& mode_of(const std::vector<Mode>& modes, ModeKind kind) {
  for (const Mode& m : modes)
    if (m.kind == kind) return m;
  throw std::logic_error("no such mode");
}

Vec3 scaled(const Vec3& e, double x) { return {x * e[0], x * e[1], x * e[2]}; }

// The semi-discrete omega^2 of a mode's reported root (negative when it grows).
double omega_squared(const Mode& m) {
  return m.propagating ? m.omega.real() * m.omega.real() : -m.omega.imag() * m.omega.imag();
}

TEST(LinearWcsph, ZeroBackgroundPressureGivesTheFixedParticleAcousticSymbol) {
  // The exact identity: c_phase of the longitudinal mode is |Ghat(k)|/k of `sphdrp curve
  // --form acoustic` (same kernel, q, lattice, direction, correction), for both density forms;
  // the transverse modes have omega = 0 exactly.
  const Kernel kernel = builtin_kernel("cubic");
  for (const Geometry& g : geometries())
    for (Correction corr : {Correction::none, Correction::first_moment})
      for (DensityForm density : {DensityForm::continuity, DensityForm::summation}) {
        // Summation density is not corrected (it sums W, not grad W): with the correction its
        // omega^2 is l |Ghat|^2, not (l |Ghat|)^2.
        if (density == DensityForm::summation && corr == Correction::first_moment) continue;
        const Lattice lattice(g.lattice);
        Model model;
        model.q = 1.3;
        model.density = density;
        model.correction = corr;
        const LinearWcsph w(kernel, lattice, model);
        const Vec3 e = direction_vector(g.theta, g.elevation);
        const ModifiedWavenumber mw(with_correction(sph_gradient(kernel, 1.3, lattice), corr), e, SymbolForm::acoustic);
        for (double x : {0.05, 0.7, 1.9, 3.0}) {
          const std::vector<ModeRow> rows = mode_rows(w, x, e);
          for (const ModeRow& r : rows) {
            if (r.kind == ModeKind::longitudinal) {
              EXPECT_TRUE(IsNear(r.c_phase, mw.at(x).kbar / x, 1e-12, 1e-12)) << lattice.name() << " x = " << x;
              EXPECT_TRUE(IsNear(r.c_group, mw.at(x).dkbar, 1e-6)) << lattice.name() << " x = " << x;
            } else {
              EXPECT_EQ(r.c_phase, 0.0);
            }
            EXPECT_EQ(r.growth_rate, 0.0) << to_string(r.kind);
            EXPECT_FALSE(r.unstable);
          }
          EXPECT_EQ(rows.size(),
                    static_cast<std::size_t>(lattice.dim() + (density == DensityForm::continuity ? 1 : 0)));
          // The general eigen-decomposition agrees with the conservative route.
          const Mode lg = mode_of(w.modes(scaled(e, x), true), ModeKind::longitudinal);
          EXPECT_TRUE(IsNear(lg.omega.real(), mw.at(x).kbar, 1e-10, 1e-10)) << lattice.name() << " x = " << x;
          EXPECT_TRUE(IsNear(lg.omega.imag(), 0.0, 1e-10));
        }
      }
}

// ndspmhd (utils/kernelstability1D.f90, function omegasq1D) evaluates, for particles on a line
// of spacing psep with mass m = rho0 psep and the isothermal pressure P = c_s^2 rho (P0 = rho0 c_s^2,
// gamma = 1), the closed form
//   omega^2 = 2 (m/rho0) (P0/rho0) sum_j (1 - cos k x_j) W''(x_j)
//             - (m/rho0)^2 (2 P0/rho0 - c_s^2) (sum_j sin(k x_j) W'(x_j))^2,
// the summation-density, symmetric-momentum relation of Morris (1996): the first sum is the
// background pressure acting through the kernel's second derivative, the second the pressure
// gradient of the summation density, (1 - 2R) c_s^2 Ghat^2 with R = P0/(rho0 c_s^2) = 1 here.
// ndspmhd interpolates W', W'' from tables in q^2; this transcription evaluates the kernel
// exactly, so the agreement is to rounding (1e-12 relative to k^2), not to a table's spacing.
double ndspmhd_omega_squared(const Kernel& kernel, double h, double kx, double background) {
  const double psep = 1.0, rho0 = 1.0, cs2 = 1.0, pmass = rho0 * psep, p0 = background * rho0 * cs2;
  double sum1 = 0.0, sum2 = 0.0;
  for (int j = -40; j <= 40; ++j) {
    const double dx = j * psep, r = std::abs(dx);
    if (j == 0) continue;
    const double sign = dx > 0 ? 1.0 : -1.0;
    sum1 += (1.0 - std::cos(kx * dx)) * kernel.second_derivative(r, h, 1);
    sum2 += std::sin(kx * dx) * kernel.derivative(r, h, 1) * sign;
  }
  return 2.0 * (pmass / rho0) * (p0 / rho0) * sum1 - std::pow(pmass / rho0, 2) * (2.0 * p0 / rho0 - cs2) * sum2 * sum2;
}

TEST(LinearWcsph, AgreesWithNdspmhdsOneDimensionalRelation) {
  const Kernel kernel = builtin_kernel("cubic");
  const Lattice line(LatticeKind::line);
  for (double h : {1.0, 1.2, 1.5, 2.0, 2.6})
    for (double R : {1.0, 0.4}) {
      Model model;
      model.q = h;
      model.background_pressure = R;
      model.density = DensityForm::summation;
      const LinearWcsph w(kernel, line, model);
      for (double kx : {0.2, 1.0, 2.0, 3.0, pi}) {
        const double expected = ndspmhd_omega_squared(kernel, h, kx, R);
        const double got = omega_squared(mode_of(w.modes({kx, 0, 0}), ModeKind::longitudinal));
        EXPECT_TRUE(IsNear(got, expected, 1e-12 * kx * kx)) << "h = " << h << " k dx = " << kx << " R = " << R;
      }
    }
}

TEST(LinearWcsph, PairingFollowsTheKernelsFourierTransform) {
  // R = 1, summation density. On the line the cubic spline (Fourier transform sinc^4 >= 0) and
  // Wendland C2 keep omega^2 >= 0 for h/dx in [1, 4]: no pairing in 1D (Dehnen & Aly 2012 tie
  // pairing to a negative Fourier transform). On the square lattice the cubic spline's
  // longitudinal mode grows at k dx = pi from q = 1.6 (36 neighbours; stable at q = 1.5) and
  // Wendland C2's does not (README; the transverse modes of the square lattice are another
  // matter: a compressed square lattice buckles).
  auto max_growth = [](const std::string& name, LatticeKind lk, double h, ModeKind kind) {
    const Lattice lattice(lk);
    Model model;
    model.q = h;
    model.background_pressure = 1.0;
    model.density = DensityForm::summation;
    const LinearWcsph w(builtin_kernel(name), lattice, model);
    double hi = 0.0;
    for (int th = 0; th <= (lattice.dim() == 1 ? 0 : 45); th += 5)
      for (int i = 1; i <= 16; ++i)
        hi = std::max(hi, mode_of(w.modes(scaled(direction_vector(th), pi * i / 16)), kind).omega.imag());
    return hi;
  };
  for (double h = 1.0; h <= 4.0; h += 0.25) {
    EXPECT_EQ(max_growth("cubic", LatticeKind::line, h, ModeKind::longitudinal), 0.0) << "h = " << h;
    EXPECT_EQ(max_growth("wendland_c2", LatticeKind::line, h, ModeKind::longitudinal), 0.0) << "h = " << h;
  }
  EXPECT_EQ(max_growth("cubic", LatticeKind::square, 1.5, ModeKind::longitudinal), 0.0);
  EXPECT_GT(max_growth("cubic", LatticeKind::square, 1.6, ModeKind::longitudinal), 0.01);
  EXPECT_GT(max_growth("cubic", LatticeKind::square, 2.5, ModeKind::longitudinal), 0.1);
  for (double h : {1.6, 2.0, 2.5, 3.0})
    EXPECT_EQ(max_growth("wendland_c2", LatticeKind::square, h, ModeKind::longitudinal), 0.0) << "h = " << h;
}

TEST(LinearWcsph, TransverseModeAndBackgroundPressure) {
  // At R = 0 the transverse mode has no restoring force (omega = 0). With R > 0 it feels
  // 2 R e.Hs.e (Hs the lattice sum of the kernel's Hessian): on the square lattice's axis the
  // transverse stiffness is the yy element, here recomputed from the kernel directly.
  const Kernel kernel = builtin_kernel("cubic");
  const Lattice square(LatticeKind::square);
  const double q = 1.3;
  for (double R : {0.0, 0.5, 1.0}) {
    Model model;
    model.q = q;
    model.background_pressure = R;
    const LinearWcsph w(kernel, square, model);
    for (double x : {0.4, 1.5, 3.0}) {
      double hyy = 0.0;
      for (const Offset& o : square.neighbours(2.0 * q)) {
        const double dw = kernel.derivative(o.r, q, 2), d2w = kernel.second_derivative(o.r, q, 2);
        const double yy = o.x[1] * o.x[1] / (o.r * o.r);
        hyy += (d2w * yy + dw / o.r * (1.0 - yy)) * (1.0 - std::cos(x * o.x[0]));
      }
      const double expected = 2.0 * R * hyy;  // omega^2 = -K_yy = 2 R Hs_yy
      const Mode t = mode_of(w.modes({x, 0, 0}), ModeKind::transverse);
      EXPECT_TRUE(IsNear(omega_squared(t), expected, 1e-13)) << "R = " << R << " x = " << x;
      if (R == 0.0) {
        EXPECT_EQ(t.omega, Complex(0.0, 0.0));
      }
    }
  }
}

TEST(LinearWcsph, MomentumFormsDifferOnceThereIsABackgroundPressure) {
  // eq12 with the lattice volume misses the -2R Ghat^2 of the symmetric form's 1/rho^2, so its
  // long-wave sound speed is sqrt(1 + 2R) (README.md); the symmetric form keeps c0. At q = 2 the
  // cubic spline's lattice sums are within 3e-5 of their integrals (at q = 1.5 the Hessian's
  // second moment is 21 % short: c_phase 0.89).
  const Kernel kernel = builtin_kernel("cubic");
  const Lattice line(LatticeKind::line);
  const double R = 0.5, x = 0.01;
  Model sym;
  sym.q = 2.0;
  sym.background_pressure = R;
  Model eq12 = sym;
  eq12.momentum = MomentumForm::eq12;
  const double cs = mode_rows(LinearWcsph(kernel, line, sym), x, {1, 0, 0})[0].c_phase;
  const double ce = mode_rows(LinearWcsph(kernel, line, eq12), x, {1, 0, 0})[0].c_phase;
  EXPECT_NEAR(cs, 1.0, 1e-4);
  EXPECT_NEAR(ce / cs, std::sqrt(1.0 + 2.0 * R), 1e-4);
  Model zero = eq12;
  zero.background_pressure = 0.0;
  Model zero_sym = sym;
  zero_sym.background_pressure = 0.0;
  EXPECT_EQ(mode_rows(LinearWcsph(kernel, line, zero), 1.0, {1, 0, 0})[0].c_phase,
            mode_rows(LinearWcsph(kernel, line, zero_sym), 1.0, {1, 0, 0})[0].c_phase);
}

TEST(LinearWcsph, SummationAndContinuityDensityAgreeAtEveryK) {
  // On the lattice the continuity equation is the time derivative of the summation density at
  // first order, so the mechanical roots coincide (continuity adds the density root), with
  // viscosity too (general eigen-decomposition).
  const Kernel kernel = builtin_kernel("quintic");
  const Lattice hex(LatticeKind::hex);
  const Vec3 e = direction_vector(11.0);
  for (double alpha : {0.0, 0.3}) {
    Model cont;
    cont.q = 1.1;
    cont.background_pressure = 0.7;
    cont.alpha = alpha;
    cont.viscosity = 0.02;
    Model summ = cont;
    summ.density = DensityForm::summation;
    const LinearWcsph wc(kernel, hex, cont), ws(kernel, hex, summ);
    for (double x : {0.1, 1.2, 2.9}) {
      const auto rc = mode_rows(wc, x, e), rs = mode_rows(ws, x, e);
      ASSERT_EQ(rc.size(), 3u);
      ASSERT_EQ(rs.size(), 2u);
      for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(rc[i].kind, rs[i].kind);
        EXPECT_TRUE(IsNear(rc[i].c_phase, rs[i].c_phase, 1e-9)) << x;
        EXPECT_TRUE(IsNear(rc[i].growth_rate, rs[i].growth_rate, 1e-9)) << x;
      }
      EXPECT_EQ(rc[2].kind, ModeKind::density);
      EXPECT_TRUE(IsNear(rc[2].growth_rate, 0.0, 1e-9));
    }
  }
}

TEST(LinearWcsph, ViscositiesDampAtTheirContinuumRates) {
  // Long waves on the square lattice (cubic spline, q = 3): Morris's term is nu Laplacian v, so
  // sound decays at nu k^2 / 2 and a transverse velocity at nu k^2; Monaghan's alpha term is
  // (alpha h c0 / (2 (d + 2))) (Laplacian v + 2 grad div v), a transverse velocity decaying at
  // alpha h c0 k^2 / 8 in 2D, sound at 3 alpha h c0 k^2 / 16. Units: growth_rate = Im omega dx/c0,
  // nu in c0 dx. Within 3 %: the 0.01 h^2 of the denominators and the lattice sums cost 1.5-2 %
  // at q = 3 (6 % for Monaghan's transverse rate at q = 1.5).
  const Kernel kernel = builtin_kernel("cubic");
  const Lattice square(LatticeKind::square);
  const double q = 3.0, x = 0.05, nu = 0.1, alpha = 0.2;
  auto fastest = [](const Mode& m) {
    double lo = 0.0;
    for (const Complex& w : m.roots) lo = std::min(lo, w.imag());
    return lo;
  };
  Model morris;
  morris.q = q;
  morris.viscosity = nu;
  const LinearWcsph wm(kernel, square, morris);
  const auto mm = wm.modes({x, 0, 0});
  EXPECT_TRUE(IsNear(mode_of(mm, ModeKind::longitudinal).omega.imag(), -0.5 * nu * x * x, 0.0, 0.03));
  EXPECT_TRUE(IsNear(fastest(mode_of(mm, ModeKind::transverse)), -nu * x * x, 0.0, 0.03));
  // The transverse mode reports its slower root: the static displacement, omega = 0.
  EXPECT_TRUE(IsNear(mode_of(mm, ModeKind::transverse).omega.imag(), 0.0, 1e-12));
  Model monaghan;
  monaghan.q = q;
  monaghan.alpha = alpha;
  const auto ma = LinearWcsph(kernel, square, monaghan).modes({x, 0, 0});
  EXPECT_TRUE(IsNear(fastest(mode_of(ma, ModeKind::transverse)), -alpha * q * x * x / 8.0, 0.0, 0.03));
  // Longitudinal: (1 + 2) alpha h / 8 k^2 / 2.
  EXPECT_TRUE(IsNear(mode_of(ma, ModeKind::longitudinal).omega.imag(), -3.0 * alpha * q * x * x / 16.0, 0.0, 0.03));
}

TEST(LinearWcsph, DensityDiffusionDampsDensityAndSound) {
  // Molteni & Colagrossi: the continuity equation gains D Laplacian rho with D = delta h c0, so
  // sound decays at delta h k^2 / 2. The density root is a displacement the continuity density
  // does not follow: at R = 0 nothing acts on it (omega = 0); with R > 0 the diffusion damps it.
  // Antuono's renormalised term cancels the k^2 part: its damping of long waves is smaller by
  // orders of magnitude. With R > 1/2 in the symmetric form the density term's coefficient
  // 1 - 2R is negative and the diffusion's lag makes sound grow at (2R - 1) delta h k^2 / 2
  // (README.md), which eq12 (coefficient 1) does not.
  const Kernel kernel = builtin_kernel("cubic");
  const Lattice square(LatticeKind::square), line(LatticeKind::line);
  const double delta = 0.1;
  Model mol;
  mol.q = 3.0;
  mol.diffusion = Diffusion::molteni;
  mol.delta = delta;
  Model ant = mol;
  ant.diffusion = Diffusion::antuono;
  const LinearWcsph wm(kernel, square, mol), wa(kernel, square, ant);
  const double x = 0.05;
  EXPECT_TRUE(
      IsNear(mode_of(wm.modes({x, 0, 0}), ModeKind::longitudinal).omega.imag(), -0.5 * delta * 3.0 * x * x, 0.0, 0.03));
  for (double k : {0.3, 1.0}) {  // (at k dx = 2.5 the sound is overdamped: three real roots)
    const auto m = wm.modes({k, 0, 0});
    EXPECT_EQ(mode_of(m, ModeKind::density).omega, Complex(0.0, 0.0)) << k;
    EXPECT_LT(mode_of(m, ModeKind::longitudinal).omega.imag(), 0.0) << k;
  }
  const double am = mode_of(wa.modes({0.1, 0, 0}), ModeKind::longitudinal).omega.imag();
  const double mmol = mode_of(wm.modes({0.1, 0, 0}), ModeKind::longitudinal).omega.imag();
  EXPECT_LE(am, 0.0);
  EXPECT_LT(std::abs(am), 0.05 * std::abs(mmol));
  for (double R : {0.5, 1.0}) {
    Model m = mol;
    m.q = 1.2;
    m.background_pressure = R;
    const LinearWcsph w(kernel, line, m);
    for (double k : {0.3, 1.0, 2.5}) EXPECT_LT(mode_of(w.modes({k, 0, 0}), ModeKind::density).omega.imag(), -1e-3);
    const double grow = mode_of(w.modes({0.05, 0, 0}), ModeKind::longitudinal).omega.imag();
    EXPECT_TRUE(IsNear(grow, (2.0 * R - 1.0) * delta * 1.2 * 0.05 * 0.05 / 2.0, 1e-7, 0.05)) << R;
    m.momentum = MomentumForm::eq12;
    EXPECT_LT(mode_of(LinearWcsph(kernel, line, m).modes({0.05, 0, 0}), ModeKind::longitudinal).omega.imag(), 0.0);
  }
}

TEST(LinearWcsph, Rk4IsTheTaylorPolynomialOfTheSystem) {
  // A = sum_{n <= 4} (C M)^n / n!, so its eigenvalues are R(C mu) for the eigenvalues mu of M.
  const Kernel kernel = builtin_kernel("wendland_c2");
  const Lattice square(LatticeKind::square);
  Model model;
  model.q = 1.4;
  model.background_pressure = 0.3;
  model.alpha = 0.1;
  model.diffusion = Diffusion::antuono;
  model.delta = 0.1;
  model.scheme = Scheme::rk4;
  model.cfl = 0.4;
  const LinearWcsph w(kernel, square, model);
  const Vec3 k = scaled(direction_vector(25.0), 1.7);
  const int n = w.state_size();
  const std::vector<Complex> m = w.system_matrix(k), a = w.amplification_matrix(k);
  // The polynomial by repeated products, independently of the library's Horner form.
  std::vector<Complex> term(static_cast<std::size_t>(n * n)), sum(static_cast<std::size_t>(n * n));
  for (int i = 0; i < n; ++i)
    term[static_cast<std::size_t>(i * n + i)] = sum[static_cast<std::size_t>(i * n + i)] = 1.0;
  for (int p = 1; p <= 4; ++p) {
    std::vector<Complex> next(static_cast<std::size_t>(n * n));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l)
          next[static_cast<std::size_t>(i * n + j)] +=
              term[static_cast<std::size_t>(i * n + l)] * m[static_cast<std::size_t>(l * n + j)] * (model.cfl / p);
    term = next;
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += term[i];
  }
  for (std::size_t i = 0; i < sum.size(); ++i) EXPECT_LT(std::abs(sum[i] - a[i]), 1e-13) << i;
}

TEST(LinearWcsph, SymplecticSchemesKeepTheUnitCircleWithoutDissipation) {
  // Leapfrog (kick-drift) and Verlet (kick-drift-kick) conserve a quadratic invariant: without
  // viscosity or diffusion every eigenvalue of one step lies on the unit circle below the CFL
  // limit; viscosity moves them inside. The general eigen-decomposition (defective at the
  // transverse mode's double root 1) is resolved to sqrt(eps).
  // (R = 0 here: with R > 0 the hexagonal lattice's transverse mode may grow, a property of the
  // equations, not of the schemes; the line at R = 1 is stable and is checked too.)
  const Kernel kernel = builtin_kernel("cubic");
  const Lattice hex(LatticeKind::hex), line(LatticeKind::line);
  const Vec3 e = direction_vector(7.0);
  for (Scheme s : {Scheme::leapfrog, Scheme::verlet}) {
    Model on_line;
    on_line.q = 1.2;
    on_line.background_pressure = 1.0;
    on_line.scheme = s;
    on_line.cfl = 0.5;
    for (double x : {0.3, 1.4, 3.0})
      for (const Mode& m : LinearWcsph(kernel, line, on_line).modes({x, 0, 0}, true))
        for (const Complex& r : m.roots) EXPECT_TRUE(IsNear(r.imag(), 0.0, 1e-12)) << to_string(s) << " " << x;
    Model model;
    model.q = 1.2;
    model.scheme = s;
    model.cfl = 0.5;
    const LinearWcsph w(kernel, hex, model);
    for (double x : {0.3, 1.4, 3.0}) {
      for (const Mode& m : w.modes(scaled(e, x)))
        for (const Complex& r : m.roots) EXPECT_TRUE(IsNear(r.imag(), 0.0, 1e-14)) << to_string(s) << " " << x;
      for (const Mode& m : w.modes(scaled(e, x), true))
        for (const Complex& r : m.roots) EXPECT_TRUE(IsNear(r.imag(), 0.0, 1e-6)) << to_string(s) << " " << x;
      // The general route's longitudinal pair agrees with the closed form.
      const Mode c = mode_of(w.modes(scaled(e, x)), ModeKind::longitudinal);
      const Mode g = mode_of(w.modes(scaled(e, x), true), ModeKind::longitudinal);
      EXPECT_TRUE(IsNear(g.omega.real(), c.omega.real(), 1e-10)) << x;
    }
    Model damped = model;
    damped.viscosity = 0.05;
    const Mode lm = mode_of(LinearWcsph(kernel, hex, damped).modes(scaled(e, 1.0)), ModeKind::longitudinal);
    EXPECT_LT(lm.omega.imag(), -1e-4);
  }
  // Past the leapfrog's limit (omega C > 2) the longitudinal mode grows and is flagged.
  Model fast;
  fast.q = 1.2;
  fast.scheme = Scheme::leapfrog;
  fast.cfl = 6.0;
  const auto rows = mode_rows(LinearWcsph(kernel, hex, fast), 1.5, e);
  EXPECT_TRUE(rows[0].unstable);
  EXPECT_GT(rows[0].growth_rate, 0.0);
}

TEST(LinearWcsph, FullyDiscreteTendsToSemiDiscreteAsTheStepShrinks) {
  const Kernel kernel = builtin_kernel("cubic");
  const Lattice cubic(LatticeKind::cubic);
  const Vec3 e = direction_vector(15.0, 5.0);
  Model semi;
  semi.q = 1.2;
  semi.background_pressure = 0.5;
  semi.alpha = 0.05;
  semi.diffusion = Diffusion::molteni;
  semi.delta = 0.1;
  const auto ref = mode_rows(LinearWcsph(kernel, cubic, semi), 1.0, e);
  for (Scheme s : {Scheme::leapfrog, Scheme::rk4, Scheme::verlet}) {
    Model m = semi;
    m.scheme = s;
    m.cfl = 1e-3;
    const auto rows = mode_rows(LinearWcsph(kernel, cubic, m), 1.0, e);
    ASSERT_EQ(rows.size(), ref.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(rows[i].kind, ref[i].kind);
      EXPECT_TRUE(IsNear(rows[i].c_phase, ref[i].c_phase, 1e-3)) << to_string(s) << " " << to_string(rows[i].kind);
      EXPECT_TRUE(IsNear(rows[i].growth_rate, ref[i].growth_rate, 1e-3)) << to_string(s);
    }
  }
}

}  // namespace
}  // namespace sphdrp::wcsph
