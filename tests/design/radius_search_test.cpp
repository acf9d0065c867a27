// Tests of the support radius of a design (design.hpp: shells_within, shell_radius,
// no_new_shell_warning; design_kernel with target_ppw): the shells a radius holds against a
// brute-force count of the lattice distances, a radius that adds no shell designs exactly what
// the smaller one does and says so, the target-PPW search stops at the smallest sufficient
// shell, an unreachable target names the best PPW and its radius, and hostile values are
// refused by name. All designs are on the line (a few variables: milliseconds each).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "common/test_support.hpp"
#include "design/design_fixtures.hpp"
#include "design/invalid_input_of.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/design/design.hpp"
#include "sphdrp/kernels/kernel_file.hpp"

namespace sphdrp {
namespace {

using test::Contains;
using test::invalid_input_of;
using test::StartsWith;

// The square (i^2 + j^2) or hexagonal (i^2 + i j + j^2) lattice distances whose square is below
// r2max, counted here without the Lattice class.
std::vector<double> rs_plane_distances(bool hex, int r2max) {
  std::set<int> n2;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j) {
      const int v = hex ? i * i + i * j + j * j : i * i + j * j;
      if (v > 0 && v < r2max) n2.insert(v);
    }
  std::vector<double> out;
  for (int v : n2) out.push_back(std::sqrt(static_cast<double>(v)));
  return out;
}

TEST(RadiusShells, ShellRadiiAreOnePerLatticeDistance) {
  for (const bool hex : {false, true}) {
    const Lattice lat(hex ? LatticeKind::hex : LatticeKind::square);
    const std::vector<double> d = rs_plane_distances(hex, 49);  // distances below 7
    const std::vector<double> radii = design::shell_radii(lat, 6.0);
    std::vector<double> expected;
    for (std::size_t i = 0; i + 1 < d.size(); ++i) {
      const double gap = d[i + 1] - d[i];
      const double R = std::round((d[i] + (gap > 0.12 ? 0.1 : gap / 2.0)) * 1000.0) / 1000.0;
      if (R <= 6.0) expected.push_back(R);
    }
    ASSERT_EQ(radii.size(), expected.size()) << lat.name();
    for (std::size_t i = 0; i < radii.size(); ++i) {
      EXPECT_DOUBLE_EQ(radii[i], expected[i]) << lat.name() << " shell " << i;
      // Each radius holds exactly the first i + 1 distances.
      EXPECT_EQ(design::shells_within(lat, radii[i]).count, static_cast<int>(i + 1)) << lat.name();
    }
  }
  // The square lattice's first ones: 1, sqrt 2, 2, sqrt 5, sqrt 8, 3, sqrt 10 (+ 0.1 dx).
  const std::vector<double> sq = design::shell_radii(Lattice(LatticeKind::square), 3.3);
  EXPECT_EQ(sq, (std::vector<double>{1.1, 1.514, 2.1, 2.336, 2.928, 3.1, 3.262}));
  // The cubic lattice's sqrt 26 and sqrt 27 are 0.097 dx apart: halfway between them.
  EXPECT_DOUBLE_EQ(design::shell_radius(Lattice(LatticeKind::cubic), std::sqrt(26.0)), 5.148);
  // The default radius 3.1 is the square lattice's shell radius of 3 (sqrt 10 = 3.162 is next).
  EXPECT_DOUBLE_EQ(design::shell_radius(Lattice(LatticeKind::square), 3.0), 3.1);
  EXPECT_EQ(design::shell_radii(Lattice(LatticeKind::line), 4.5), (std::vector<double>{1.1, 2.1, 3.1, 4.1}));
}

TEST(RadiusShells, WhatARadiusHolds) {
  const design::Shells line = design::shells_within(Lattice(LatticeKind::line), 3.6);
  EXPECT_EQ(line.count, 3);
  EXPECT_DOUBLE_EQ(line.last, 3.0);
  EXPECT_DOUBLE_EQ(line.next, 4.0);
  EXPECT_DOUBLE_EQ(line.equivalent, 3.1);
  // On the square lattice R = 3.6 holds sqrt 10 = 3.162 too (and not sqrt 13 = 3.606).
  const design::Shells sq = design::shells_within(Lattice(LatticeKind::square), 3.6);
  EXPECT_EQ(sq.count, 7);
  EXPECT_DOUBLE_EQ(sq.last, std::sqrt(10.0));
  EXPECT_DOUBLE_EQ(sq.next, std::sqrt(13.0));
  EXPECT_DOUBLE_EQ(sq.equivalent, 3.262);
  // A lattice distance itself is outside (neighbours are r < R): R = 3 holds 1 and 2.
  EXPECT_EQ(design::shells_within(Lattice(LatticeKind::line), 3.0).count, 2);
}

TEST(RadiusShells, ALargerRadiusWithoutANewShellDesignsTheSameAndSaysSo) {
  design::DesignRequest small = test::line_request();  // R = 3.1
  design::DesignRequest large = small;
  large.radius = 3.6;
  EXPECT_EQ(design::no_new_shell_warning(small), "");
  const std::string w = design::no_new_shell_warning(large);
  EXPECT_EQ(w,
            "radius 3.6 adds no lattice shell over radius 3.1: on the line lattice both hold the same 3 shells (the "
            "last at 3 dx), hence the same lattice operator and k*dx; the next radius that adds a shell is above 4 dx "
            "(e.g. 4.1)");
  const design::DesignResult a = design::design_kernel(small);
  const design::DesignResult b = design::design_kernel(large);
  EXPECT_TRUE(a.warnings.empty());
  ASSERT_EQ(b.warnings, std::vector<std::string>{w});
  EXPECT_EQ(b.file.notes.front(), w);
  // Same operator: the same k*dx (the design variables are dW/dr at the same distances).
  EXPECT_NEAR(b.file.achieved.kstar_dx, a.file.achieved.kstar_dx, 1e-9);
  EXPECT_EQ(b.file.achieved.neighbours, a.file.achieved.neighbours);
  // Only the shape between and beyond the shells differs: q = R/2 and the support.
  EXPECT_DOUBLE_EQ(b.file.design_q, 1.8);
  // A robust or nonnegative design depends on more than the shells: no warning.
  large.nonneg = true;
  EXPECT_EQ(design::no_new_shell_warning(large), "");
  large.nonneg = false;
  large.robust_q = 0.02;
  EXPECT_EQ(design::no_new_shell_warning(large), "");
  // Past the next shell's radius the warning names it, not 3.1.
  large.robust_q.reset();
  large.radius = 4.5;
  EXPECT_TRUE(StartsWith(design::no_new_shell_warning(large), "radius 4.5 adds no lattice shell over radius 4.1:"));
}

TEST(RadiusShells, OnTheSquareLatticeARadiusWithoutANewAxisHarmonicWarns) {
  // R = 3.6 adds sqrt 10 over R = 3.1, but along x the neighbours still project onto 1, 2, 3:
  // the axis symbol is a 3-harmonic sine series, bounded by the line design at R = 3.1.
  design::DesignRequest r = test::line_request();
  r.lattice = LatticeKind::square;
  EXPECT_EQ(design::no_new_shell_warning(r), "");  // R = 3.1
  r.radius = 3.6;
  const std::string w = design::no_new_shell_warning(r);
  EXPECT_TRUE(StartsWith(w,
                         "radius 3.6 adds no axis harmonic over radius 3.1: along the x axis of the square lattice the "
                         "symbol is a sine series of the harmonics 1..3 for every R in (3, 4], whatever the other "
                         "shells, so k*dx cannot exceed what those harmonics reach on the line lattice (k*dx = 1.5385, "
                         "PPW 4.084); the next radius that adds one is above 4 dx (e.g. 4.1)"))
      << w;
  r.radius = 3.262;  // a new shell, no new harmonic
  EXPECT_TRUE(StartsWith(design::no_new_shell_warning(r), "radius 3.262 adds no axis harmonic over radius 3.1:"));
}

TEST(RadiusShells, TheCriterionNoteSaysWhichSuitsTimeDomainRuns) {
  design::DesignRequest r = test::line_request();
  EXPECT_TRUE(Contains(design::criterion_note(r), "for time-domain runs use criterion phase"));
  r.criterion = Criterion::phase;
  EXPECT_TRUE(Contains(design::criterion_note(r), "this suits time-domain runs"));
  // An abs design's file carries the note; a phase design's does not need it.
  EXPECT_TRUE(Contains(design::design_kernel(test::line_request()).file.notes.back(), "criterion abs"));
}

// ---- the target-PPW search ----------------------------------------------------------------

design::DesignRequest rs_target(double ppw) {
  design::DesignRequest r = test::line_request();
  r.target_ppw = ppw;
  return r;
}

TEST(RadiusSearch, StopsAtTheSmallestSufficientShell) {
  // On the line: R = 1.1 (cd2, k*dx 0.31), 2.1, 3.1 (1.5385); 4.5 PPW needs k*dx >= 1.3963.
  const design::DesignResult res = design::design_kernel(rs_target(4.5));
  ASSERT_TRUE(res.file.radius_search.has_value());
  const RadiusSearch& s = *res.file.radius_search;
  EXPECT_DOUBLE_EQ(s.target_kstar_dx, two_pi / 4.5);
  ASSERT_EQ(s.tried.size(), 3u);
  EXPECT_EQ(s.tried[0].radius, 1.1);
  EXPECT_EQ(s.tried[1].radius, 2.1);
  EXPECT_EQ(s.tried[2].radius, 3.1);
  for (std::size_t i = 0; i < s.tried.size(); ++i) {
    EXPECT_EQ(s.tried[i].shells, static_cast<int>(i + 1));
    EXPECT_EQ(s.tried[i].neighbours, 2 * static_cast<int>(i + 1));
    ASSERT_TRUE(s.tried[i].kstar_dx.has_value());
  }
  // The chosen radius meets the target and the previous shell's does not.
  EXPECT_GE(*s.tried[2].kstar_dx, s.target_kstar_dx);
  EXPECT_LT(*s.tried[1].kstar_dx, s.target_kstar_dx);
  EXPECT_DOUBLE_EQ(res.file.design_radius, 3.1);
  EXPECT_DOUBLE_EQ(res.file.design_q, 1.55);
  EXPECT_EQ(res.file.achieved.kstar_dx, *s.tried[2].kstar_dx);
  EXPECT_EQ(res.file.achieved.neighbours, 6);
  // The same kernel as the design at that radius.
  EXPECT_EQ(res.file.achieved.kstar_dx, design::design_kernel(test::line_request()).file.achieved.kstar_dx);
  ASSERT_EQ(res.file.notes.size(), 2u);
  EXPECT_TRUE(StartsWith(res.file.notes[0], "radius 3.1 dx chosen for 4.5 PPW: 6 neighbours (3 shells)"));
  EXPECT_TRUE(StartsWith(res.file.notes[1], "criterion abs"));
  // Every radius's result is in the file and reads back.
  const KernelFile back = parse_kernel_file(to_json(res.file), "search.json");
  ASSERT_TRUE(back.radius_search.has_value());
  EXPECT_EQ(to_json(back), to_json(res.file));
}

TEST(RadiusSearch, AnUnreachableTargetNamesTheBestPpwAndItsRadius) {
  design::DesignRequest r = rs_target(4.0);
  r.max_radius = 2.5;  // 1.1 and 2.1 only
  const test::Rejection e = invalid_input_of([&] { (void)design::design_kernel(r); });
  EXPECT_EQ(e.parameter, "target_ppw");
  EXPECT_TRUE(StartsWith(e.cli,
                         "--target-ppw: 4 PPW (k*dx >= 1.5708) is not reached at any shell radius up to "
                         "--max-radius 2.5 dx (2 radii, abs 0.005 on the line lattice): the best is PPW "));
  EXPECT_TRUE(Contains(e.cli, "at radius 2.1 dx (4 neighbours)"));
}

TEST(RadiusSearch, OnTheSquareLatticeTheAxisHarmonicsBoundWhatNoDesignCanReach) {
  // 4 PPW under abs 0.005 needs k*dx >= 1.5708; up to R = 3.9 the axis has 3 harmonics, whose
  // best (the line design) is 1.5385: no square design is run, the target is refused.
  design::DesignRequest r = rs_target(4.0);
  r.lattice = LatticeKind::square;
  r.max_radius = 3.9;
  const test::Rejection e = invalid_input_of([&] { (void)design::design_kernel(r); });
  EXPECT_EQ(e.parameter, "target_ppw");
  EXPECT_EQ(e.cli,
            "--target-ppw: 4 PPW (k*dx >= 1.5708) cannot be reached at any shell radius up to --max-radius 3.9 dx (abs "
            "0.005 on the square lattice): the axis harmonics bound k*dx by 1.5385 (PPW 4.084)");
}

TEST(RadiusSearch, HostileTargetsAreRefusedByName) {
  for (const double p :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 2.0, 1.5, 0.0, -4.0}) {
    const test::Rejection e = invalid_input_of([&] { design::validate(rs_target(p)); });
    EXPECT_EQ(e.parameter, "target_ppw") << p;
    EXPECT_TRUE(Contains(e.detail, "must be finite and > 2")) << p;
  }
  design::DesignRequest r = rs_target(4.0);
  r.q = 1.55;
  EXPECT_EQ(invalid_input_of([&] { design::validate(r); }).cli,
            "--target-ppw excludes --q (each radius R tried is designed at q = R/2)");
  for (const double m : {std::numeric_limits<double>::quiet_NaN(), 1.0, 6.5}) {
    design::DesignRequest c = rs_target(4.0);
    c.max_radius = m;
    EXPECT_EQ(invalid_input_of([&] { design::validate(c); }).parameter, "max_radius") << m;
  }
}

}  // namespace
}  // namespace sphdrp
