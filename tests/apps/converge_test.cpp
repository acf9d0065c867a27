// `sphdrp converge` (api::converge, converge.hpp) on tiny ducts (0.6 m x 0.06 m, tens to a few
// hundred particles, a few ms per run):
//  - the rows come q by q, each coarse to fine, and each row's errors are the duct's own: a
//    run_duct of the same configuration reports the same rel_l2_error and
//    predicted_rel_l2_error, bit for bit;
//  - observed_order and predicted_order are log(e_{i-1} / e_i) / log(dx_{i-1} / dx_i) of the
//    rows, and a crossing lies between the two levels where the ordering reverses;
//  - hostile inputs (empty, duplicate, unsorted, NaN dx lists, too many levels, a level that
//    cannot fit in memory, a CFL above the stability limit) are refused naming the option
//    before any run starts; on the command line with exit status 2, one line, nothing on stdout;
//  - SIGINT during the second run: the first run's row is written, the document says
//    "interrupted", and the process ends by the signal.

#include "sphdrp/api/converge.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "common/temp_files.hpp"
#include "common/test_support.hpp"
#include "sphdrp/acoustics/duct_config.hpp"
#include "sphdrp/api/duct.hpp"

namespace {

namespace api = sphdrp::api;
namespace ac = sphdrp::acoustics;
namespace fs = std::filesystem;
using sphdrp::Given;
using sphdrp::test::Contains;
using sphdrp::test::StartsWith;

/// A tiny duct: 0.6 m x 0.06 m (the centre probe at 0.3 m).
api::ConvergeRequest converge_tiny_study(std::vector<double> q, std::vector<double> dx) {
  api::ConvergeRequest req;
  api::converge_fields().apply(req, Given{{"q", std::move(q)},
                                          {"dx", std::move(dx)},
                                          {"length", 0.6},
                                          {"height", 0.06},

                                          {"threads", 1LL},
                                          {"quiet", true}});
  return req;
}

double converge_cell(const api::Document& doc, std::size_t row, const std::string& column) {
  const auto& cols = doc.table.columns;
  const auto at = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), column) - cols.begin());
  EXPECT_LT(at, cols.size()) << column;
  const api::Json& v = doc.table.rows.at(row).at(at);
  return v.is_number() ? v.get<double>() : std::nan("");
}

TEST(ConvergeApi, RowsInOrderWithTheDuctsOwnErrors) {
  const api::ConvergeRequest req = converge_tiny_study({1.02, 2.02}, {0.03, 0.02, 0.015});
  const api::Document doc = api::converge(req, "test");
  ASSERT_EQ(doc.table.rows.size(), 6u);
  EXPECT_TRUE(doc.fields["complete"].get<bool>());
  EXPECT_FALSE(doc.fields["interrupted"].get<bool>());
  EXPECT_EQ(doc.fields["runs_completed"].get<long long>(), 6);
  const double dxs[] = {0.03, 0.02, 0.015};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(converge_cell(doc, i, "q"), i < 3 ? 1.02 : 2.02) << i;
    EXPECT_EQ(converge_cell(doc, i, "dx"), dxs[i % 3]) << i;
    // Fixed C: dt = C dx / c0.
    EXPECT_DOUBLE_EQ(converge_cell(doc, i, "dt"), api::table1_cfl * dxs[i % 3] / 340.0) << i;
  }
  // Each row is the duct's own run: the same configuration through run_duct gives its numbers.
  for (std::size_t i : {0u, 4u}) {
    const ac::DuctConfig c = ac::resolve_config(Given{{"q", converge_cell(doc, i, "q")},
                                                      {"dx", converge_cell(doc, i, "dx")},
                                                      {"dt", converge_cell(doc, i, "dt")},
                                                      {"length", 0.6},
                                                      {"height", 0.06},

                                                      {"threads", 1LL},
                                                      {"quiet", true}});
    const api::DuctRun r = api::run_duct(c, {}, api::DuctFiles::memory);
    const auto s = nlohmann::json::parse(r.summary_json);
    EXPECT_EQ(converge_cell(doc, i, "measured_error"), s["probes"][0]["rel_l2_error"].get<double>()) << i;
    EXPECT_EQ(converge_cell(doc, i, "predicted_error"), s["probes"][0]["predicted_rel_l2_error"].get<double>()) << i;
    EXPECT_EQ(converge_cell(doc, i, "prediction_rel_diff"), s["probes"][0]["prediction_rel_diff"].get<double>()) << i;
    EXPECT_EQ(converge_cell(doc, i, "particles"), s["particles"].get<double>()) << i;
    EXPECT_EQ(converge_cell(doc, i, "steps"), s["steps"].get<double>()) << i;
    EXPECT_EQ(converge_cell(doc, i, "cfl_limit"), s["cfl_limit"].get<double>()) << i;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const double m = converge_cell(doc, i, "measured_error"), p = converge_cell(doc, i, "predicted_error");
    ASSERT_TRUE(m > 0.0 && p > 0.0) << i;
    EXPECT_DOUBLE_EQ(converge_cell(doc, i, "error_ratio"), m / p) << i;
    if (i % 3 == 0) {  // the first dx of each q has no order
      EXPECT_TRUE(std::isnan(converge_cell(doc, i, "observed_order"))) << i;
      EXPECT_TRUE(std::isnan(converge_cell(doc, i, "predicted_order"))) << i;
      continue;
    }
    const double dx_ratio = converge_cell(doc, i - 1, "dx") / converge_cell(doc, i, "dx");
    EXPECT_DOUBLE_EQ(converge_cell(doc, i, "observed_order"),
                     std::log(converge_cell(doc, i - 1, "measured_error") / m) / std::log(dx_ratio))
        << i;
    EXPECT_DOUBLE_EQ(converge_cell(doc, i, "predicted_order"),
                     std::log(converge_cell(doc, i - 1, "predicted_error") / p) / std::log(dx_ratio))
        << i;
  }
  // The crossing, when there is one, lies between the two levels where the ordering reverses.
  ASSERT_TRUE(doc.extra.contains("crossings"));
  const api::Json& cr = doc.extra["crossings"].at(0);
  EXPECT_EQ(cr["q_a"].get<double>(), 1.02);
  EXPECT_EQ(cr["q_b"].get<double>(), 2.02);
  bool reverses = false;
  for (std::size_t i = 1; i < 3; ++i) {
    const bool before = converge_cell(doc, i - 1, "measured_error") > converge_cell(doc, i + 2, "measured_error");
    const bool after = converge_cell(doc, i, "measured_error") > converge_cell(doc, i + 3, "measured_error");
    if (before != after && !reverses) {
      reverses = true;
      ASSERT_TRUE(cr["measured"].is_object());
      const double x = cr["measured"]["dx"].get<double>();
      EXPECT_LE(x, converge_cell(doc, i - 1, "dx"));
      EXPECT_GE(x, converge_cell(doc, i, "dx"));
      EXPECT_EQ(cr["measured"]["between"][0].get<double>(), converge_cell(doc, i - 1, "dx"));
    }
  }
  if (!reverses) {
    EXPECT_TRUE(cr["measured"].is_null());
  }
  // Units in the metadata.
  EXPECT_EQ(doc.units["dx"], "m");
  EXPECT_EQ(doc.units["wall_s"], "s");
}

TEST(ConvergeApi, LevelsFromDxMaxAndRatio) {
  api::ConvergeRequest req;
  api::converge_fields().apply(req, Given{{"dx_max", 0.04}, {"levels", 4LL}, {"ratio", 2.0}});
  const std::vector<double> dx = api::converge_dx(req);
  ASSERT_EQ(dx.size(), 4u);
  EXPECT_EQ(dx[0], 0.04);
  EXPECT_EQ(dx[3], 0.005);
  api::ConvergeRequest defaults;
  EXPECT_EQ(api::converge_dx(defaults), (std::vector<double>{0.03, 0.015, 0.0075}));
}

/// The option an invalid_input of converge(given) names, "" when it runs.
std::string converge_refused(const Given& given) {
  api::ConvergeRequest req;
  try {
    api::converge_fields().apply(req, given);
    req.stop = [] { return std::string("test: no run may start"); };  // a run would stop at once
    const api::Document doc = api::converge(req, "test");
    return doc.table.rows.empty() && !doc.fields["complete"].get<bool>() ? "<a run started>" : "";
  } catch (const sphdrp::invalid_input& e) {
    return e.parameter();
  }
}

TEST(ConvergeApi, HostileInputsRefusedBeforeAnyRun) {
  const double nan = std::nan("");
  EXPECT_EQ(converge_refused({{"dx", std::vector<double>{}}}), "dx");
  EXPECT_EQ(converge_refused({{"dx", std::vector<double>{0.03, 0.03}}}), "dx");
  EXPECT_EQ(converge_refused({{"dx", std::vector<double>{0.015, 0.03}}}), "dx");
  EXPECT_EQ(converge_refused({{"dx", std::vector<double>{0.03, nan}}}), "dx");
  EXPECT_EQ(converge_refused({{"dx", std::vector<double>{nan}}}), "dx");
  EXPECT_EQ(converge_refused({{"dx", std::vector<double>{-0.03}}}), "dx");
  EXPECT_EQ(converge_refused({{"dx", std::vector<double>(13, 0.01)}}), "dx");
  EXPECT_EQ(converge_refused({{"levels", 13LL}}), "levels");
  EXPECT_EQ(converge_refused({{"levels", 0LL}}), "levels");
  EXPECT_EQ(converge_refused({{"ratio", 1.0}}), "ratio");
  EXPECT_EQ(converge_refused({{"ratio", nan}}), "ratio");
  EXPECT_EQ(converge_refused({{"dx_max", nan}}), "dx_max");
  EXPECT_EQ(converge_refused({{"q", std::vector<double>{1.02, 1.02}}}), "q");
  EXPECT_EQ(converge_refused({{"q", std::vector<double>{nan}}}), "q");
  EXPECT_EQ(converge_refused({{"cfl", nan}}), "cfl");
  EXPECT_EQ(converge_refused({{"c0", 0.0}}), "c0");    // not the dt = C dx / c0 it makes
  EXPECT_EQ(converge_refused({{"cfl", 5.0}}), "cfl");  // above the stability limit 1.916
  // A level that cannot fit in memory (or in the particle limit), named by the option that set it.
  EXPECT_EQ(converge_refused({{"dx", std::vector<double>{0.03, 3e-4}}}), "dx");
  EXPECT_EQ(converge_refused({{"levels", 8LL}}), "levels");  // 0.03 / 2^7 = 2.3e-4 m
  EXPECT_EQ(converge_refused({{"dx_max", 3e-4}, {"levels", 1LL}}), "dx_max");
  EXPECT_EQ(converge_refused({{"dx", std::vector<double>{0.5}}}), "dx");  // above the duct's height
  EXPECT_EQ(converge_refused({{"height", -1.0}}), "height");
  EXPECT_EQ(converge_refused({{"kernel", std::string("no_such_kernel")}}), "kernel");
  // Exclusions name both options (FieldTable::apply).
  EXPECT_TRUE(Contains(sphdrp::test::cli_message([] {
                         api::ConvergeRequest r;
                         api::converge_fields().apply(r, Given{{"dx", std::vector<double>{0.03}}, {"levels", 2LL}});
                       }),
                       "--dx excludes --levels"));
  const std::string m = sphdrp::test::cli_message([] {
    api::ConvergeRequest r;
    api::converge_fields().apply(r, Given{{"dx", std::vector<double>{0.03, 3e-4}}});
    (void)api::converge(r, "test");
  });
  EXPECT_TRUE(StartsWith(m, "--dx: the run at dx 0.0003 m (level 2 of 2): ")) << m;
}

#ifdef SPHDRP_CLI
TEST(ConvergeCli, HostileInputsExitTwoWithOneLine) {
  for (const std::string args : {"--dx ''", "--dx 0.03,0.03", "--dx 0.015,0.03", "--dx nan", "--dx 0.03,nan",
                                 "--levels 13", "--dx 0.03,3e-4", "--levels 8", "--cfl 5", "--dx 0.03 --levels 2"}) {
    const auto r = sphdrp::test::run_cli("converge --quiet " + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    const std::string option = args.find("--cfl") == 0 ? "--cfl" : args.find("--levels") == 0 ? "--levels" : "--dx";
    EXPECT_TRUE(StartsWith(r.err, "sphdrp converge: " + option)) << args << ": " << r.err;
  }
}

TEST(ConvergeCli, WritesTheTableWithUnits) {
  const auto r =
      sphdrp::test::run_cli("converge --quiet --dx 0.03,0.015 --length 0.6 --height 0.06 --threads 1 --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "# units.dx: m\n")) << r.out;
  EXPECT_TRUE(Contains(r.out, "\nq,dx,dt,particles,steps,measured_error,predicted_error,error_ratio,observed_order,"))
      << r.out;
}

TEST(ConvergeCli, InterruptKeepsTheFinishedRows) {
  sphdrp::test::TempDir tmp;
  const fs::path out = tmp.path / "converge.json", err = tmp.path / "stderr.txt";
  // Run 1 (dx 0.03: 80 particles, 11364 steps) takes a fraction of a second; run 2 (dx 0.005:
  // 1680 particles, 68182 steps) tens of seconds: SIGINT comes when run 2 reports progress.
  ::setenv("SPHDRP_PROGRESS_SECONDS", "0", 1);
  const pid_t pid =
      sphdrp::test::spawn_process({SPHDRP_CLI, "converge", "--dx", "0.03,0.005", "--length", "0.6", "--height", "0.06",
                                   "--t-end", "0.5", "--threads", "1", "--format", "json", "--out", out.string()},
                                  err);
  ::unsetenv("SPHDRP_PROGRESS_SECONDS");
  ASSERT_GT(pid, 0);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool second = false;
  while (!second && std::chrono::steady_clock::now() < until) {
    second = sphdrp::test::slurp(err).find("converge run 2/2") != std::string::npos;
    if (!second) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(second) << sphdrp::test::slurp(err);
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  const int status = sphdrp::test::wait_for_process(pid, 60.0);
  ASSERT_NE(status, -1);
  ASSERT_TRUE(WIFSIGNALED(status)) << (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  const auto doc = nlohmann::json::parse(sphdrp::test::slurp(out));
  EXPECT_FALSE(doc["complete"].get<bool>());
  EXPECT_TRUE(doc["interrupted"].get<bool>());
  EXPECT_EQ(doc["stopped_reason"], "SIGINT");
  EXPECT_EQ(doc["runs_completed"].get<int>(), 1);
  ASSERT_EQ(doc["levels"].size(), 1u);
  EXPECT_EQ(doc["levels"][0]["dx"].get<double>(), 0.03);
  EXPECT_GT(doc["levels"][0]["measured_error"].get<double>(), 0.0);
  const std::string e = sphdrp::test::slurp(err);
  EXPECT_TRUE(Contains(e, "sphdrp converge: stopped by SIGINT: 1 of 2 runs finished")) << e;
}
#endif

}  // namespace
