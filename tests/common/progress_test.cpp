// sphdrp/common/progress.hpp: the throttled reporter's rate, ETA and throttle against an
// injected clock, the meter's counting from worker threads (reports from the making thread
// only), and the line format the command line prints.

#include "sphdrp/common/progress.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace {

using sphdrp::ProgressMeter;
using sphdrp::ProgressThrottle;
using sphdrp::ProgressTick;
using sphdrp::ThrottledProgress;

struct FakeClock {
  double now = 100.0;  // an arbitrary origin: ticks carry the time since the meter was made
  [[nodiscard]] ProgressMeter::Clock clock() {
    return [this] { return now; };
  }
};

TEST(Progress, RateAndEtaFromTheInjectedClock) {
  FakeClock clk;
  std::vector<ProgressTick> seen;
  ThrottledProgress reporter(ProgressThrottle{0.0, 0.0, 0.0}, [&](const ProgressTick& t) { seen.push_back(t); });
  ProgressMeter meter([&](const ProgressTick& t) { reporter(t); }, "sweep", "q values", 1000, clk.clock());
  clk.now += 4.0;
  meter.advance(250);  // 250 in 4 s: 62.5 per s, 750 left: 12 s
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].done, 250);
  EXPECT_EQ(seen[0].total, 1000);
  EXPECT_DOUBLE_EQ(seen[0].elapsed_s, 4.0);
  EXPECT_DOUBLE_EQ(seen[0].rate, 62.5);
  EXPECT_DOUBLE_EQ(seen[0].eta_s, 12.0);
  EXPECT_EQ(seen[0].what, "sweep");
  EXPECT_EQ(seen[0].unit, "q values");
  clk.now += 6.0;
  meter.advance(750);  // all done after 10 s: 100 per s, nothing left
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_DOUBLE_EQ(seen[1].rate, 100.0);
  EXPECT_DOUBLE_EQ(seen[1].eta_s, 0.0);
}

TEST(Progress, NoRateBeforeAnythingIsDone) {
  const ProgressTick t = sphdrp::with_rate(ProgressTick{.done = 0, .total = 10, .elapsed_s = 3.0});
  EXPECT_TRUE(std::isnan(t.rate));
  EXPECT_TRUE(std::isnan(t.eta_s));
  EXPECT_EQ(sphdrp::format_duration(t.eta_s), "?");
}

TEST(Progress, ThrottleKeepsTheRarerOfFractionAndInterval) {
  std::vector<ProgressTick> seen;
  ThrottledProgress r(ProgressThrottle{2.0, 2.0, 0.05}, [&](const ProgressTick& t) { seen.push_back(t); });
  auto tick = [&](long long done, double at) {
    return r(ProgressTick{.what = "duct", .unit = "steps", .done = done, .total = 1000, .elapsed_s = at});
  };
  EXPECT_FALSE(tick(100, 1.0));    // before first_after_s
  EXPECT_TRUE(tick(110, 2.0));     // the first line
  EXPECT_FALSE(tick(500, 3.0));    // 39 % more, but only 1 s later
  EXPECT_FALSE(tick(120, 10.0));   // 8 s later, but only 1 % more
  EXPECT_TRUE(tick(160, 10.5));    // 5 % and 8.5 s: both
  EXPECT_TRUE(tick(1000, 10.6));   // the last tick follows any earlier line
  EXPECT_FALSE(tick(1000, 10.7));  // once (a meter's finish() repeats it)
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[1].done, 160);
  EXPECT_DOUBLE_EQ(seen[1].rate, 160 / 10.5);
  EXPECT_NEAR(seen[1].eta_s, 840 / (160 / 10.5), 1e-9);
}

TEST(Progress, AQuickRunStaysSilentToTheEnd) {
  int calls = 0;
  ThrottledProgress r(sphdrp::plain_lines_throttle(), [&](const ProgressTick&) { ++calls; });
  for (long long d = 1; d <= 100; ++d)
    r(ProgressTick{.done = d, .total = 100, .elapsed_s = 0.01 * static_cast<double>(d)});
  EXPECT_EQ(calls, 0);
  EXPECT_FALSE(r.any());
}

TEST(Progress, EachComputationThroughOneCallbackIsThrottledFromItsOwnStart) {
  // plan: its candidates, then each --validate duct run, through the one CLI callback.
  std::vector<std::string> passed;
  ThrottledProgress r(sphdrp::plain_lines_throttle(),
                      [&](const ProgressTick& t) { passed.push_back(fmt::format("{} {}", t.what, t.done)); });
  auto run = [&](std::string_view what, long long total, double seconds) {
    for (long long d = 1; d <= total; ++d)
      r(ProgressTick{.what = what,
                     .done = d,
                     .total = total,
                     .elapsed_s = seconds * static_cast<double>(d) / static_cast<double>(total)});
  };
  run("plan", 100, 30.0);  // long: lines from 2 s on, the last one (done = 100) included
  ASSERT_FALSE(passed.empty());
  EXPECT_EQ(passed.back(), "plan 100");
  const std::size_t after_plan = passed.size();
  run("run 1/2", 100, 10.0);  // its own clock from 0: lines again from 2 s on, not after 32 s
  ASSERT_GT(passed.size(), after_plan + 1);
  EXPECT_EQ(passed[after_plan], "run 1/2 20");  // the first tick at 2 s and 5 % past the last
  EXPECT_EQ(passed.back(), "run 1/2 100");
  const std::size_t after_first = passed.size();
  run("run 1/2", 100, 1.0);  // the same name, the count back at 1: a new, quick one, silent
  EXPECT_EQ(passed.size(), after_first);
}

TEST(Progress, MeterCountsEveryThreadAndReportsFromItsOwn) {
  FakeClock clk;
  const std::thread::id me = std::this_thread::get_id();
  std::vector<long long> done;
  bool other_thread = false;
  ProgressMeter meter(
      [&](const ProgressTick& t) {
        other_thread = other_thread || std::this_thread::get_id() != me;
        done.push_back(t.done);
      },
      "plan", "candidates", 4000, clk.clock());
  std::thread worker([&] {
    for (int i = 0; i < 2000; ++i) meter.advance();
  });
  worker.join();
  EXPECT_TRUE(done.empty());  // the worker's advances are counted, not reported
  for (int i = 0; i < 2000; ++i) meter.advance();
  meter.finish();
  EXPECT_FALSE(other_thread);
  ASSERT_FALSE(done.empty());
  EXPECT_EQ(done.back(), 4000);
  EXPECT_EQ(meter.done(), 4000);
  // At most one report per thousandth of the total, plus finish().
  EXPECT_LE(done.size(), 1001u);
}

TEST(Progress, LineFormat) {
  ProgressTick t{.what = "duct", .unit = "steps", .done = 400, .total = 2000, .elapsed_s = 0.8};
  t.simulated_s = 400 * 4.4e-5;
  t.work_per_unit = 24000;
  t.work_unit = "particle-steps";
  EXPECT_EQ(sphdrp::format_progress(sphdrp::with_rate(t)),
            "duct: 400/2000 steps (20%), t = 0.0176 s, 500 steps/s, 1.2e+07 particle-steps/s, elapsed 0.8 s, ETA "
            "3.2 s");
  EXPECT_EQ(sphdrp::format_duration(187.0), "3 min 07 s");
  EXPECT_EQ(sphdrp::format_duration(7500.0), "2 h 05 min");
  const ProgressTick s = sphdrp::with_rate(
      ProgressTick{.what = "sweep", .unit = "q values", .done = 999, .total = 1000, .elapsed_s = 9.99});
  EXPECT_EQ(sphdrp::format_progress(s), "sweep: 999/1000 q values (99%), 100 q values/s, elapsed 10.0 s, ETA 0.0 s");
}

}  // namespace
