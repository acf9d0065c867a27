// `sphdrp duct --checkpoint-every N` and `sphdrp duct --resume DIR` as a user runs them:
//  - a run stopped by SIGTERM leaves summary.json ("complete": false), the probe rows up to the
//    stop, checkpoint.bin at the stop (listed in "files") and no temporary file;
//  - `--resume DIR` continues it: probe files, dispersion file, snapshots and duct.pvd equal an
//    uninterrupted run's byte for byte, summary.json lists the same files, says it resumed and
//    the checkpoint is gone;
//  - a run killed (SIGKILL) after a periodic checkpoint, with probe rows and a snapshot past it
//    and a temporary left behind, resumes to the same files;
//  - a truncated, altered or missing checkpoint, a run.toml changed since, another option
//    given with --resume and --checkpoint-every outside 1..1e9 are refused: one line, exit
//    status 2, the directory untouched.

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/temp_files.hpp"
#include "common/test_support.hpp"
#include "sphdrp/acoustics/duct_checkpoint.hpp"

namespace duct_resume_cli {

namespace fs = std::filesystem;
using nlohmann::json;
using sphdrp::test::Contains;
using sphdrp::test::slurp;
using sphdrp::test::StartsWith;
using sphdrp::test::TempDir;

/// A duct of 40 x 3 particles and 20 PML columns, 11364 steps, two probes (a dispersion file)
/// and a snapshot every 2000 steps: about 0.3 s in a release build.
const std::vector<std::string> small_run = {"--length",    "1.2",     "--height",  "0.09",    "--t-end",
                                            "0.5",         "--probe", "0.3,0.045", "--probe", "0.9,0.045",
                                            "--vtk-every", "2000",    "--threads", "1",       "--quiet"};

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) s += " '" + a + "'";
  return s;
}

sphdrp::test::CliRun run_duct_cli(const std::string& args) {
  return sphdrp::test::run_shell(fmt::format("'{}' duct {}", SPHDRP_CLI, args), false);
}

/// Data rows of a probe file (either layout).
long probe_rows(const fs::path& file) {
  std::istringstream in(slurp(file));
  std::string line;
  long rows = -1;  // the header
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++rows;
  return rows < 0 ? 0 : rows;
}

/// Starts the small run with `extra` options into `out`, waits until `ready(out)` and sends
/// `sig`; returns the wait status (-1: the run did not stop within a minute).
template <class Ready>
int stop_run(const fs::path& out, const std::vector<std::string>& extra, int sig, Ready ready) {
  std::vector<std::string> args = small_run;
  args.insert(args.end(), extra.begin(), extra.end());
  args.insert(args.end(), {"--out", out.string()});
  const pid_t pid = sphdrp::test::spawn_duct(args, out.string() + ".stderr");
  if (pid <= 0) return -1;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until && !ready(out)) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return status;  // ended before the signal
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, sig);
  return sphdrp::test::wait_for_process(pid, 60.0);
}

/// Every regular file of a directory and its bytes.
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) out[e.path().filename().string()] = slurp(e.path());
  return out;
}

using sphdrp::test::temporaries_in;

/// The runs the tests share: an uninterrupted one and one stopped by SIGTERM.
struct SharedRuns {
  TempDir tmp{"sphdrp_resume"};
  fs::path whole = tmp.path / "whole", stopped = tmp.path / "stopped";
  int stop_status = 0;
  std::string error;
  SharedRuns() {
    const auto r = run_duct_cli(joined(small_run) + " --out '" + whole.string() + "'");
    if (r.status != 0) error = "the uninterrupted run failed: " + r.err;
    // SIGTERM once the first rows are on disk (the stop writes the checkpoint, so none needs
    // to have been written before).
    stop_status = stop_run(stopped, {"--checkpoint-every", "5000"}, SIGTERM,
                           [](const fs::path& out) { return probe_rows(out / "probe_0.csv") >= 1; });
  }
};

SharedRuns& shared() {
  static SharedRuns runs;
  return runs;
}

fs::path copy_of(const fs::path& dir, const std::string& name) {
  const fs::path to = shared().tmp.path / name;
  fs::remove_all(to);
  fs::copy(dir, to, fs::copy_options::recursive);
  return to;
}

/// The resumed directory's files equal the uninterrupted run's, summary.json aside (timings,
/// "resumed_from_step"), whose "files" must be the same list.
void expect_uninterrupted_files(const fs::path& resumed, long from_step) {
  auto a = files_of(resumed), b = files_of(shared().whole);
  const json sa = json::parse(a["summary.json"]), sb = json::parse(b["summary.json"]);
  EXPECT_TRUE(sa["complete"].get<bool>());
  EXPECT_EQ(sa["files"], sb["files"]);
  EXPECT_EQ(sa["steps_completed"], sb["steps_completed"]);
  EXPECT_EQ(sa["probes"], sb["probes"]);  // the metrics, from the same record
  EXPECT_EQ(sa["resumed_from_step"], from_step);
  EXPECT_TRUE(StartsWith(sa["resume_command_line"].get<std::string>(), "sphdrp duct --resume"));
  // The first run's command line (the one that asked for checkpoints), not the resuming one.
  EXPECT_TRUE(Contains(sa["command_line"].get<std::string>(), "--checkpoint-every")) << sa["command_line"];
  a.erase("summary.json");
  b.erase("summary.json");
  b.erase("run.toml");  // its comment names the command line
  a.erase("run.toml");
  std::vector<std::string> names_a, names_b;
  for (const auto& [n, t] : a) names_a.push_back(n);
  for (const auto& [n, t] : b) names_b.push_back(n);
  EXPECT_EQ(names_a, names_b);
  for (const auto& [name, text] : b) EXPECT_TRUE(a[name] == text) << name << " differs from the uninterrupted run's";
  EXPECT_TRUE(a.count("probe_0.csv") && a.count("probe_1.csv") && a.count("dispersion_measured.csv"));
}

TEST(DuctResumeCli, SigtermLeavesACheckpointAndNoTemporary) {
  SharedRuns& s = shared();
  ASSERT_TRUE(s.error.empty()) << s.error;
  ASSERT_NE(s.stop_status, -1) << "the run did not stop within 60 s of SIGTERM";
  ASSERT_TRUE(WIFSIGNALED(s.stop_status)) << "the run ended before the signal (status " << s.stop_status << ")";
  EXPECT_EQ(WTERMSIG(s.stop_status), SIGTERM);
  const json summary = json::parse(slurp(s.stopped / "summary.json"));
  EXPECT_FALSE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["stopped_reason"], "SIGTERM");
  const long steps = summary["steps_completed"].get<long>();
  EXPECT_GT(steps, 0);
  EXPECT_LT(steps, summary["steps_planned"].get<long>());
  EXPECT_EQ(probe_rows(s.stopped / "probe_0.csv"), steps);  // the rows up to the stop
  EXPECT_TRUE(temporaries_in(s.stopped).empty()) << temporaries_in(s.stopped).front();
  EXPECT_EQ(summary["files"].back(), "checkpoint.bin");
  const std::string ck = slurp(s.stopped / "checkpoint.bin");
  const auto header = sphdrp::acoustics::read_checkpoint_header(ck, "checkpoint.bin");
  EXPECT_EQ(header.steps, steps);  // written at the stop
  EXPECT_EQ(header.checkpoint_every, 5000);
  const std::string err = slurp(s.stopped.string() + ".stderr");
  EXPECT_TRUE(Contains(err, fmt::format("`sphdrp duct --resume {}` continues it", s.stopped.string()))) << err;
}

TEST(DuctResumeCli, ResumeGivesTheUninterruptedFilesByteForByte) {
  SharedRuns& s = shared();
  ASSERT_TRUE(s.error.empty()) << s.error;
  ASSERT_TRUE(fs::exists(s.stopped / "checkpoint.bin"));
  const fs::path dir = copy_of(s.stopped, "resumed");
  const long from = json::parse(slurp(dir / "summary.json"))["steps_completed"].get<long>();
  const auto r = run_duct_cli(fmt::format("--resume '{}' --quiet", dir.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_FALSE(fs::exists(dir / "checkpoint.bin"));  // a complete run has no use for it
  expect_uninterrupted_files(dir, from);
  EXPECT_EQ(slurp(dir / "run.toml"), slurp(s.stopped / "run.toml"));  // the record stays
}

TEST(DuctResumeCli, AKilledRunResumesFromItsLastCheckpoint) {
  SharedRuns& s = shared();
  ASSERT_TRUE(s.error.empty()) << s.error;
  const fs::path dir = s.tmp.path / "killed";
  // Killed (no handler runs) after the checkpoint at step 3000 with rows past it on disk.
  const int status = stop_run(dir, {"--checkpoint-every", "3000"}, SIGKILL,
                              [](const fs::path& out) { return probe_rows(out / "probe_0.csv") >= 4100; });
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  const long rows = probe_rows(dir / "probe_0.csv");
  const auto header = sphdrp::acoustics::read_checkpoint_header(slurp(dir / "checkpoint.bin"), "checkpoint.bin");
  ASSERT_GE(header.steps, 3000);
  EXPECT_GT(rows, header.steps) << "no rows past the checkpoint: the test would not see them dropped";
  EXPECT_TRUE(fs::exists(dir / "snapshot_004000.vtu"));  // taken after the checkpoint
  std::ofstream(dir / ".checkpoint.bin.tmp-AbC123") << "a write the kill cut short";
  const auto r = run_duct_cli(fmt::format("--resume '{}'", dir.string()));  // not --quiet: its lines
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(Contains(r.err, fmt::format("duct: resuming {} at step {} of 11364", dir.string(), header.steps)))
      << r.err;
  EXPECT_TRUE(temporaries_in(dir).empty());
  expect_uninterrupted_files(dir, header.steps);
}

TEST(DuctResumeCli, RefusesWhatCannotResumeInOneLineTouchingNothing) {
  SharedRuns& s = shared();
  ASSERT_TRUE(s.error.empty()) << s.error;
  ASSERT_TRUE(fs::exists(s.stopped / "checkpoint.bin"));
  struct Case {
    std::string name, args, start;
    std::function<void(const fs::path&)> spoil;
  };
  const std::vector<Case> cases = {
      {"truncated", "", "sphdrp duct: --resume: ",
       [](const fs::path& d) { fs::resize_file(d / "checkpoint.bin", fs::file_size(d / "checkpoint.bin") / 2); }},
      {"altered", "", "sphdrp duct: --resume: ",
       [](const fs::path& d) {
         std::fstream f(d / "checkpoint.bin", std::ios::in | std::ios::out | std::ios::binary);
         f.seekp(static_cast<std::streamoff>(fs::file_size(d / "checkpoint.bin") / 2));
         f.put('\x5a');
       }},
      {"missing", "", "sphdrp duct: --resume: ", [](const fs::path& d) { fs::remove(d / "checkpoint.bin"); }},
      {"other_setup", "", "sphdrp duct: --resume: ",
       [](const fs::path& d) {
         std::string t = slurp(d / "run.toml");
         const auto at = t.find("\nq = ");
         ASSERT_NE(at, std::string::npos);
         t.insert(at + 5, "1");  // q = 11.02
         std::ofstream(d / "run.toml", std::ios::trunc) << t;
       }},
      {"other_option", " --q 2", "sphdrp duct: --resume: takes no other option", [](const fs::path&) {}},
      {"out_too", " --out /tmp/x", "sphdrp duct: --resume: takes no other option", [](const fs::path&) {}},
      {"every_zero", " --checkpoint-every 0", "sphdrp duct: --checkpoint-every: 0 is outside 1..1000000000",
       [](const fs::path&) {}},
      {"every_real", " --checkpoint-every 1.5", "sphdrp duct: --checkpoint-every: ", [](const fs::path&) {}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = copy_of(s.stopped, "refused_" + c.name);
    c.spoil(dir);
    const auto before = files_of(dir);
    const auto r = run_duct_cli(fmt::format("--resume '{}'{}", dir.string(), c.args));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(StartsWith(r.err, c.start)) << r.err;
    EXPECT_TRUE(files_of(dir) == before) << "the directory changed";
  }
  // Not a run's directory; --checkpoint-every of a fresh run.
  auto r = run_duct_cli(fmt::format("--resume '{}'", s.tmp.path.string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(Contains(r.err, "holds no run.toml")) << r.err;
  const fs::path fresh = s.tmp.path / "fresh";
  r = run_duct_cli(fmt::format("--checkpoint-every -3 --out '{}'", fresh.string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(StartsWith(r.err, "sphdrp duct: --checkpoint-every: -3 is outside 1..1000000000")) << r.err;
  EXPECT_FALSE(fs::exists(fresh));
}

}  // namespace duct_resume_cli
