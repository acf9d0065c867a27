// `sphdrp rank` (src/sphdrp/api/rank.hpp), run as the binary: the ranking agrees with the
// individual `sweep` and `kstar` runs of two kernels (the best k*dx is the sweep's largest, at
// the q where `kstar` gives it, and the order follows it); --min-neighbours leaves out the q
// values below it; the robustness band holds the best q and ends where k*dx falls below the
// band; hostile input is refused (exit 2, one line naming the option, nothing on stdout).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "common/temp_files.hpp"

namespace {

using nlohmann::json;
using sphdrp::test::CliRun;

json rank_json_of(const std::string& args) {
  const CliRun r = sphdrp::test::run_cli("rank " + args + " --format json --quiet");
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  return r.status == 0 ? json::parse(r.out) : json::object();
}

// The settings shared by rank and the sweeps it is checked against (2D square, all directions,
// acoustic form: rank's defaults besides the lattice and the range).
const std::string rank_range = "--q-min 0.8 --q-max 1.6 --q-step 0.05";
const std::string rank_sweep_settings = "--lattice square --all-directions --form acoustic";

json sweep_of(const std::string& kernel, const std::string& criterion) {
  const CliRun r = sphdrp::test::run_cli(fmt::format("sweep --kernel {} --criterion {} {} {} --format json --quiet",
                                                     kernel, criterion, rank_sweep_settings, rank_range));
  EXPECT_EQ(r.status, 0) << r.err;
  return json::parse(r.out);
}

const json* row_of(const json& doc, const std::string& criterion, const std::string& kernel) {
  for (const auto& r : doc["ranking"])
    if (r["criterion"] == criterion && r["kernel"] == kernel) return &r;
  return nullptr;
}

TEST(RankCli, AgreesWithSweepAndKstar) {
  const json doc = rank_json_of("--lattice square --kernels cubic,wendland_c2 --criteria abs,phase " + rank_range);
  ASSERT_TRUE(doc.contains("ranking"));
  ASSERT_EQ(doc["ranking"].size(), 4U);
  for (const std::string criterion : {"abs", "phase"}) {
    double previous = 1e300;
    int expected_rank = 1;
    for (const auto& r : doc["ranking"]) {  // rows of one criterion come in rank order
      if (r["criterion"] != criterion) continue;
      EXPECT_EQ(r["rank"].get<int>(), expected_rank++);
      EXPECT_LE(r["kstar_dx"].get<double>(), previous);
      previous = r["kstar_dx"].get<double>();
    }
    for (const std::string kernel : {"cubic", "wendland_c2"}) {
      const json* r = row_of(doc, criterion, kernel);
      ASSERT_NE(r, nullptr) << criterion << " " << kernel;
      const json sw = sweep_of(kernel, criterion);
      double best = -1.0, best_q = 0.0;
      int best_n = 0;
      for (const auto& p : sw["points"])
        if (p["kstar_dx"].get<double>() > best) {
          best = p["kstar_dx"].get<double>();
          best_q = p["q"].get<double>();
          best_n = p["neighbours"].get<int>();
        }
      EXPECT_EQ((*r)["kstar_dx"].get<double>(), best) << criterion << " " << kernel;
      EXPECT_EQ((*r)["q"].get<double>(), best_q);
      EXPECT_EQ((*r)["neighbours"].get<int>(), best_n);
      const CliRun k = sphdrp::test::run_cli(
          fmt::format("kstar --kernel {} --q {} --lattice square --all-directions --form acoustic --criterion {} "
                      "--format json --quiet",
                      kernel, best_q, criterion));
      ASSERT_EQ(k.status, 0) << k.err;
      EXPECT_NEAR(json::parse(k.out)["kstar_dx"].get<double>(), best, 1e-12) << criterion << " " << kernel;
    }
  }
}

TEST(RankCli, MinNeighboursLeavesOutTheQBelow) {
  const json open = rank_json_of("--lattice square --kernels cubic --criteria abs " + rank_range);
  const json* r0 = row_of(open, "abs", "cubic");
  ASSERT_NE(r0, nullptr);
  const int n0 = (*r0)["neighbours"].get<int>();
  // Above the unconstrained best's count: that q and every q with fewer neighbours are out.
  const int floor = n0 + 1;
  const json doc = rank_json_of(
      fmt::format("--lattice square --kernels cubic --criteria abs --min-neighbours {} {}", floor, rank_range));
  const json* r = row_of(doc, "abs", "cubic");
  ASSERT_NE(r, nullptr);
  EXPECT_GE((*r)["neighbours"].get<int>(), floor);
  EXPECT_GT((*r)["q"].get<double>(), (*r0)["q"].get<double>());
  const json sw = sweep_of("cubic", "abs");
  double best = -1.0;
  for (const auto& p : sw["points"]) {
    if (p["neighbours"].get<int>() < floor) continue;
    best = std::max(best, p["kstar_dx"].get<double>());
    // The band never reaches a q with fewer neighbours.
  }
  EXPECT_EQ((*r)["kstar_dx"].get<double>(), best);
  for (const auto& p : sw["points"]) {
    if (p["q"].get<double>() >= (*r)["band_q_min"].get<double>() &&
        p["q"].get<double>() <= (*r)["band_q_max"].get<double>()) {
      EXPECT_GE(p["neighbours"].get<int>(), floor) << p["q"];
    }
  }
  // Above every q's count: no admissible q, the row says so.
  const json none =
      rank_json_of("--lattice square --kernels cubic --criteria abs --min-neighbours 100000 " + rank_range);
  const json* rn = row_of(none, "abs", "cubic");
  ASSERT_NE(rn, nullptr);
  EXPECT_TRUE((*rn)["rank"].is_null());
  EXPECT_TRUE((*rn)["q"].is_null());
  EXPECT_NE((*rn)["note"].get<std::string>().find("neighbours"), std::string::npos);
}

TEST(RankCli, BandHoldsTheBestAndEndsBelowIt) {
  for (const double band : {2.0, 20.0}) {
    const json doc = rank_json_of(
        fmt::format("--lattice square --kernels wendland_c2 --criteria abs --band {} {}", band, rank_range));
    const json* r = row_of(doc, "abs", "wendland_c2");
    ASSERT_NE(r, nullptr);
    const double q = (*r)["q"].get<double>(), lo = (*r)["band_q_min"].get<double>(),
                 hi = (*r)["band_q_max"].get<double>(), k = (*r)["kstar_dx"].get<double>();
    EXPECT_LE(lo, q);
    EXPECT_GE(hi, q);
    const json sw = sweep_of("wendland_c2", "abs");
    const auto& pts = sw["points"];
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double qi = pts[i]["q"].get<double>(), ki = pts[i]["kstar_dx"].get<double>();
      if (qi >= lo && qi <= hi) {
        EXPECT_GE(ki, (1.0 - band / 100.0) * k) << qi;
      }
      // The first point outside the band on either side is below it (or the range ends).
      if (i + 1 < pts.size() && pts[i + 1]["q"].get<double>() == lo) {
        EXPECT_LT(ki, (1.0 - band / 100.0) * k);
      }
      if (i > 0 && pts[i - 1]["q"].get<double>() == hi) {
        EXPECT_LT(ki, (1.0 - band / 100.0) * k);
      }
    }
  }
}

TEST(RankCli, HostileInputIsRefusedInOneLine) {
  const std::string base = "rank --lattice square --kernels cubic --criteria abs --q-min 1 --q-max 1.1 --q-step 0.05 ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--band 0", "--band"},
      {"--band 100", "--band"},
      {"--band nan", "--band"},
      {"--min-neighbours -1", "--min-neighbours"},
      {"--criteria foo", "--criteria"},
      {"--criteria abs,abs", "--criteria"},
      {"--tol -1", "--tol"},
      {"--q-step 0", "--q-step"},
      {"--threads 2000", "--threads"},
      {"--kernels foo", "--kernels"},
      {"--kernel-dir /nonexistent/dir", "--kernel-dir"},
      {"--dim 2 --lattice cubic", "--lattice"},
      {"--form foo", "--form"},
  };
  for (const auto& [args, option] : cases) {
    const CliRun r = sphdrp::test::run_cli(base + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(option), std::string::npos) << args << ": " << r.err;
  }
}

}  // namespace
