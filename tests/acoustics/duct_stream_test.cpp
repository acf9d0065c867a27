// Runs a user can trust (streamed outputs, --overwrite, SIGINT/SIGTERM):
//  - `sphdrp duct` stopped by SIGTERM / SIGINT after its first probe rows: the process ends by
//    the signal (a shell reports 143 / 130), summary.json says "complete": false with the
//    signal as "stopped_reason", the probe rows and snapshots so far are there in the complete
//    layout, and no temporary file is left;
//  - an existing non-empty --out is refused (exit 2, one line, nothing touched) unless
//    --overwrite, which removes the old contents whole, and only once the set-up succeeded;
//    symbolic links, `--out . --overwrite`; the same rule for `sphdrp paper`; an --out that is
//    an input file or a FIFO;
//  - api::run_duct streaming: the partial file read during the run holds one row per step taken,
//    with the values of the complete file; the written files equal the in-memory texts; the
//    heap does not grow with the number of snapshots.

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <malloc.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/temp_files.hpp"
#include "common/test_support.hpp"
#include "sphdrp/acoustics/duct_config.hpp"
#include "sphdrp/api/duct.hpp"
#include "sphdrp/api/output.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using sphdrp::test::Contains;
using sphdrp::test::slurp;
using sphdrp::test::StartsWith;
using sphdrp::test::TempDir;

namespace {

using sphdrp::test::CliRun;

/// Runs `sphdrp <args>` through the shell in `cwd` (empty: here), standard error captured.
CliRun cli(const std::string& args, const TempDir&, const fs::path& cwd = {}) {
  const std::string cd = cwd.empty() ? std::string() : fmt::format("cd '{}' && ", cwd.string());
  return sphdrp::test::run_shell(fmt::format("{}'{}' {}", cd, SPHDRP_CLI, args), false);
}

long count_lines(const std::string& s) { return static_cast<long>(std::count(s.begin(), s.end(), '\n')); }

/// Every entry of a directory (names), recursively, with each regular file's contents.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? slurp(e.path()) : std::string("<dir>");
  return out;
}

using sphdrp::test::temporaries_in;

using sphdrp::test::spawn_duct;
using sphdrp::test::wait_for_process;

/// The data rows (lines not starting with '#', after the header) of a CSV text.
std::vector<std::string> data_rows(const std::string& csv) {
  std::vector<std::string> rows;
  std::istringstream in(csv);
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    rows.push_back(line);
  }
  return rows;
}

std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream ss(row);
  std::string c;
  while (std::getline(ss, c, ',')) out.push_back(c);
  return out;
}

// ---- signals --------------------------------------------------------------------------------

class DuctSignal : public ::testing::TestWithParam<int> {};

TEST_P(DuctSignal, StopsAtTheNextStepWithTheRecordSoFar) {
  const int sig = GetParam();
  const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
  TempDir tmp;
  const fs::path out = tmp.path / "run", err = tmp.path / "stderr.txt";
  // The default duct (2200 particles) to t = 2 s: 45455 steps, tens of seconds if not stopped.
  const pid_t pid = spawn_duct({"--t-end", "2", "--vtk-every", "100", "--quiet", "--out", out.string()}, err);
  ASSERT_GT(pid, 0);
  // Wait for the first rows of the streamed probe file.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  long rows = 0;
  while (std::chrono::steady_clock::now() < until) {
    rows = static_cast<long>(data_rows(slurp(out / "probe_0.csv")).size());
    if (rows >= 300) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GE(rows, 300) << "no probe rows streamed within 60 s";
  EXPECT_FALSE(fs::exists(out / "summary.json"));  // the run has not ended
  ASSERT_EQ(::kill(pid, sig), 0);
  const int status = wait_for_process(pid, 60.0);
  ASSERT_NE(status, -1) << "the run did not stop within 60 s of " << name;
  // Ended by the signal itself (default action re-raised): a shell reports 128 + n.
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  EXPECT_EQ(WTERMSIG(status), sig);
  EXPECT_EQ(128 + WTERMSIG(status), sig == SIGINT ? 130 : 143);

  const json s = json::parse(slurp(out / "summary.json"));
  EXPECT_FALSE(s["complete"].get<bool>());
  EXPECT_EQ(s["stopped_reason"], name);
  const long steps = s["steps_completed"].get<long>();
  EXPECT_GE(steps, rows);
  EXPECT_LT(steps, s["steps_planned"].get<long>());
  // The probe file in the complete layout, one row per step taken.
  const std::string csv = slurp(out / "probe_0.csv");
  EXPECT_TRUE(StartsWith(csv,
                         "# units.t: s\n# units.p: Pa\n# units.p_exact: Pa\n# units.p_predicted: Pa\n# units.u: m/s\n# "
                         "units.v: m/s\nt,p,p_exact,p_predicted,u,v\n"));
  EXPECT_EQ(count_lines(csv) - 7, steps);  // 6 units lines and the header
  // The snapshots so far, each listed in duct.pvd and in the summary.
  const std::string pvd = slurp(out / "duct.pvd");
  long vtu = 0;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ".vtu") {
      ++vtu;
      EXPECT_TRUE(Contains(pvd, e.path().filename().string()));
      EXPECT_TRUE(Contains(slurp(e.path()), "</VTKFile>")) << e.path();  // whole
    }
  EXPECT_GE(vtu, 1 + rows / 100);
  EXPECT_EQ(static_cast<long>(s["files"].size()), vtu + 3);  // + run.toml, probe_0.csv, duct.pvd
  EXPECT_TRUE(fs::exists(out / "run.toml"));                 // the record, written before the first step
  EXPECT_TRUE(temporaries_in(out).empty()) << temporaries_in(out).front();
  const std::string e = slurp(err);
  EXPECT_EQ(count_lines(e), 1) << e;
  EXPECT_TRUE(StartsWith(e, fmt::format("sphdrp duct: stopped by {} after {} of", name, steps))) << e;
}

INSTANTIATE_TEST_SUITE_P(Signals, DuctSignal, ::testing::Values(SIGTERM, SIGINT),
                         [](const auto& p) { return std::string(p.param == SIGINT ? "SIGINT" : "SIGTERM"); });

// ---- --out and --overwrite --------------------------------------------------------------------

const char* short_duct = "--length 1.5 --height 0.06 --quiet";

TEST(DuctOut, NonEmptyDirectoryRefusedAndUntouched) {
  TempDir tmp;
  const fs::path out = tmp.path / "old";
  fs::create_directories(out / "sub");
  std::ofstream(out / "summary.json") << "the earlier run";
  std::ofstream(out / "sub" / "keep.txt") << "keep";
  std::ofstream(out / ".hidden") << "x";
  const auto before = contents(out);
  const CliRun r = cli(fmt::format("duct {} --out '{}'", short_duct, out.string()), tmp);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_TRUE(StartsWith(r.err, fmt::format("sphdrp duct: --out: '{}' is not empty (3 entries", out.string())))
      << r.err;
  EXPECT_TRUE(Contains(r.err, "--overwrite")) << r.err;
  EXPECT_EQ(contents(out), before);
  // An empty directory is fine.
  const fs::path empty = tmp.path / "empty";
  fs::create_directory(empty);
  EXPECT_EQ(cli(fmt::format("duct {} --out '{}'", short_duct, empty.string()), tmp).status, 0);
  EXPECT_TRUE(fs::exists(empty / "summary.json"));
}

TEST(DuctOut, OverwriteReplacesTheOldContentsWholeOnlyOnceTheRunStarts) {
  TempDir tmp;
  const fs::path out = tmp.path / "old";
  fs::create_directories(out / "sub");
  std::ofstream(out / "stray.csv") << "an earlier run";
  std::ofstream(out / "sub" / "x") << "x";
  std::ofstream(out / "probe_7.csv") << "t,p\n";
  // Bad input with --overwrite: refused before anything is touched.
  const auto before = contents(out);
  const CliRun bad = cli(fmt::format("duct {} --dt 1e-3 --overwrite --out '{}'", short_duct, out.string()), tmp);
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(StartsWith(bad.err, "sphdrp duct: --dt:")) << bad.err;
  EXPECT_EQ(contents(out), before);
  // --overwrite: the new run alone.
  const CliRun r = cli(fmt::format("duct {} --overwrite --out '{}'", short_duct, out.string()), tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"probe_0.csv", "run.toml", "summary.json"}));
  const json s = json::parse(slurp(out / "summary.json"));
  EXPECT_FALSE(s["inputs"].contains("overwrite"));  // where, not what
  EXPECT_EQ(s["files"], json::array({"run.toml", "probe_0.csv"}));
}

TEST(DuctOut, SymbolicLinksAndTheCurrentDirectory) {
  TempDir tmp;
  const fs::path target = tmp.path / "target";
  fs::create_directory(target);
  const fs::path to_dir = tmp.path / "to_dir";
  fs::create_directory_symlink(target, to_dir);
  // A link to an (empty) directory is followed.
  ASSERT_EQ(cli(fmt::format("duct {} --out '{}'", short_duct, to_dir.string()), tmp).status, 0);
  EXPECT_TRUE(fs::is_symlink(to_dir));
  EXPECT_TRUE(fs::exists(target / "summary.json"));
  // With --overwrite the link stays and the directory it points to is emptied and refilled.
  std::ofstream(target / "stray") << "x";
  ASSERT_EQ(cli(fmt::format("duct {} --overwrite --out '{}'", short_duct, to_dir.string()), tmp).status, 0);
  EXPECT_TRUE(fs::is_symlink(to_dir));
  EXPECT_FALSE(fs::exists(target / "stray"));
  EXPECT_TRUE(fs::exists(target / "summary.json"));
  // A link to a file, or to nothing, is refused.
  const fs::path file = tmp.path / "file";
  std::ofstream(file) << "keep";
  const fs::path to_file = tmp.path / "to_file", dangling = tmp.path / "dangling";
  fs::create_symlink(file, to_file);
  fs::create_symlink(tmp.path / "nowhere", dangling);
  for (const auto& [link, what] : {std::pair{to_file, "a regular file"}, std::pair{dangling, "nothing"}}) {
    const CliRun r = cli(fmt::format("duct {} --overwrite --out '{}'", short_duct, link.string()), tmp);
    EXPECT_EQ(r.status, 2) << link;
    EXPECT_TRUE(
        StartsWith(r.err, fmt::format("sphdrp duct: --out: '{}' is a symbolic link to {};", link.string(), what)))
        << r.err;
    EXPECT_TRUE(fs::is_symlink(link));
  }
  EXPECT_EQ(slurp(file), "keep");
  EXPECT_FALSE(fs::exists(tmp.path / "nowhere"));
  // --out . --overwrite (the current directory, or one holding it) is refused.
  const fs::path work = tmp.path / "work";
  fs::create_directories(work / "inner");
  std::ofstream(work / "precious.txt") << "keep";
  const auto before = contents(work);
  for (const std::string dir : {".", ".."}) {
    const CliRun r =
        cli(fmt::format("duct {} --overwrite --out {}", short_duct, dir), tmp, dir == "." ? work : work / "inner");
    EXPECT_EQ(r.status, 2) << dir;
    EXPECT_TRUE(Contains(r.err, "holds the current directory")) << r.err;
  }
  EXPECT_EQ(contents(work), before);
}

TEST(DuctOut, OverwriteIsNotATomlKey) {
  // Replacing earlier results is asked for on the command line, not kept in a config file.
  TempDir tmp;
  const fs::path cfg = tmp.path / "run.toml";
  std::ofstream(cfg) << "overwrite = true\n";
  const fs::path out = tmp.path / "old";
  fs::create_directory(out);
  std::ofstream(out / "keep") << "keep";
  const CliRun r = cli(fmt::format("duct {} --config '{}' --out '{}'", short_duct, cfg.string(), out.string()), tmp);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(Contains(r.err, "key 'overwrite': unknown key")) << r.err;
  EXPECT_EQ(slurp(out / "keep"), "keep");
}

TEST(PaperOut, NonEmptyRefusedBeforeComputingAndOverwriteReplaces) {
  TempDir tmp;
  const fs::path out = tmp.path / "paper";
  fs::create_directory(out);
  std::ofstream(out / "stray.md") << "an earlier run";
  const std::string quick = "--q-step 0.1 --n 20";
  const CliRun r = cli(fmt::format("paper {} --out '{}'", quick, out.string()), tmp);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_TRUE(StartsWith(r.err, fmt::format("sphdrp paper: --out: '{}' is not empty", out.string()))) << r.err;
  EXPECT_EQ(slurp(out / "stray.md"), "an earlier run");
  const CliRun o = cli(fmt::format("paper {} --overwrite --out '{}' > /dev/null", quick, out.string()), tmp);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_FALSE(fs::exists(out / "stray.md"));
  long entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
  EXPECT_EQ(entries, 7);  // the paper's files and nothing else (no temporary directory)
}

TEST(FileOut, AnInputFileOrAFifoIsNotReplaced) {
  TempDir tmp;
  // A kernel file given as --kernel and as --out.
  const fs::path kernel = tmp.path / "k.json";
  fs::copy_file(fs::path(SPHDRP_SOURCE_DIR) / "data" / "kernels" / "drp_line_abs.json", kernel);
  const std::string original = slurp(kernel);
  const CliRun r = cli(fmt::format("kstar --kernel '{}' --out '{}'", kernel.string(), kernel.string()), tmp);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(
      StartsWith(r.err, fmt::format("sphdrp kstar: --out: '{}' is the file given as --kernel", kernel.string())))
      << r.err;
  EXPECT_EQ(slurp(kernel), original);
  // A symbolic link to a device: refused, the link left alone.
  const fs::path to_null = tmp.path / "to_null";
  fs::create_symlink("/dev/null", to_null);
  const CliRun n = cli(fmt::format("kstar --kernel cubic --q 1.02 --out '{}'", to_null.string()), tmp);
  EXPECT_EQ(n.status, 2);
  EXPECT_TRUE(StartsWith(n.err, fmt::format("sphdrp kstar: --out: '{}' is a symbolic link", to_null.string())))
      << n.err;
  EXPECT_TRUE(fs::is_symlink(to_null));
  EXPECT_EQ(fs::read_symlink(to_null), "/dev/null");
  // A FIFO as design's --out: refused, not replaced by a regular file (and not blocked on).
  const fs::path fifo = tmp.path / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CliRun d =
      cli(fmt::format("design --dim 1 --radius 2.1 --starts 1 --max-evaluations 50 --quiet --out '{}'", fifo.string()),
          tmp);
  EXPECT_EQ(d.status, 2);
  EXPECT_TRUE(StartsWith(d.err, fmt::format("sphdrp design: --out: '{}' is a FIFO", fifo.string()))) << d.err;
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_TRUE(temporaries_in(tmp.path).empty());
}

TEST(PaperSignal, SigtermWhileComputingLeavesNothing) {
  TempDir tmp;
  const fs::path out = tmp.path / "paper", err = tmp.path / "stderr.txt";
  // A paper with a fine Figure 4 sweep (q step 1e-5, one thread: seconds) stopped 0.3 s in.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGTERM, SIG_DFL);
    const int fd = ::open("/dev/null", O_WRONLY);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::execl(SPHDRP_CLI, SPHDRP_CLI, "paper", "--q-step", "0.00001", "--threads", "1", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const int status = wait_for_process(pid, 60.0);
  ASSERT_NE(status, -1);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) GTEST_SKIP() << "paper finished within 0.3 s";
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  // Nothing, or (had the signal come during the writes) everything and no temporary directory.
  if (fs::exists(out)) {
    EXPECT_TRUE(temporaries_in(out).empty());
    long entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
    EXPECT_TRUE(entries == 0 || entries == 7) << entries;
  }
}

// ---- api::run_duct: streaming ---------------------------------------------------------------

sphdrp::acoustics::DuctConfig small_config(const fs::path& out) {
  sphdrp::acoustics::DuctConfig c;
  c.length = 1.5;
  c.height = 0.06;
  c.probes = {{0.6, 0.03}, {0.9, 0.03}};
  c.quiet = true;
  c.out = out.string();
  return c;
}

TEST(DuctStream, RowsAreOnDiskAsTheRunGoesWithTheCompleteFilesValues) {
  TempDir tmp;
  const fs::path out = tmp.path / "run";
  const sphdrp::acoustics::DuctConfig c = small_config(out);
  sphdrp::api::DuctProgress progress;
  std::vector<std::pair<long, std::string>> seen;  // (steps taken, probe_1.csv as it was then)
  progress.step = [&](long step, long total, double) {
    if (step < total) seen.emplace_back(step, slurp(out / "probe_1.csv"));
  };
  const sphdrp::api::DuctRun r = sphdrp::api::run_duct(c, progress);
  ASSERT_TRUE(r.complete);
  ASSERT_GE(seen.size(), 10u);
  const std::vector<std::string> final_rows = data_rows(slurp(out / "probe_1.csv"));
  ASSERT_EQ(static_cast<long>(final_rows.size()), r.steps);
  for (const auto& [step, partial] : seen) {
    EXPECT_TRUE(StartsWith(partial, "# tool: sphdrp\n")) << partial.substr(0, 80);
    EXPECT_TRUE(Contains(partial, "\nt,p,p_exact,u,v\n"));
    const std::vector<std::string> rows = data_rows(partial);
    ASSERT_EQ(static_cast<long>(rows.size()), step);  // every step taken is on disk
    // Each streamed row holds the complete file's t, p, p_exact, u, v (leapfrog u(t_n) included).
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const auto a = cells(rows[k]), b = cells(final_rows[k]);
      ASSERT_EQ(a.size(), 5u);
      ASSERT_EQ(b.size(), 6u);
      EXPECT_EQ(a, (std::vector<std::string>{b[0], b[1], b[2], b[4], b[5]})) << "row " << k;
    }
  }
}

TEST(DuctStream, WrittenFilesEqualTheInMemoryRun) {
  TempDir tmp;
  const fs::path out = tmp.path / "run";
  sphdrp::acoustics::DuctConfig c = small_config(out);
  c.integrator = sphdrp::Integrator::rk4;
  const sphdrp::api::DuctRun mem = sphdrp::api::run_duct(c, {}, sphdrp::api::DuctFiles::memory);
  EXPECT_TRUE(mem.files.empty());
  EXPECT_FALSE(fs::exists(out));
  const sphdrp::api::DuctRun disk = sphdrp::api::run_duct(c);
  EXPECT_EQ(disk.files, (std::vector<std::string>{"run.toml", "probe_0.csv", "probe_1.csv", "dispersion_measured.csv",
                                                  "summary.json"}));
  EXPECT_EQ(slurp(out / "run.toml"), disk.run_toml);
  EXPECT_EQ(mem.run_toml, disk.run_toml);  // a built-in kernel: the same record
  ASSERT_EQ(mem.probe_csv.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(slurp(out / fmt::format("probe_{}.csv", i)), mem.probe_csv[i]) << i;
    EXPECT_TRUE(StartsWith(mem.probe_csv[i],
                           "# units.t: s\n# units.p: Pa\n# units.p_exact: Pa\n# units.p_predicted: Pa\n# units.u: "
                           "m/s\n# units.v: m/s\nt,p,p_exact,p_predicted,u,v\n"));
  }
  EXPECT_EQ(slurp(out / "dispersion_measured.csv"), mem.dispersion_csv);
  EXPECT_EQ(slurp(out / "summary.json"), disk.summary_json);
  EXPECT_TRUE(temporaries_in(out).empty());
}

TEST(DuctStream, SnapshotsAreWrittenAndDroppedNotKept) {
  TempDir tmp;
  const fs::path out = tmp.path / "run";
  sphdrp::acoustics::DuctConfig c = small_config(out);
  c.vtk_every = 1;  // a snapshot at every step
  sphdrp::api::DuctProgress progress;
  std::vector<std::size_t> heap;  // bytes allocated, at 5 %, 10 %, ... of the run
  progress.step = [&](long, long, double) {
    const struct mallinfo2 m = mallinfo2();
    heap.push_back(m.uordblks + m.hblkhd);
  };
  const sphdrp::api::DuctRun r = sphdrp::api::run_duct(c, progress);
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.snapshots, r.steps + 1);
  const std::size_t snapshot_bytes = fs::file_size(out / "snapshot_000000.vtu");
  long vtu = 0;
  for (const auto& e : fs::directory_iterator(out)) vtu += e.path().extension() == ".vtu" ? 1 : 0;
  EXPECT_EQ(vtu, r.snapshots);
  // What the run returns holds no snapshot ...
  std::size_t held = r.summary_json.size() + r.dispersion_csv.size();
  for (const auto& s : r.probe_csv) held += s.size();
  for (const auto& s : r.files) held += s.size();
  for (const auto& s : r.report) held += s.size();
  EXPECT_LT(held, 2 * snapshot_bytes + r.probe_csv.size() * r.probe_csv[0].size() + r.summary_json.size());
  // ... and the heap does not grow with their number: from 5 % to 100 % of the run, ~0.95 x
  // steps snapshots were taken; keeping them would add that many times snapshot_bytes (the
  // bookkeeping that does grow, the record and the snapshots' names, is a few % of it).
  ASSERT_GE(heap.size(), 2u);
  const double growth = static_cast<double>(heap.back()) - static_cast<double>(heap.front());
  const double kept = 0.95 * static_cast<double>(r.steps) * static_cast<double>(snapshot_bytes);
  EXPECT_LT(growth, 0.1 * kept) << "heap grew " << growth << " bytes; keeping the snapshots: " << kept;
}

TEST(DuctStream, StopPredicateEndsTheRunWithCompleteFalse) {
  TempDir tmp;
  const fs::path out = tmp.path / "run";
  const sphdrp::acoustics::DuctConfig c = small_config(out);
  sphdrp::api::DuctProgress progress;
  long asked = 0;
  progress.stop = [&]() { return ++asked > 100 ? std::string("SIGTERM") : std::string(); };
  const sphdrp::api::DuctRun r = sphdrp::api::run_duct(c, progress);
  EXPECT_FALSE(r.complete);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.steps, 100);
  EXPECT_EQ(r.stopped_reason, "SIGTERM");
  const json s = json::parse(slurp(out / "summary.json"));
  EXPECT_FALSE(s["complete"].get<bool>());
  EXPECT_EQ(s["stopped_reason"], "SIGTERM");
  EXPECT_EQ(s["steps_completed"].get<long>(), 100);
  EXPECT_EQ(data_rows(slurp(out / "probe_0.csv")).size(), 100u);
  EXPECT_FALSE(fs::exists(out / "dispersion_measured.csv"));  // no phase speed from a cut record
  EXPECT_TRUE(r.report.empty());
}

}  // namespace
