// Tests of sphdrp/lattice/lattice.hpp: neighbour shells, counts against an independent
// brute-force enumeration, particle volumes, symmetry of the offsets, validation.

#include "sphdrp/lattice/lattice.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "common/test_support.hpp"

namespace sphdrp {
namespace {

using test::IsNear;

/// Independent count of lattice points with 0 < |x| < radius: enumerate integer combinations
/// of the primitive vectors (line e1; square e1, e2; hex a1 = (1, 0), a2 = (1/2, sqrt(3)/2);
/// cubic e1, e2, e3) over a generous box, with the squared distance in long double.
std::size_t brute_force_count(LatticeKind kind, double radius) {
  const int n = static_cast<int>(std::ceil(radius)) * 2 + 2;
  const long double r2 = static_cast<long double>(radius) * radius;
  std::size_t count = 0;
  auto take = [&](long double x, long double y, long double z) {
    const long double d2 = x * x + y * y + z * z;
    if (d2 > 0.0L && d2 < r2) ++count;
  };
  const long double s3 = std::sqrt(3.0L) / 2.0L;
  switch (kind) {
    case LatticeKind::line:
      for (int i = -n; i <= n; ++i) take(i, 0, 0);
      break;
    case LatticeKind::square:
      for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j) take(i, j, 0);
      break;
    case LatticeKind::hex:
      for (int i = -2 * n; i <= 2 * n; ++i)
        for (int j = -2 * n; j <= 2 * n; ++j) take(i + 0.5L * j, s3 * j, 0);
      break;
    case LatticeKind::cubic:
      for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j)
          for (int k = -n; k <= n; ++k) take(i, j, k);
      break;
  }
  return count;
}

std::size_t count_at(const std::vector<Offset>& v, double r) {
  return static_cast<std::size_t>(
      std::count_if(v.begin(), v.end(), [&](const Offset& o) { return std::abs(o.r - r) < 1e-12; }));
}

TEST(Lattice, DimensionsVolumesAndNames) {
  EXPECT_EQ(Lattice(LatticeKind::line).dim(), 1);
  EXPECT_EQ(Lattice(LatticeKind::square).dim(), 2);
  EXPECT_EQ(Lattice(LatticeKind::hex).dim(), 2);
  EXPECT_EQ(Lattice(LatticeKind::cubic).dim(), 3);
  EXPECT_EQ(Lattice(LatticeKind::line).particle_volume(), 1.0);
  EXPECT_EQ(Lattice(LatticeKind::square).particle_volume(), 1.0);
  EXPECT_EQ(Lattice(LatticeKind::cubic).particle_volume(), 1.0);
  // Hexagonal: |a1 x a2| = sqrt(3)/2.
  EXPECT_TRUE(IsNear(Lattice(LatticeKind::hex).particle_volume(), std::sqrt(3.0) / 2.0, 1e-16));
  for (LatticeKind k : all_lattice_kinds) EXPECT_EQ(parse_lattice(Lattice(k).name()), k);
  EXPECT_EQ(default_lattice(1), LatticeKind::line);
  EXPECT_EQ(default_lattice(2), LatticeKind::square);
  EXPECT_EQ(default_lattice(3), LatticeKind::cubic);
  EXPECT_EQ(Lattice(LatticeKind::line).symmetry_sector_deg(), 0.0);
  EXPECT_EQ(Lattice(LatticeKind::square).symmetry_sector_deg(), 45.0);
  EXPECT_EQ(Lattice(LatticeKind::hex).symmetry_sector_deg(), 30.0);
  EXPECT_EQ(Lattice(LatticeKind::cubic).symmetry_sector_deg(), 45.0);
}

TEST(Lattice, VolumeIsTheAreaPerPointForLargeRadii) {
  // N(R) V -> pi R^2 (2D), 4/3 pi R^3 (3D), 2R (1D): the particle volume is the real density.
  const double R = 40.5;
  for (LatticeKind k : all_lattice_kinds) {
    const Lattice lat(k);
    const double n = static_cast<double>(lat.neighbours(R).size() + 1);
    const double ball = lat.dim() == 1   ? 2 * R
                        : lat.dim() == 2 ? std::numbers::pi * R * R
                                         : 4.0 / 3.0 * std::numbers::pi * R * R * R;
    EXPECT_TRUE(IsNear(n * lat.particle_volume(), ball, 0.0, 5e-3)) << lat.name();
  }
}

TEST(Lattice, ShellCounts) {
  const Lattice line(LatticeKind::line), square(LatticeKind::square), hex(LatticeKind::hex), cubic(LatticeKind::cubic);
  // Square: r = 1 (4), sqrt 2 (4), 2 (4) inside 2.04 -> 12.
  EXPECT_EQ(square.neighbours(2.04).size(), 12u);
  EXPECT_EQ(square.neighbours(1.02).size(), 4u);
  EXPECT_EQ(square.neighbours(1.5).size(), 8u);
  // Points exactly at the radius are outside (strict inequality): r = 2 is excluded at 2.
  EXPECT_EQ(square.neighbours(2.0).size(), 8u);
  // Hexagonal: first shell 6 at distance 1, then 6 at sqrt 3, then 6 at 2.
  const auto h = hex.neighbours(2.01);
  EXPECT_EQ(hex.neighbours(1.01).size(), 6u);
  EXPECT_EQ(count_at(h, 1.0), 6u);
  EXPECT_EQ(count_at(h, std::sqrt(3.0)), 6u);
  EXPECT_EQ(count_at(h, 2.0), 6u);
  EXPECT_EQ(h.size(), 18u);
  // A radius equal to a shell distance excludes the whole shell, never part of it (the
  // rounded coordinates (1/2, sqrt(3)/2) once put 4 of the 6 first neighbours inside 1.0).
  EXPECT_EQ(hex.neighbours(1.0).size(), 0u);
  EXPECT_EQ(hex.neighbours(2.0).size(), 12u);
  EXPECT_EQ(hex.neighbours(3.0).size(), 30u);  // 6 at 1, sqrt 3, 2, sqrt 7 (12)
  // Cubic: 6 at 1, 12 at sqrt 2, 8 at sqrt 3.
  EXPECT_EQ(cubic.neighbours(1.01).size(), 6u);
  EXPECT_EQ(cubic.neighbours(1.5).size(), 18u);
  EXPECT_EQ(cubic.neighbours(1.8).size(), 26u);
  // Line: 2 per integer distance.
  EXPECT_EQ(line.neighbours(2.5).size(), 4u);
  EXPECT_EQ(line.neighbours(1.0).size(), 0u);
}

TEST(Lattice, CountsMatchBruteForceEnumeration) {
  for (LatticeKind k : all_lattice_kinds) {
    const Lattice lat(k);
    for (double r : {0.5, 1.0, 1.0 + 1e-9, 1.7320508075688772 + 1e-9, 2.04, 3.0, 3.33, 4.5, 6.06, 9.1}) {
      if (k == LatticeKind::cubic && r > 6.5) continue;
      EXPECT_EQ(lat.neighbours(r).size(), brute_force_count(k, r)) << lat.name() << " radius " << r;
    }
  }
}

TEST(Lattice, OffsetsAreSymmetricSortedAndInside) {
  for (LatticeKind k : all_lattice_kinds) {
    const Lattice lat(k);
    const double radius = 4.3;
    const auto v = lat.neighbours(radius);
    ASSERT_FALSE(v.empty());
    std::set<std::tuple<long long, long long, long long>> keys;
    auto key = [](double x, double y, double z) {
      return std::make_tuple(std::llround(x * 1e9), std::llround(y * 1e9), std::llround(z * 1e9));
    };
    for (const auto& o : v) keys.insert(key(o.x[0], o.x[1], o.x[2]));
    EXPECT_EQ(keys.size(), v.size()) << "duplicates in " << lat.name();
    for (std::size_t i = 0; i < v.size(); ++i) {
      const auto& o = v[i];
      EXPECT_TRUE(keys.count(key(-o.x[0], -o.x[1], -o.x[2]))) << lat.name() << ": -o missing";
      EXPECT_TRUE(IsNear(o.r, std::sqrt(o.x[0] * o.x[0] + o.x[1] * o.x[1] + o.x[2] * o.x[2]), 1e-15));
      EXPECT_GT(o.r, 0.0);
      EXPECT_LT(o.r, radius);
      for (int a = lat.dim(); a < 3; ++a) EXPECT_EQ(o.x[static_cast<std::size_t>(a)], 0.0) << "unused axis";
      if (i > 0) {
        EXPECT_LE(v[i - 1].r, o.r) << "not sorted by r";
      }
    }
    // Deterministic: a second call gives the same order.
    const auto w = lat.neighbours(radius);
    ASSERT_EQ(w.size(), v.size());
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(w[i].x, v[i].x);
  }
}

TEST(Lattice, HexagonalPointsAreOnTheLattice) {
  // Every offset is i a1 + j a2 with integer i, j, and nearest neighbours are at 60 degree steps.
  const Lattice hex(LatticeKind::hex);
  const double s3 = std::sqrt(3.0) / 2.0;
  for (const auto& o : hex.neighbours(5.0)) {
    const double j = o.x[1] / s3;
    const double i = o.x[0] - 0.5 * j;
    EXPECT_TRUE(IsNear(j, std::round(j), 1e-12));
    EXPECT_TRUE(IsNear(i, std::round(i), 1e-12));
  }
  std::vector<double> angles;
  for (const auto& o : hex.neighbours(1.01)) angles.push_back(std::atan2(o.x[1], o.x[0]) * 180.0 / std::numbers::pi);
  std::sort(angles.begin(), angles.end());
  ASSERT_EQ(angles.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_TRUE(IsNear(angles[i], -120.0 + 60.0 * static_cast<double>(i), 1e-12));
}

TEST(Lattice, RejectsBadInput) {
  const Lattice sq(LatticeKind::square);
  for (double r : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 2e4})
    EXPECT_TRUE(test::StartsWith(test::cli_message([&] { (void)sq.neighbours(r); }), "radius:")) << r;
  const std::string msg = test::cli_message([] { (void)parse_lattice("triangle"); });
  EXPECT_TRUE(test::StartsWith(msg, "--lattice:"));
  EXPECT_EQ(test::invalid_input_parameter([] { (void)parse_lattice("triangle"); }), "lattice");
  EXPECT_EQ(test::invalid_input_parameter([] { (void)default_lattice(4); }), "dim");
  // A radius is no request's parameter: the message names it itself.
  EXPECT_EQ(test::invalid_input_parameter([&] { (void)sq.neighbours(-1.0); }), "");
  for (const char* n : {"line", "square", "hex", "cubic"}) EXPECT_TRUE(test::Contains(msg, n));
  EXPECT_TRUE(test::StartsWith(test::cli_message([] { (void)default_lattice(4); }), "--dim:"));
}

TEST(Lattice, ReciprocalBasisIsDualToThePrimitiveVectors) {
  // Primitive vectors written out independently: line e1; square e1, e2; hex a1 = (1, 0),
  // a2 = (1/2, sqrt(3)/2); cubic e1, e2, e3. a_i . b_j = 2 pi delta_ij.
  const double s3 = std::sqrt(3.0) / 2.0;
  const std::vector<std::pair<LatticeKind, std::vector<std::array<double, 3>>>> primitive = {
      {LatticeKind::line, {{1, 0, 0}}},
      {LatticeKind::square, {{1, 0, 0}, {0, 1, 0}}},
      {LatticeKind::hex, {{1, 0, 0}, {0.5, s3, 0}}},
      {LatticeKind::cubic, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
  };
  for (const auto& [kind, a] : primitive) {
    const Lattice lat(kind);
    const auto b = lat.reciprocal_basis();
    ASSERT_EQ(b.size(), static_cast<std::size_t>(lat.dim())) << lat.name();
    for (std::size_t i = 0; i < a.size(); ++i)
      for (std::size_t j = 0; j < b.size(); ++j) {
        const double d = a[i][0] * b[j][0] + a[i][1] * b[j][1] + a[i][2] * b[j][2];
        EXPECT_NEAR(d, i == j ? 2.0 * std::numbers::pi : 0.0, 1e-14) << lat.name() << " a" << i << ".b" << j;
      }
    // Every neighbour is an integer combination of the primitive vectors, so exp(i b_j . x) = 1.
    for (const Offset& o : lat.neighbours(3.5))
      for (const auto& bj : b) {
        const double phase = bj[0] * o.x[0] + bj[1] * o.x[1] + bj[2] * o.x[2];
        EXPECT_NEAR(std::cos(phase), 1.0, 1e-12) << lat.name();
      }
  }
}

}  // namespace
}  // namespace sphdrp
