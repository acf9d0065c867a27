// `sphdrp design --target-ppw P` and the radius warning, through the binary: the chosen radius,
// its neighbours and the k*dx of every radius tried in the JSON and on stderr; a radius that adds
// no lattice shell warns in one line (and in the file's notes); an unreachable target, a target
// given with --radius and hostile targets exit 2 with one line and no output. The designs are
// on the line (milliseconds each).

#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/temp_files.hpp"
#include "common/test_support.hpp"
#include "sphdrp/common/constants.hpp"

namespace {

using nlohmann::json;
using sphdrp::test::CliRun;
using sphdrp::test::Contains;
using sphdrp::test::run_cli;
using sphdrp::test::StartsWith;

std::vector<std::string> target_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

TEST(DesignTargetCli, ChoosesTheSmallestSufficientShellAndReportsEveryRadius) {
  const CliRun r = run_cli("design --target-ppw 4.5");
  ASSERT_EQ(r.status, 0) << r.err;
  const json f = json::parse(r.out);
  EXPECT_EQ(f["design"]["radius"].get<double>(), 3.1);
  EXPECT_EQ(f["achieved"]["neighbours"].get<int>(), 6);
  const json& s = f["radius_search"];
  EXPECT_EQ(s["target_ppw"].get<double>(), 4.5);
  EXPECT_EQ(s["max_radius"].get<double>(), 6.0);
  ASSERT_EQ(s["tried"].size(), 3u);
  const double target = sphdrp::two_pi / 4.5;
  EXPECT_LT(s["tried"][1]["kstar_dx"].get<double>(), target);
  EXPECT_GE(s["tried"][2]["kstar_dx"].get<double>(), target);
  EXPECT_EQ(s["tried"][2]["kstar_dx"], f["achieved"]["kstar_dx"]);
  EXPECT_NEAR(s["tried"][2]["ppw"].get<double>(), sphdrp::two_pi / s["tried"][2]["kstar_dx"].get<double>(), 1e-12);
  ASSERT_GE(f["notes"].size(), 2u);
  EXPECT_TRUE(Contains(f["notes"][1].get<std::string>(), "for time-domain runs use criterion phase"));
  // The text: one line per radius tried, then the choice.
  EXPECT_TRUE(Contains(r.err, "design: radius 1/")) << r.err;
  EXPECT_TRUE(Contains(r.err, "design: radius 3/5: R = 3.1 dx (3 shells, 6 neighbours): k*dx = 1.5385")) << r.err;
  EXPECT_TRUE(Contains(r.err, "design: radius 3.1 dx chosen for 4.5 PPW: 6 neighbours (3 shells)")) << r.err;
  EXPECT_TRUE(Contains(r.err, "design: note: criterion abs")) << r.err;
}

TEST(DesignTargetCli, ARadiusWithoutANewShellWarnsInOneLine) {
  const CliRun r = run_cli("design --radius 3.6 --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> err = target_lines(r.err);
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_EQ(err[0],
            "design: warning: radius 3.6 adds no lattice shell over radius 3.1: on the line lattice both hold the same "
            "3 shells (the last at 3 dx), hence the same lattice operator and k*dx; the next radius that adds a shell "
            "is above 4 dx (e.g. 4.1)");
  const json f = json::parse(r.out);
  EXPECT_EQ(f["notes"][0].get<std::string>(), err[0].substr(std::string("design: warning: ").size()));
  // The same k*dx as R = 3.1, which does not warn.
  const CliRun base = run_cli("design --radius 3.1 --quiet");
  ASSERT_EQ(base.status, 0);
  EXPECT_EQ(base.err, "");
  EXPECT_NEAR(json::parse(base.out)["achieved"]["kstar_dx"].get<double>(), f["achieved"]["kstar_dx"].get<double>(),
              1e-9);
}

TEST(DesignTargetCli, AnUnreachableTargetExitsTwoNamingTheBest) {
  const CliRun r = run_cli("design --target-ppw 4 --max-radius 2.5 --quiet");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  const std::vector<std::string> err = target_lines(r.err);
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_TRUE(StartsWith(err[0], "sphdrp design: --target-ppw: 4 PPW (k*dx >= 1.5708) is not reached")) << err[0];
  EXPECT_TRUE(Contains(err[0], "the best is PPW ")) << err[0];
  EXPECT_TRUE(Contains(err[0], "at radius 2.1 dx (4 neighbours)")) << err[0];
}

TEST(DesignTargetCli, RefusesHostileTargetsAndRadiusInOneLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--target-ppw 4 --radius 3.1", "sphdrp design: --target-ppw excludes --radius"},
      {"--target-ppw 4 --q 1.5", "sphdrp design: --target-ppw excludes --q"},
      {"--target-ppw nan", "sphdrp design: --target-ppw: nan must be finite and > 2"},
      {"--target-ppw inf", "sphdrp design: --target-ppw: inf must be finite and > 2"},
      {"--target-ppw 2", "sphdrp design: --target-ppw: 2 must be finite and > 2"},
      {"--target-ppw 1.5", "sphdrp design: --target-ppw: 1.5 must be finite and > 2"},
      {"--target-ppw -3", "sphdrp design: --target-ppw: -3 must be finite and > 2"},
      {"--max-radius 4", "sphdrp design: --max-radius: only with --target-ppw"},
      {"--target-ppw 4 --max-radius 7", "sphdrp design: --max-radius: 7 must be finite and in (1, 6] dx"},
  };
  for (const auto& [args, head] : cases) {
    const CliRun r = run_cli("design " + args + " --quiet");
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.out, "") << args;
    const std::vector<std::string> err = target_lines(r.err);
    ASSERT_EQ(err.size(), 1u) << args << ": " << r.err;
    EXPECT_TRUE(StartsWith(err[0], head)) << args << ": " << err[0];
  }
}

}  // namespace
