// Progress on stderr (docs/conventions.md, "Progress"): a run long enough to report writes
// lines of the documented form when stderr is not a terminal, none with --quiet, and stdout is
// the same either way; bad input prints its one error line and no progress.

#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "common/temp_files.hpp"
#include "common/test_support.hpp"

namespace {

using sphdrp::test::CliRun;
using sphdrp::test::TempDir;

std::vector<std::string> stderr_lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// "<what>: <done>/<total> <unit> (<pct>%)[, t = <t> s], <rate> <unit>/s[, <rate> particle-steps/s],
// elapsed <d>, ETA <d>"
const std::string number = R"([0-9]+(\.[0-9]+)?(e[+-][0-9]+)?)";
const std::string duration = R"(([0-9]+\.[0-9] s|[0-9]+ min [0-9]{2} s|[0-9]+ h [0-9]{2} min))";

std::vector<std::string> matching(const std::vector<std::string>& lines, const std::regex& re) {
  std::vector<std::string> out;
  for (const auto& l : lines)
    if (std::regex_match(l, re)) out.push_back(l);
  return out;
}

// Runs `sphdrp <args>` with SPHDRP_PROGRESS_SECONDS=0: lines from the start, every 5 % of the
// work, so that a run of a fraction of a second shows them (the default 2 s before the first
// line, ThrottledProgress's own tests in tests/common/progress_test.cpp, would ask for runs of
// many seconds on any machine).
CliRun run_cli_with_progress(const std::string& args) {
  return sphdrp::test::run_shell("SPHDRP_PROGRESS_SECONDS=0 '" + std::string(SPHDRP_CLI) + "' " + args);
}

// A sweep over all directions of the square lattice: 2201 q values, 0.1 s.
const char* long_sweep = "sweep --kernel cubic --all-directions --q-min 0.8 --q-max 3 --q-step 0.001 --threads 1";

TEST(ProgressCli, SweepWritesPlainProgressLinesAndQuietNone) {
  const CliRun r = run_cli_with_progress(long_sweep);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::regex re("sweep: ([0-9]+)/([0-9]+) q values \\([0-9]+%\\), " + number + " q values/s, elapsed " +
                      duration + ", ETA " + duration);
  const std::vector<std::string> all = stderr_lines(r.err);
  const std::vector<std::string> progress = matching(all, re);
  ASSERT_GE(progress.size(), 2u) << r.err;          // at least one line during the run and the last
  EXPECT_EQ(progress.size(), all.size()) << r.err;  // nothing else on stderr
  EXPECT_LE(progress.size(), 22u) << r.err;         // every 5 % at most, and the last
  EXPECT_EQ(r.err.find('\r'), std::string::npos);   // not a terminal: plain lines
  std::smatch m;
  ASSERT_TRUE(std::regex_match(progress.back(), m, re));
  EXPECT_EQ(m[1].str(), m[2].str()) << progress.back();  // the last line: all done
  EXPECT_NE(progress.back().find("ETA 0.0 s"), std::string::npos) << progress.back();

  const CliRun q = run_cli_with_progress(std::string(long_sweep) + " --quiet");
  ASSERT_EQ(q.status, 0) << q.err;
  EXPECT_EQ(q.err, "");
  // The document does not depend on the progress (its metadata's command line aside).
  auto without_command_line = [](const std::string& doc) {
    std::string out;
    for (const auto& l : stderr_lines(doc))
      if (l.rfind("# command_line: ", 0) != 0) out += l + "\n";
    return out;
  };
  EXPECT_EQ(without_command_line(q.out), without_command_line(r.out));
  EXPECT_NE(without_command_line(r.out), "");
}

TEST(ProgressCli, DuctWritesStepsSimulatedTimeAndRates) {
  // A small duct (1.5 m x 0.06 m, 12 ms), its lines from the start (run_cli_with_progress).
  TempDir tmp;
  const std::string out = (tmp.path / "run").string();
  const std::string args = "duct --length 1.5 --height 0.06 --t-end 12e-3 --out '" + out + "'";
  const CliRun r = run_cli_with_progress(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::regex re("duct: ([0-9]+)/([0-9]+) steps \\([0-9]+%\\), t = " + number + " s, " + number + " steps/s, " +
                      number + " particle-steps/s, elapsed " + duration + ", ETA " + duration);
  const std::vector<std::string> progress = matching(stderr_lines(r.err), re);
  ASSERT_GE(progress.size(), 2u) << r.err;
  EXPECT_LE(progress.size(), 22u) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_match(progress.back(), m, re));
  EXPECT_EQ(m[1].str(), m[2].str()) << progress.back();

  const CliRun q = run_cli_with_progress(args + " --overwrite --quiet");
  ASSERT_EQ(q.status, 0) << q.err;
  EXPECT_EQ(q.err, "");
}

TEST(ProgressCli, TheDefaultKeepsAQuickRunSilent) {
  // Without SPHDRP_PROGRESS_SECONDS nothing comes before 2 s: a sweep of 0.07 s on an idle core
  // (30x below the default, so a loaded machine does not make it print) prints no line.
  const char* quick_sweep = "sweep --kernel cubic --all-directions --q-min 0.8 --q-max 3 --q-step 0.01 --threads 1";
  const CliRun r =
      sphdrp::test::run_shell("env -u SPHDRP_PROGRESS_SECONDS '" + std::string(SPHDRP_CLI) + "' " + quick_sweep);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST(ProgressCli, ABadProgressSecondsIsRefusedInOneLine) {
  for (const char* value : {"abc", "-1", "nan", "1e9", "2s", "''"}) {
    const CliRun r = sphdrp::test::run_shell(std::string("SPHDRP_PROGRESS_SECONDS=") + value + " '" +
                                             std::string(SPHDRP_CLI) + "' " + long_sweep);
    EXPECT_EQ(r.status, 2) << value << ": " << r.err;
    const std::vector<std::string> lines = stderr_lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << value << ": " << r.err;
    EXPECT_NE(lines[0].find("SPHDRP_PROGRESS_SECONDS"), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find("[0, 86400]"), std::string::npos) << lines[0];
    EXPECT_EQ(r.out, "") << value;
  }
}

TEST(ProgressCli, BadInputPrintsOneLineAndNoProgress) {
  // Refused before the computation starts: only the error line, though progress is on.
  for (const std::string& args : {std::string(long_sweep) + " --tol -1", std::string(long_sweep) + " --q-max 1001",
                                  std::string("duct --length 1.5 --height 0.06 --t-end 12e-3 --dt -1"),
                                  std::string("kstar --kernel cubic --q 1.02 --dim 3 --all-directions --tol 0"),
                                  std::string("plan --fmax 1000 --distance 2 --max-phase-error -1")}) {
    const CliRun r = sphdrp::test::run_cli(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    const std::vector<std::string> lines = stderr_lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << args << ": " << r.err;
    EXPECT_EQ(lines[0].rfind("sphdrp ", 0), 0u) << lines[0];
    EXPECT_EQ(r.out, "") << args;
  }
}

}  // namespace
