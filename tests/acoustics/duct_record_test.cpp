// The record of a `sphdrp duct` run (run.toml, kernel.json, summary.json "version",
// "command_line", "resolved"), run as a subprocess: `sphdrp duct --config DIR/run.toml --out
// DIR2` writes the same probe records byte for byte, options given override the record's, and a
// recorded kernel file whose bytes changed is refused.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/temp_files.hpp"
#include "common/test_support.hpp"
#include "sphdrp/acoustics/duct_config.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using sphdrp::test::CliRun;
using sphdrp::test::Contains;
using sphdrp::test::slurp;
using sphdrp::test::StartsWith;
using sphdrp::test::TempDir;

namespace {

/// `sphdrp duct <args>`, standard output discarded, run from `cwd`.
CliRun record_duct(const fs::path& cwd, const std::string& args) {
  return sphdrp::test::run_shell(fmt::format("cd '{}' && '{}' duct {} > /dev/null", cwd.string(), SPHDRP_CLI, args),
                                 false);
}

const char* record_small = "--length 1.5 --height 0.06 --quiet";

long record_lines(const std::string& s) { return static_cast<long>(std::count(s.begin(), s.end(), '\n')); }

/// The probe files of a run directory, whole (the complete record has no metadata lines).
std::vector<std::string> record_probes(const fs::path& dir) {
  std::vector<std::string> out;
  for (int i = 0; fs::exists(dir / fmt::format("probe_{}.csv", i)); ++i)
    out.push_back(slurp(dir / fmt::format("probe_{}.csv", i)));
  return out;
}

/// The digest by coreutils' sha256sum, independent of sphdrp's own.
std::string digest_by_coreutils(const fs::path& file) {
  const CliRun r = sphdrp::test::run_shell(fmt::format("sha256sum '{}'", file.string()));
  return r.out.substr(0, 64);
}

}  // namespace

TEST(DuctRecord, RunTomlReproducesTheProbeRecordsExactly) {
  TempDir tmp;
  const fs::path dir = tmp.path / "run", again = tmp.path / "again", plain = tmp.path / "plain";
  const std::string options = "--q 1.3 --dt 3.1e-5 --probe 0.6,0.03 --probe 0.9,0.045 --integrator rk4 --pml-alpha 0.7";
  const CliRun r = record_duct(tmp.path, fmt::format("{} {} --out '{}'", record_small, options, dir.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string toml = slurp(dir / "run.toml");
  EXPECT_TRUE(Contains(toml, "\nq = 1.3\n")) << toml;
  EXPECT_TRUE(Contains(toml, "\ndt = 3.1e-05\n")) << toml;
  EXPECT_TRUE(Contains(toml, "\nintegrator = \"rk4\"\n")) << toml;
  EXPECT_TRUE(Contains(toml, "\nprobe = [[0.6, 0.03], [0.9, 0.045]]\n")) << toml;
  EXPECT_TRUE(Contains(toml, "\nc0 = 340.0\n")) << toml;  // a float that reads back as a float
  EXPECT_TRUE(Contains(toml, fmt::format("\n# out = \"{}\"\n", dir.string()))) << toml;  // where: not recorded
  EXPECT_TRUE(Contains(toml, "\n# quiet = true\n")) << toml;
  EXPECT_TRUE(Contains(toml, "# command line: ")) << toml;
  // Rerun from the record (quiet is not recorded): the same probe records, byte for byte.
  const CliRun r2 = record_duct(
      tmp.path, fmt::format("--config '{}' --out '{}' --quiet", (dir / "run.toml").string(), again.string()));
  ASSERT_EQ(r2.status, 0) << r2.err;
  const std::vector<std::string> first = record_probes(dir), second = record_probes(again);
  ASSERT_EQ(first.size(), 2u);
  ASSERT_EQ(second.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(StartsWith(first[i],
                           "# units.t: s\n# units.p: Pa\n# units.p_exact: Pa\n# units.p_predicted: Pa\n# units.u: "
                           "m/s\n# units.v: m/s\nt,p,p_exact,p_predicted,u,v\n"));
    EXPECT_GT(record_lines(first[i]), 100);
    EXPECT_EQ(first[i], second[i]) << "probe " << i;
  }
  // The rerun's record is the same record (but for its command line).
  const json s1 = json::parse(slurp(dir / "summary.json")), s2 = json::parse(slurp(again / "summary.json"));
  EXPECT_EQ(s1["resolved"], s2["resolved"]);
  EXPECT_EQ(s1["steps"], s2["steps"]);
  // Without the record's options the rows differ (what the comparison above can see).
  ASSERT_EQ(record_duct(tmp.path,
                        fmt::format("{} --probe 0.6,0.03 --probe 0.9,0.045 --out '{}'", record_small, plain.string()))
                .status,
            0);
  EXPECT_NE(record_probes(plain)[0], first[0]);
}

TEST(DuctRecord, EverySourceAndSchemeSettingReplaysFromItsRecord) {
  // Options that only apply with another one (bandwidth: gaussian; frequency, cycles: tone
  // burst) must be recorded so that the record is accepted again, not refused.
  for (const std::string options : {"--source tone-burst", "--source tone-burst --frequency 400 --cycles 3",
                                    "--bandwidth 800 --correction first-moment", "--source tone-burst --t0 1e-4"}) {
    TempDir tmp;
    const fs::path dir = tmp.path / "run", again = tmp.path / "again";
    const CliRun r = record_duct(tmp.path, fmt::format("{} {} --out '{}'", record_small, options, dir.string()));
    ASSERT_EQ(r.status, 0) << options << ": " << r.err;
    const CliRun r2 = record_duct(
        tmp.path, fmt::format("--config '{}' --out '{}' --quiet", (dir / "run.toml").string(), again.string()));
    ASSERT_EQ(r2.status, 0) << options << ": " << r2.err << slurp(dir / "run.toml");
    EXPECT_EQ(record_probes(dir), record_probes(again)) << options;
  }
}

TEST(DuctRecord, OptionsGivenOverrideTheRecordOutAmongThem) {
  TempDir tmp;
  const fs::path dir = tmp.path / "run", other = tmp.path / "other";
  ASSERT_EQ(record_duct(tmp.path,
                        fmt::format("{} --q 1.3 --integrator rk4 --t-end 0.004 --out '{}'", record_small, dir.string()))
                .status,
            0);
  // run.toml's `out` is a comment: the record's directory is not written again ...
  const CliRun r = record_duct(
      tmp.path, fmt::format("--config '{}' --q 1.02 --out '{}' --quiet", (dir / "run.toml").string(), other.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = json::parse(slurp(other / "summary.json"));
  EXPECT_DOUBLE_EQ(s["inputs"]["q"].get<double>(), 1.02);       // the option
  EXPECT_EQ(s["inputs"]["integrator"], "rk4");                  // the record
  EXPECT_DOUBLE_EQ(s["inputs"]["t_end"].get<double>(), 0.004);  // the record
  EXPECT_DOUBLE_EQ(s["resolved"]["q"].get<double>(), 1.02);
  EXPECT_TRUE(Contains(slurp(other / "run.toml"), "\nq = 1.02\n"));
  // ... and a TOML `out` (a config written by hand) is overridden by --out too.
  const fs::path cfg = tmp.path / "with_out.toml", third = tmp.path / "third";
  std::ofstream(cfg) << slurp(dir / "run.toml") << fmt::format("out = \"{}\"\n", (tmp.path / "not_this").string());
  ASSERT_EQ(record_duct(tmp.path, fmt::format("--config '{}' --out '{}' --quiet", cfg.string(), third.string())).status,
            0);
  EXPECT_TRUE(fs::exists(third / "summary.json"));
  EXPECT_FALSE(fs::exists(tmp.path / "not_this"));
  // Without --out the record's directory, non-empty, is refused (and left as it was).
  const std::string before = slurp(dir / "summary.json");
  const CliRun same =
      record_duct(tmp.path, fmt::format("--config '{}' --out '{}'", (dir / "run.toml").string(), dir.string()));
  EXPECT_EQ(same.status, 2);
  EXPECT_TRUE(Contains(same.err, "is not empty")) << same.err;
  EXPECT_EQ(slurp(dir / "summary.json"), before);
}

TEST(DuctRecord, SummaryHasVersionCommandLineAndResolved) {
  TempDir tmp;
  const fs::path dir = tmp.path / "run";
  ASSERT_EQ(
      record_duct(tmp.path, fmt::format("{} --q 1.3 --t-end 0.004 --out '{}'", record_small, dir.string())).status, 0);
  const json s = json::parse(slurp(dir / "summary.json"));
  const CliRun v = sphdrp::test::run_shell(fmt::format("'{}' --version", SPHDRP_CLI));
  ASSERT_EQ(v.status, 0);
  std::string version = v.out;
  while (!version.empty() && (version.back() == '\n' || version.back() == ' ')) version.pop_back();
  ASSERT_FALSE(version.empty());
  EXPECT_EQ(s["version"], version);
  EXPECT_EQ(s["command_line"],
            fmt::format("sphdrp duct {} --q 1.3 --t-end 0.004 --out {}", record_small, dir.string()));
  const json& res = s["resolved"];
  EXPECT_DOUBLE_EQ(res["q"].get<double>(), 1.3);
  EXPECT_DOUBLE_EQ(res["t-end"].get<double>(), 0.004);
  EXPECT_DOUBLE_EQ(res["t0"].get<double>(), 4.5e-3);  // as used (the default 4.5 / B)
  EXPECT_EQ(res["kernel"], "cubic");
  EXPECT_TRUE(res["kernel-sha256"].is_null());  // a built-in kernel
  // Every TOML key of the field table that describes the run, and no other; each one in run.toml.
  const std::string toml = slurp(dir / "run.toml");
  std::size_t recorded = 0;
  for (const auto& f : sphdrp::acoustics::duct_fields().fields) {
    if (!f.info.toml) continue;
    const std::string key = sphdrp::spell_parameter(f.info.name, sphdrp::Spelling::toml);
    if (!sphdrp::acoustics::describes_the_run(f.info)) {
      EXPECT_FALSE(res.contains(key)) << key;
      continue;
    }
    ++recorded;
    EXPECT_TRUE(res.contains(key)) << key;
    EXPECT_TRUE(Contains(toml, res[key].is_null() ? "\n# " + key + ": not set\n" : "\n" + key + " = ")) << key;
  }
  EXPECT_EQ(res.size(), recorded);
  EXPECT_EQ(s["version"], version);
  EXPECT_TRUE(Contains(toml, fmt::format("(sphdrp {})", version))) << toml;
}

TEST(DuctRecord, AKernelFileIsCopiedHashedAndAChangedOneRefused) {
  TempDir tmp;
  // A kernel file designed for the square lattice, fully discrete (leapfrog, C = 1.4): the
  // duct runs at its q and with dt = C dx / c0, which the record must carry to the last bit.
  const fs::path kdir = tmp.path / "kernels";
  fs::create_directory(kdir);
  const fs::path kernel = kdir / "designed.json";
  fs::copy_file(fs::path(SPHDRP_SOURCE_DIR) / "data" / "kernels" / "drp_square_leapfrog.json", kernel);
  const fs::path dir = tmp.path / "run", again = tmp.path / "again", bad = tmp.path / "bad";
  const CliRun r = record_duct(tmp.path, fmt::format("{} --kernel '{}' --probe 0.6,0.03 --out '{}'", record_small,
                                                     kernel.string(), dir.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string digest = digest_by_coreutils(kernel);
  ASSERT_EQ(digest.size(), 64u);
  EXPECT_EQ(slurp(dir / "kernel.json"), slurp(kernel));  // the record holds the file itself
  const std::string toml = slurp(dir / "run.toml");
  EXPECT_TRUE(Contains(toml, "\nkernel = \"kernel.json\"\n")) << toml;
  EXPECT_TRUE(Contains(toml, fmt::format("\nkernel-sha256 = \"{}\"\n", digest))) << toml;
  EXPECT_TRUE(Contains(toml, kernel.string())) << toml;  // the original path, in a comment
  const json s = json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(s["design"]["sha256"], digest);
  EXPECT_EQ(s["inputs"]["kernel"], kernel.string());
  EXPECT_EQ(s["inputs"]["kernel_sha256"], digest);
  EXPECT_EQ(s["resolved"]["kernel"], "kernel.json");
  EXPECT_EQ(s["files"][0], "kernel.json");
  // The original file removed, the record read from elsewhere: the kernel is the record's copy.
  fs::remove(kernel);
  const fs::path elsewhere = tmp.path / "elsewhere";
  fs::create_directory(elsewhere);
  const CliRun r2 = record_duct(
      elsewhere, fmt::format("--config '{}' --out '{}' --quiet", (dir / "run.toml").string(), again.string()));
  ASSERT_EQ(r2.status, 0) << r2.err;
  const std::vector<std::string> first = record_probes(dir), second = record_probes(again);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_GT(record_lines(first[0]), 50);
  EXPECT_EQ(first[0], second[0]);
  const json s2 = json::parse(slurp(again / "summary.json"));
  EXPECT_EQ(s2["inputs"]["dt"], s["inputs"]["dt"]);
  EXPECT_EQ(s2["design"]["sha256"], digest);
  EXPECT_FALSE(s2.contains("warnings") && !s2["warnings"].empty()) << s2["warnings"];  // it runs as designed
  EXPECT_EQ(slurp(again / "kernel.json"), slurp(dir / "kernel.json"));
  // The copy changed (still a valid kernel file): refused, one line naming the record's key, nothing written.
  std::ofstream(dir / "kernel.json", std::ios::app) << "\n";
  const CliRun b = record_duct(
      elsewhere, fmt::format("--config '{}' --out '{}' --quiet", (dir / "run.toml").string(), bad.string()));
  EXPECT_EQ(b.status, 2);
  EXPECT_EQ(record_lines(b.err), 1) << b.err;
  // The kernel is run.toml's: the error names that file, line and key.
  EXPECT_TRUE(StartsWith(b.err, fmt::format("sphdrp duct: --config: {}:", (dir / "run.toml").string()))) << b.err;
  EXPECT_NE(b.err.find(fmt::format("key 'kernel': '{}' has SHA-256 ", (dir / "kernel.json").string())),
            std::string::npos)
      << b.err;
  EXPECT_TRUE(Contains(b.err, digest)) << b.err;
  EXPECT_FALSE(fs::exists(bad));
  // A kernel given over the record's is not held to the record's digest.
  const fs::path own = tmp.path / "own";
  const CliRun o =
      record_duct(elsewhere, fmt::format("--config '{}' --kernel cubic --q 1.02 --dt 4.4e-5 --out '{}' --quiet",
                                         (dir / "run.toml").string(), own.string()));
  EXPECT_EQ(o.status, 0) << o.err;
  // A digest with a built-in kernel, or not a digest at all: refused on --kernel-sha256.
  const CliRun n =
      record_duct(elsewhere, fmt::format("{} --kernel-sha256 {} --out '{}'", record_small, digest, bad.string()));
  EXPECT_EQ(n.status, 2);
  EXPECT_TRUE(StartsWith(n.err, "sphdrp duct: --kernel-sha256: applies to a kernel file")) << n.err;
  const CliRun x = record_duct(elsewhere, fmt::format("{} --kernel-sha256 abc --out '{}'", record_small, bad.string()));
  EXPECT_EQ(x.status, 2);
  EXPECT_TRUE(StartsWith(x.err, "sphdrp duct: --kernel-sha256: 'abc' must be 64 hexadecimal digits")) << x.err;
  EXPECT_FALSE(fs::exists(bad));
}
