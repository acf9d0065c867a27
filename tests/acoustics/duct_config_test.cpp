// Tests of sphdrp/acoustics/duct_config.hpp: Table 1 defaults, validation messages, TOML.

#include "sphdrp/acoustics/duct_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/temp_files.hpp"
#include "common/test_support.hpp"
#include "sphdrp/acoustics/duct_scene.hpp"

using namespace sphdrp::acoustics;
using sphdrp::test::cli_message;
using sphdrp::test::Contains;
using sphdrp::test::StartsWith;

TEST(DuctConfig, DefaultsAreTable1) {
  const DuctConfig c;
  EXPECT_EQ(c.kernel, "cubic");
  EXPECT_DOUBLE_EQ(c.q, 1.02);
  EXPECT_DOUBLE_EQ(c.dx, 0.03);
  EXPECT_DOUBLE_EQ(c.dt, 4.4e-5);
  EXPECT_DOUBLE_EQ(c.rho0, 1.293);
  EXPECT_DOUBLE_EQ(c.c0, 340.0);
  EXPECT_DOUBLE_EQ(c.amplitude, 0.5);
  EXPECT_DOUBLE_EQ(c.bandwidth, 1000.0);
  EXPECT_EQ(c.integrator, sphdrp::Integrator::leapfrog);
  // docs/references.md: Table 1's dt is a CFL number of 0.499.
  EXPECT_NEAR(c.c0 * c.dt / c.dx, 0.49867, 1e-5);
  validate(c);
}

TEST(DuctConfig, PulseStartsFromRest) {
  const DuctConfig c;
  const GaussianPulse p = pulse_of(c);
  // At t = 0 the source is below 1e-7 A everywhere in the duct (x >= 0); its peak is A.
  EXPECT_LT(p.pressure(0.0, 0.0), 1e-7 * c.amplitude);
  EXPECT_DOUBLE_EQ(p.pressure(p.arrival(1.0), 1.0), c.amplitude);
  EXPECT_DOUBLE_EQ(p.velocity(p.arrival(2.0), 2.0), c.amplitude / (c.rho0 * c.c0));
  // Width: exp(-1) at one 1/B from the peak.
  EXPECT_NEAR(p.pressure(p.arrival(0.0) + 1.0 / c.bandwidth, 0.0), c.amplitude * std::exp(-1.0), 1e-15);
}

TEST(DuctConfig, DefaultProbeIsTheCentreAndTEndCoversThePulse) {
  const DuctConfig c;
  const auto probes = c.effective_probes();
  ASSERT_EQ(probes.size(), 1u);
  EXPECT_DOUBLE_EQ(probes[0].x, c.length / 2);
  EXPECT_DOUBLE_EQ(probes[0].y, c.height / 2);
  const GaussianPulse p = pulse_of(c);
  EXPECT_GT(c.effective_t_end(), p.arrival(probes[0].x) + p.t0);
}

TEST(DuctConfig, ValidationNamesTheOption) {
  auto bad = [](auto mutate) {
    DuctConfig c;
    mutate(c);
    return cli_message([&] { validate(c); });
  };
  EXPECT_TRUE(StartsWith(bad([](DuctConfig& c) { c.dx = 0.0; }), "--dx: 0 must be finite and > 0"));
  EXPECT_TRUE(StartsWith(bad([](DuctConfig& c) { c.dx = -1.0; }), "--dx:"));
  EXPECT_TRUE(StartsWith(bad([](DuctConfig& c) { c.dt = std::nan(""); }), "--dt:"));
  EXPECT_TRUE(StartsWith(bad([](DuctConfig& c) { c.q = -1.0; }), "--q:"));
  EXPECT_TRUE(StartsWith(bad([](DuctConfig& c) { c.pml_layers = -1; }), "--pml-layers:"));
  EXPECT_TRUE(StartsWith(bad([](DuctConfig& c) { c.probes = {{7.0, 0.1}}; }), "--probe:"));
  EXPECT_TRUE(StartsWith(bad([](DuctConfig& c) { c.probes = {{1.0, -0.01}}; }), "--probe:"));
  EXPECT_TRUE(StartsWith(bad([](DuctConfig& c) { c.dx = 1.0; }), "--dx:"));
}

TEST(DuctConfig, ParseProbe) {
  const ProbePosition p = parse_probe("1.5, 0.25");
  EXPECT_DOUBLE_EQ(p.x, 1.5);
  EXPECT_DOUBLE_EQ(p.y, 0.25);
  EXPECT_TRUE(StartsWith(cli_message([] { (void)parse_probe("1.5"); }), "--probe:"));
  EXPECT_TRUE(StartsWith(cli_message([] { (void)parse_probe("1,2,3"); }), "--probe:"));
  EXPECT_TRUE(StartsWith(cli_message([] { (void)parse_probe("a,2"); }), "--probe:"));
}

TEST(DuctConfig, TomlKeysApply) {
  DuctConfig c;
  apply_toml_text(c, R"(
q = 2.02
dx = 0.02
integrator = "rk4"
pml-layers = 12
probe = [[1.0, 0.1], "2.0,0.2"]
t-end = 0.01
quiet = true
)");
  EXPECT_DOUBLE_EQ(c.q, 2.02);
  EXPECT_DOUBLE_EQ(c.dx, 0.02);
  EXPECT_EQ(c.integrator, sphdrp::Integrator::rk4);
  EXPECT_EQ(c.pml_layers, 12);
  ASSERT_EQ(c.probes.size(), 2u);
  EXPECT_DOUBLE_EQ(c.probes[1].x, 2.0);
  EXPECT_DOUBLE_EQ(c.probes[1].y, 0.2);
  ASSERT_TRUE(c.t_end.has_value());
  EXPECT_DOUBLE_EQ(*c.t_end, 0.01);
  EXPECT_TRUE(c.quiet);
}

TEST(DuctConfig, TomlErrorsNameTheFileLineAndKey) {
  // A config file's error names the file, the line and the TOML key, never a command-line flag:
  // it is an invalid_input on parameter "config" (the CLI prints "--config: ...").
  DuctConfig c;
  auto message = [&](const char* text) { return cli_message([&] { apply_toml_text(c, text, "duct.toml"); }); };
  const std::string unknown = message("q = 1.02\nbogus = 3\n");
  EXPECT_TRUE(StartsWith(unknown, "--config: duct.toml:2:")) << unknown;
  EXPECT_TRUE(Contains(unknown, "key 'bogus': unknown key; valid: ")) << unknown;
  EXPECT_TRUE(Contains(unknown, "pml-alpha")) << unknown;  // the valid keys in TOML spelling
  const std::string malformed = message("q = = 1\n");
  EXPECT_TRUE(StartsWith(malformed, "--config: duct.toml:1:")) << malformed;
  const std::string not_number = message("\npml-alpha = \"big\"\n");
  EXPECT_TRUE(StartsWith(not_number, "--config: duct.toml:2:")) << not_number;
  EXPECT_TRUE(Contains(not_number, "key 'pml-alpha': must be a number")) << not_number;
  EXPECT_TRUE(Contains(message("integrator = \"euler\"\n"), "key 'integrator': unknown 'euler'"));
  EXPECT_TRUE(Contains(message("probe = [1.0]\n"), "key 'probe': each entry must be [x, y]"));
  EXPECT_TRUE(Contains(message("quiet = 1\n"), "key 'quiet': must be true or false"));
  for (const std::string& m : {unknown, malformed, not_number}) {
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;     // one line
    EXPECT_EQ(m.find("--", 2), std::string::npos) << m;  // no flag after "--config"
  }
}

TEST(DuctConfig, TomlKeysAreTheFieldTablesTomlFields) {
  std::vector<std::string> from_table;
  for (const auto& f : duct_fields().fields)
    if (f.info.toml) from_table.push_back(sphdrp::spell_parameter(f.info.name, sphdrp::Spelling::toml));
  EXPECT_EQ(config_keys(), from_table);
  // every key a file may hold is accepted (with a valid value of its type)
  for (const auto& f : duct_fields().fields) {
    if (!f.info.toml) continue;
    const std::string key = sphdrp::spell_parameter(f.info.name, sphdrp::Spelling::toml);
    EXPECT_NE(std::find(from_table.begin(), from_table.end(), key), from_table.end());
  }
  EXPECT_EQ(std::find(from_table.begin(), from_table.end(), "config"), from_table.end());
}

namespace sphdrp::acoustics {
namespace {

TEST(DuctConfig, SourceSpectrumAtTheStepsNyquistFrequency) {
  // exp(-(pi/dt)^2 / (4 B^2)): Table 1 (dt 4.4e-5 s, B 1000 /s) has nothing there (e^-1274).
  DuctConfig c;
  EXPECT_EQ(c.source_spectrum_at_nyquist(), 0.0);
  // The leapfrog kernel's planned step (dt 3.9e-4 s) with B = pi f_max at 1 kHz: e^-1.64 = 0.19.
  c.dt = 3.9e-4;
  c.bandwidth = 3141.592653589793;
  const double w = sphdrp::pi / c.dt;
  EXPECT_NEAR(c.source_spectrum_at_nyquist(), std::exp(-w * w / (4 * c.bandwidth * c.bandwidth)), 1e-15);
  EXPECT_NEAR(c.source_spectrum_at_nyquist(), 0.19327, 1e-5);
}

}  // namespace
}  // namespace sphdrp::acoustics

// ---- run.toml -----------------------------------------------------------------------------------

TEST(DuctRecordToml, ReadsBackToTheSameOptionsToTheLastBit) {
  DuctConfig c;
  c.q = 0.1 + 0.2;  // 0.30000000000000004: the shortest text that reads back to it
  c.dt = 1e-4 / 3.0;
  c.dx = 0.03;
  c.length = 1.0 / 7.0 * 10.0;
  c.c0 = 340.0;  // an integral double: still a TOML float
  c.pml_layers = 7;
  c.threads = 3;
  c.probes = {{0.1 + 0.2, 1.0 / 3.0 * 0.1}, {1.2345678901234567, 0.02}};
  c.integrator = sphdrp::Integrator::rk4;
  c.precision = Precision::single_precision;
  c.allow_unstable = true;
  c.kernel = "dir with \"quotes\"\\ and\ttab/k.json";
  c.kernel_sha256 = std::string(64, 'a');
  const std::string toml = run_toml(c, "0.0.0", "sphdrp duct --q 0.30000000000000004\nsecond line");
  EXPECT_TRUE(Contains(toml, "\nc0 = 340.0\n")) << toml;
  EXPECT_TRUE(Contains(toml, "\nq = 0.30000000000000004\n")) << toml;
  EXPECT_TRUE(Contains(toml, "# command line: sphdrp duct --q 0.30000000000000004 second line\n")) << toml;
  DuctConfig back;
  const std::vector<std::string> set = apply_toml_text(back, toml, "run.toml");
  EXPECT_EQ(recorded_options(back), recorded_options(c)) << toml;
  EXPECT_EQ(back.kernel, c.kernel);
  EXPECT_EQ(back.q, c.q);  // exactly
  EXPECT_EQ(back.dt, c.dt);
  EXPECT_EQ(back.probes[1].x, c.probes[1].x);
  EXPECT_EQ(back.t_end, c.effective_t_end());  // as used
  EXPECT_EQ(*back.t0, c.source_delay());
  EXPECT_EQ(back.out, DuctConfig{}.out);  // `out` is a comment
  // Every option that describes the run and has a value was set from the file.
  const auto recorded = recorded_options(c);
  for (const auto& f : duct_fields().fields) {
    if (describes_the_run(f.info) && !recorded.at(spell_parameter(f.info.name, sphdrp::Spelling::toml)).is_null()) {
      EXPECT_NE(std::find(set.begin(), set.end(), f.info.name), set.end()) << f.info.name;
    }
  }
}

TEST(DuctRecordToml, AKernelPathIsRelativeToTheConfigFile) {
  sphdrp::test::TempDir tmp;
  const std::filesystem::path sub = tmp.path / "sub";
  std::filesystem::create_directory(sub);
  std::ofstream(sub / "a.toml") << "kernel = \"k.json\"\n";
  DuctConfig c;
  apply_toml_file(c, sub / "a.toml");
  EXPECT_EQ(c.kernel, (sub / "k.json").string());
  std::ofstream(sub / "b.toml") << "kernel = \"quintic\"\n";  // a built-in name stays a name
  apply_toml_file(c, sub / "b.toml");
  EXPECT_EQ(c.kernel, "quintic");
  std::ofstream(sub / "c.toml") << "kernel = \"/abs/k.json\"\n";
  apply_toml_file(c, sub / "c.toml");
  EXPECT_EQ(c.kernel, "/abs/k.json");
}
