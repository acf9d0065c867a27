// Tests of the `sphdrp` command line (docs/conventions.md, "Command-line contract"): the binary is run as a
// subprocess; its numbers are compared with sphdrp::core computed in this process and with
// the independent values of docs/references.md; bad input must exit 2 with one stderr line that
// names the option, and leave no file at --out.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/temp_files.hpp"
#include "common/test_support.hpp"
#include "sphdrp/sphdrp.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using sphdrp::test::CliRun;
using sphdrp::test::Contains;
using sphdrp::test::IsNear;
using sphdrp::test::slurp;
using sphdrp::test::StartsWith;
using sphdrp::test::TempDir;

namespace {

CliRun run(const std::string& args) { return sphdrp::test::run_cli(args); }

json run_json(const std::string& args) {
  const CliRun r = run(args + " --format json");
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  return json::parse(r.out);
}

struct Csv {
  std::vector<std::string> comments;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted) {
      cells.push_back(cell);
      cell.clear();
    } else
      cell += c;
  }
  cells.push_back(cell);
  return cells;
}

Csv parse_csv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# ", 0) == 0) {
      csv.comments.push_back(line);
      continue;
    }
    if (csv.header.empty())
      csv.header = split(line);
    else
      csv.rows.push_back(split(line));
  }
  return csv;
}

Csv run_csv(const std::string& args) {
  const CliRun r = run(args + " --format csv");
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  return parse_csv(r.out);
}

double num(const std::string& s) { return std::stod(s); }

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

sphdrp::DeviatingPoint library_kstar(const char* kernel, double q, sphdrp::LatticeKind lattice) {
  const sphdrp::Lattice l(lattice);
  return sphdrp::deviating_point(sphdrp::sph_gradient(sphdrp::builtin_kernel(kernel), q, l), {1.0, 0.0, 0.0},
                                 sphdrp::SymbolForm::directional, sphdrp::DeviationSettings{});
}

}  // namespace

// ---- kernels ------------------------------------------------------------------------------

TEST(CliKernels, ListNamesSupportAndNormalisation) {
  const json j = run_json("kernels");
  ASSERT_TRUE(j.contains("metadata"));
  const auto names = sphdrp::builtin_kernel_names();
  ASSERT_EQ(j["kernels"].size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const json& k = j["kernels"][i];
    EXPECT_EQ(k["name"], names[i]);
    EXPECT_EQ(k["support_factor"].get<double>(), sphdrp::builtin_kernel(names[i]).support_factor());
  }
  // docs/references.md: cubic spline sigma = 2/3, 10/(7 pi), 1/pi; quintic kappa = 3.
  EXPECT_TRUE(IsNear(j["kernels"][0]["sigma_1d_value"].get<double>(), 2.0 / 3.0, 1e-15));
  EXPECT_TRUE(IsNear(j["kernels"][0]["sigma_2d_value"].get<double>(), 10.0 / (7.0 * std::numbers::pi), 1e-15));
  EXPECT_TRUE(IsNear(j["kernels"][0]["sigma_3d_value"].get<double>(), 1.0 / std::numbers::pi, 1e-15));
  EXPECT_EQ(j["kernels"][1]["support_factor"].get<double>(), 3.0);
  // `kernels list` is the same listing.
  const json l = run_json("kernels list");
  EXPECT_EQ(l["kernels"], j["kernels"]);
  const Csv c = run_csv("kernels");
  ASSERT_GE(c.header.size(), 2u);
  EXPECT_EQ(c.header[0], "name");
  EXPECT_EQ(c.header[1], "support_factor");
  EXPECT_EQ(c.rows.size(), names.size());
}

TEST(CliKernels, EvalMatchesTheCubicSplineFormula) {
  const Csv c = run_csv("kernels eval --kernel cubic --dim 1 --at 0,0.5,1,1.5,2.5");
  ASSERT_EQ(c.header, (std::vector<std::string>{"q", "w", "dwdq"}));
  ASSERT_EQ(c.rows.size(), 5u);
  // Monaghan's M4 with sigma_1 = 2/3 (docs/references.md), h = 1.
  auto w = [](double q) {
    return 2.0 / 3.0 * (q < 1 ? 1 - 1.5 * q * q + 0.75 * q * q * q : q < 2 ? std::pow(2 - q, 3) / 4 : 0.0);
  };
  auto dw = [](double q) {
    return 2.0 / 3.0 * (q < 1 ? -3 * q + 2.25 * q * q : q < 2 ? -0.75 * (2 - q) * (2 - q) : 0.0);
  };
  for (const auto& row : c.rows) {
    const double q = num(row[0]);
    EXPECT_TRUE(IsNear(num(row[1]), w(q), 1e-15)) << q;
    EXPECT_TRUE(IsNear(num(row[2]), dw(q), 1e-15)) << q;
  }
  // 2D: sigma = 10/(7 pi).
  const json j = run_json("kernels eval --kernel cubic --dim 2 --at 0");
  EXPECT_TRUE(IsNear(j["samples"][0]["w"].get<double>(), 10.0 / (7.0 * std::numbers::pi), 1e-15));
}

// ---- curve --------------------------------------------------------------------------------

TEST(CliCurve, CubicAtQ1OnTheLineIsTheSine) {
  // docs/references.md: at q = 1 on the line kbar dx = sin(k dx) exactly (the cd2 stencil).
  const Csv c = run_csv("curve --kernel cubic --q 1 --dim 1 --n 8");
  ASSERT_EQ(c.header, (std::vector<std::string>{"kdx", "kbar_dx", "abs_error", "phase_velocity", "group_velocity"}));
  ASSERT_EQ(c.rows.size(), 8u);
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    const double x = num(c.rows[i][0]);
    EXPECT_TRUE(IsNear(x, static_cast<double>(i + 1) * std::numbers::pi / 8, 1e-15));
    EXPECT_TRUE(IsNear(num(c.rows[i][1]), std::sin(x), 1e-14)) << x;
    EXPECT_TRUE(IsNear(num(c.rows[i][2]), std::sin(x) - x, 1e-14)) << x;
    EXPECT_TRUE(IsNear(num(c.rows[i][3]), std::sin(x) / x, 1e-14)) << x;
    EXPECT_TRUE(IsNear(num(c.rows[i][4]), std::cos(x), 1e-14)) << x;
  }
  EXPECT_FALSE(c.comments.empty());  // metadata lines
}

TEST(CliCurve, ExplicitKdxStencilAndKdxMax) {
  // cd4: kbar dx = 2 (2/3 sin x - 1/12 sin 2x) (docs/references.md).
  const json j = run_json("curve --stencil cd4 --dim 1 --kdx 0.1,1,3");
  ASSERT_EQ(j["points"].size(), 3u);
  for (const json& p : j["points"]) {
    const double x = p["kdx"].get<double>();
    EXPECT_TRUE(IsNear(p["kbar_dx"].get<double>(), 2 * (2.0 / 3 * std::sin(x) - std::sin(2 * x) / 12), 1e-14)) << x;
    EXPECT_TRUE(IsNear(p["group_velocity"].get<double>(), 2 * (2.0 / 3 * std::cos(x) - std::cos(2 * x) / 6), 1e-14));
  }
  EXPECT_EQ(j["stencil"], "cd4");
  const json g = run_json("curve --kernel cubic --q 1.02 --n 4 --kdx-max 1");
  ASSERT_EQ(g["points"].size(), 4u);
  EXPECT_EQ(g["points"][3]["kdx"].get<double>(), 1.0);
  // Against the library on the square lattice, exactly (doubles round-trip through "{}").
  const sphdrp::Lattice sq(sphdrp::LatticeKind::square);
  const sphdrp::ModifiedWavenumber mw(sphdrp::sph_gradient(sphdrp::builtin_kernel("cubic"), 1.02, sq), {1, 0, 0},
                                      sphdrp::SymbolForm::directional);
  for (const json& p : g["points"]) EXPECT_EQ(p["kbar_dx"].get<double>(), mw(p["kdx"].get<double>()));
  EXPECT_EQ(g["lattice"], "square");
  EXPECT_EQ(g["dim"], 2);
}

// ---- kstar --------------------------------------------------------------------------------

TEST(CliKstar, ReferenceValuesAndKeys) {
  const json sq = run_json("kstar --kernel cubic --q 1.02");
  for (const char* key :
       {"kstar_dx", "ppw", "criterion", "tol", "kernel", "q", "dim", "lattice", "theta_deg", "status", "note"})
    EXPECT_TRUE(sq.contains(key)) << key;
  // docs/references.md: 2D square along x 0.381, 1D line 0.315 (3 digits).
  EXPECT_TRUE(IsNear(sq["kstar_dx"].get<double>(), 0.381, 5e-4));
  EXPECT_EQ(sq["kstar_dx"].get<double>(), library_kstar("cubic", 1.02, sphdrp::LatticeKind::square).kstar_dx);
  EXPECT_TRUE(IsNear(sq["ppw"].get<double>(), 2 * std::numbers::pi / sq["kstar_dx"].get<double>(), 1e-12, 1e-14));
  EXPECT_EQ(sq["status"], "found");
  EXPECT_EQ(sq["criterion"], "abs");
  EXPECT_EQ(sq["tol"].get<double>(), 0.005);
  EXPECT_EQ(sq["lattice"], "square");
  const json ln = run_json("kstar --kernel cubic --q 1.02 --dim 1");
  EXPECT_TRUE(IsNear(ln["kstar_dx"].get<double>(), 0.315, 5e-4));
  EXPECT_EQ(ln["lattice"], "line");
  const json cd4 = run_json("kstar --stencil cd4 --lattice line");
  EXPECT_TRUE(IsNear(cd4["kstar_dx"].get<double>(), 0.692, 5e-4));
  EXPECT_TRUE(IsNear(cd4["ppw"].get<double>(), 9.1, 0.05));
  // CSV: one header, one row.
  const Csv c = run_csv("kstar --kernel cubic --q 1.02 --dim 1");
  ASSERT_EQ(c.rows.size(), 1u);
  ASSERT_EQ(c.header.size(), c.rows[0].size());
  for (std::size_t i = 0; i < c.header.size(); ++i)
    if (c.header[i] == "kstar_dx") {
      EXPECT_EQ(num(c.rows[0][i]), ln["kstar_dx"].get<double>());
    }
}

TEST(CliKstar, FailsAtOriginAndHoldsToLimit) {
  // Phase criterion at q = 0.55 on the line: kbar/k -> far from 1, the criterion fails at 0.
  const json f = run_json("kstar --kernel cubic --q 0.55 --dim 1 --criterion phase");
  EXPECT_EQ(f["status"], "fails_at_origin");
  EXPECT_EQ(f["kstar_dx"].get<double>(), 0.0);
  EXPECT_TRUE(f["ppw"].is_null());
  EXPECT_FALSE(f["note"].get<std::string>().empty());
  // cd4 holds |error| <= 0.005 up to 0.692, so up to --kdx-max 0.5 it holds to the limit.
  const json h = run_json("kstar --stencil cd4 --dim 1 --kdx-max 0.5");
  EXPECT_EQ(h["status"], "holds_to_limit");
  EXPECT_EQ(h["kstar_dx"].get<double>(), 0.5);
  EXPECT_FALSE(h["note"].get<std::string>().empty());
}

TEST(CliKstar, AllDirectionsReportsTheMinimisingTheta) {
  const json a = run_json("kstar --kernel cubic --q 1.02 --all-directions");
  const json x = run_json("kstar --kernel cubic --q 1.02");
  ASSERT_TRUE(a.contains("theta_deg"));
  EXPECT_LE(a["kstar_dx"].get<double>(), x["kstar_dx"].get<double>());
  const sphdrp::Lattice sq(sphdrp::LatticeKind::square);
  const auto m = sphdrp::deviating_point_all_directions(sphdrp::sph_gradient(sphdrp::builtin_kernel("cubic"), 1.02, sq),
                                                        sq, sphdrp::SymbolForm::directional, {});
  EXPECT_EQ(a["kstar_dx"].get<double>(), m.point.kstar_dx);
  EXPECT_EQ(a["theta_deg"].get<double>(), m.theta_deg);
  // Along the reported direction the ordinary kstar agrees.
  const json t = run_json(fmt::format("kstar --kernel cubic --q 1.02 --theta {}", m.theta_deg));
  EXPECT_TRUE(IsNear(t["kstar_dx"].get<double>(), a["kstar_dx"].get<double>(), 1e-12));
}

TEST(CliKstar, KernelFileDefaultsToItsDesignQAndLattice) {
  // The cubic spline written as a quintic Hermite spline (exact: a cubic matches w, w', w'' at
  // the knots 0, 1, 2, and the quintic with those six values is unique), with sigma_d of
  // docs/references.md. Selected by file, it must reproduce the built-in cubic at the design q.
  sphdrp::KernelFile f;
  f.name = "cubic_as_file";
  f.description = "the M4 cubic spline as a kernel file (test)";
  f.valid_dims = {1, 2, 3};
  f.support_factor = 2.0;
  f.design_q = 1.02;
  f.design_lattice = "square";
  f.design_radius = 2.0 * 1.02;
  f.knots.t = {0.0, 1.0, 2.0};
  f.knots.w = {1.0, 0.25, 0.0};
  f.knots.dw = {0.0, -0.75, 0.0};
  f.knots.d2w = {-3.0, 1.5, 0.0};
  f.sigma = {{1, 2.0 / 3.0}, {2, 10.0 / (7.0 * std::numbers::pi)}, {3, 1.0 / std::numbers::pi}};
  f.objective.kind = "tam-webb";
  f.provenance.command = "cli_test";
  f.provenance.tool = "sphdrp test";
  TempDir dir;
  const fs::path file = dir.path / "cubic_as_file.json";
  { std::ofstream(file) << sphdrp::to_json(f); }
  const json j = run_json(fmt::format("kstar --kernel '{}'", file.string()));
  EXPECT_EQ(j["q"].get<double>(), 1.02);
  EXPECT_EQ(j["lattice"], "square");
  EXPECT_TRUE(
      IsNear(j["kstar_dx"].get<double>(), library_kstar("cubic", 1.02, sphdrp::LatticeKind::square).kstar_dx, 1e-9));
  // An explicit --q and --dim override the design values.
  const json l = run_json(fmt::format("kstar --kernel '{}' --q 1 --dim 1", file.string()));
  EXPECT_TRUE(IsNear(l["kstar_dx"].get<double>(), 0.311, 5e-4));
  // A broken file: exit 2, one line naming the file.
  const fs::path bad = dir.path / "bad.json";
  { std::ofstream(bad) << "{\"format\": \"sphdrp-kernel\"}"; }
  const CliRun r = run(fmt::format("kstar --kernel '{}'", bad.string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_TRUE(Contains(r.err, "bad.json"));
}

// ---- sweep --------------------------------------------------------------------------------

TEST(CliSweep, ColumnsValuesNeighboursAndPeaks) {
  const Csv c = run_csv("sweep --kernel cubic --dim 1 --q-min 0.5 --q-max 2 --q-step 0.25");
  ASSERT_EQ(c.header, (std::vector<std::string>{"q", "kstar_dx", "ppw", "neighbours"}));
  // q = 0.5 has no neighbour inside 2h = 1 dx (skipped); 0.75 .. 2 remain.
  ASSERT_EQ(c.rows.size(), 6u);
  EXPECT_EQ(num(c.rows[0][0]), 0.75);
  bool skipped_reported = false;
  for (const auto& line : c.comments) skipped_reported = skipped_reported || line.find("skipped") != std::string::npos;
  EXPECT_TRUE(skipped_reported);
  for (const auto& row : c.rows) {
    const double q = num(row[0]);
    EXPECT_EQ(num(row[1]), library_kstar("cubic", q, sphdrp::LatticeKind::line).kstar_dx) << q;
    // Neighbours on the line: j != 0 with |j| < 2q.
    int expected = 0;
    for (int j = 1; j < 10; ++j) expected += 2 * (j < 2 * q);
    EXPECT_EQ(std::stoi(row[3]), expected) << q;
  }
  EXPECT_TRUE(IsNear(num(c.rows[1][1]), 0.311, 5e-4));  // q = 1: the cd2 value
  const json j = run_json("sweep --kernel cubic --dim 1 --q-min 0.9 --q-max 1.6 --q-step 0.01");
  ASSERT_TRUE(j.contains("peaks"));
  ASSERT_TRUE(j["points"].is_array());
  EXPECT_EQ(j["n_points"].get<std::size_t>(), j["points"].size());
  EXPECT_EQ(j["points"].size(), 71u);  // q = 0.90, 0.91, ..., 1.60
  ASSERT_FALSE(j["peaks"].empty());
  EXPECT_GT(j["peaks"][0]["q"].get<double>(), 1.0);
  EXPECT_LT(j["peaks"][0]["q"].get<double>(), 1.4);
}

// ---- output files -------------------------------------------------------------------------

TEST(CliOutput, OutFileEqualsStdoutAndLeavesNoTemporary) {
  TempDir dir;
  const fs::path file = dir.path / "k.json";
  const CliRun a = run(fmt::format("kstar --kernel cubic --q 1.02 --format json --out '{}'", file.string()));
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_TRUE(a.out.empty());
  const CliRun b = run("kstar --kernel cubic --q 1.02 --format json");
  // Same content apart from the command line in the metadata.
  json ja = json::parse(slurp(file)), jb = json::parse(b.out);
  ja.erase("metadata");
  jb.erase("metadata");
  EXPECT_EQ(ja, jb);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path)) ++entries;
  EXPECT_EQ(entries, 1);
}

// ---- bad input ----------------------------------------------------------------------------

struct BadInput {
  std::string args;
  std::string option;  ///< the message after "sphdrp <subcommand>: " starts with this
  std::string range;   ///< and contains this
};

TEST(CliErrors, ExitTwoWithOneLineNamingTheOptionAndNoFile) {
  const std::vector<BadInput> cases{
      {"kstar --kernel nope --q 1", "--kernel", "valid"},
      {"kstar --stencil nope", "--stencil", "valid"},
      {"kstar --q 1 --lattice tri", "--lattice", "valid"},
      {"kstar --q 0", "--q", "(0, 20]"},
      {"kstar --q -1", "--q", "(0, 20]"},
      {"kstar --q 21", "--q", "(0, 20]"},
      {"kstar --q nan", "--q", "finite"},
      {"kstar --q inf", "--q", "finite"},
      {"kstar --q 1 --tol 0", "--tol", "> 0"},
      {"kstar --q 1 --tol nan", "--tol", "finite"},
      {"kstar --q 1 --dim 4", "--dim", "1..3"},
      {"kstar --q 1 --dim 0", "--dim", "1..3"},
      {"kstar --q 1 --dim 1 --lattice square", "--lattice", "line"},
      {"kstar --q 1 --theta nan", "--theta", "finite"},
      {"kstar", "--q", "> 0"},
      {"curve --q 1 --kdx 4", "--kdx", "(0, pi]"},
      {"curve --q 1 --n 0", "--n", "1..10000000"},
      {"kstar --q 1 --criterion nope", "--criterion", "abs"},
      {"sweep --q-step 0", "--q-step", "> 0"},
      {"sweep --q-step nan", "--q-step", "finite"},
      {"sweep --q-min 0.5 --q-max 5 --q-step 1e-7", "--q-step", "1e7"},
      {"sweep --dim 3 --lattice square", "--lattice", "cubic"},
      {"kernels eval --kernel cubic --dim 5 --at 1", "--dim", "1..3"},
      {"kernels eval --kernel cubic --at nan", "--at", "finite"},
      {"kernels eval --kernel cubic", "--at", ">= 0"},
      {"kstar --q 1 --dim 1 --theta 30", "--theta", "0"},
      {"kstar --q 1 --elevation 10", "--elevation", "3D"},
      {"kstar --stencil cd4 --lattice hex", "--stencil", "square"},
      {"kstar --q 1 --form sideways", "--form", "directional"},
      {"kstar --q 1 --correction full", "--correction", "first-moment"},
      {"curve --q 1 --kdx-max 4", "--kdx-max", "(0, pi]"},
      {"sweep --q-min 2 --q-max 1 --q-step 0.1", "--q-max", "--q-min"},
      {"kstar --q 1 --format xml", "--format", "csv"},
  };
  TempDir dir;
  for (const BadInput& c : cases) {
    const fs::path file = dir.path / "result.csv";
    const CliRun r = run(c.args + fmt::format(" --out '{}'", file.string()));
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << c.args << ": " << r.err;
    const std::string sub = c.args.substr(0, c.args.find(" --"));
    const std::string prefix = "sphdrp " + (sub == c.args ? c.args : sub) + ": ";
    EXPECT_TRUE(StartsWith(r.err, prefix)) << c.args;
    if (r.err.rfind(prefix, 0) == 0) {
      EXPECT_TRUE(StartsWith(r.err.substr(prefix.size()), c.option)) << c.args;
    }
    EXPECT_TRUE(Contains(r.err, c.range)) << c.args;
    EXPECT_FALSE(fs::exists(file)) << c.args;
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path)) ++entries;
    EXPECT_EQ(entries, 0) << c.args << ": a file was left behind";
  }
}

TEST(CliErrors, KernelAndStencilAreExclusive) {
  const CliRun r = run("kstar --kernel cubic --stencil cd4");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_TRUE(Contains(r.err, "--stencil"));
  EXPECT_TRUE(Contains(r.err, "--kernel"));
}

TEST(CliHelp, EveryOptionIsExplained) {
  const CliRun r = run("kstar --help");
  EXPECT_EQ(r.status, 0);
  for (const char* opt : {"--kernel", "--q", "--dim", "--lattice", "--stencil", "--theta", "--form", "--correction",
                          "--criterion", "--tol", "--all-directions", "--format", "--out"})
    EXPECT_TRUE(Contains(r.out, opt)) << opt;
  const CliRun s = run("sweep --help");
  EXPECT_EQ(s.status, 0);
  for (const char* opt : {"--q-min", "--q-max", "--q-step"}) EXPECT_TRUE(Contains(s.out, opt)) << opt;
}

TEST(CliOutput, TextFormatHasAHeaderAndTheTable) {
  const CliRun r = run("curve --kernel cubic --q 1 --dim 1 --n 3 --format text");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(StartsWith(r.out, "sphdrp "));
  EXPECT_TRUE(Contains(r.out, "q = h/dx"));
  EXPECT_TRUE(Contains(r.out, "kbar_dx"));
  EXPECT_EQ(lines(r.out.substr(r.out.find("kdx  "))), 4);  // header + 3 rows
}

TEST(CliSweep, AllDirectionsAddsTheMinimisingTheta) {
  const json j = run_json("sweep --kernel cubic --dim 2 --q-min 1 --q-max 1.04 --q-step 0.02 --all-directions");
  ASSERT_EQ(j["points"].size(), 3u);
  const sphdrp::Lattice sq(sphdrp::LatticeKind::square);
  for (const json& p : j["points"]) {
    ASSERT_TRUE(p.contains("theta_deg"));
    const double q = p["q"].get<double>();
    const auto m = sphdrp::deviating_point_all_directions(sphdrp::sph_gradient(sphdrp::builtin_kernel("cubic"), q, sq),
                                                          sq, sphdrp::SymbolForm::directional, {});
    EXPECT_EQ(p["kstar_dx"].get<double>(), m.point.kstar_dx) << q;
  }
}

// ---- paper --------------------------------------------------------------------------------

TEST(CliPaper, WritesEveryFileWithThePapersNumbers) {
  TempDir dir;
  const fs::path out = dir.path / "paper";
  const CliRun r = run(fmt::format("paper --out '{}'", out.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"fig2_curve.csv", "fig3_curves.csv", "fig4_sweep_line.csv", "fig4_sweep_square.csv",
                        "fig4_peaks.json", "paper_values.json", "report.md"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
  EXPECT_EQ(entries, 7);  // the temporary directory is gone
  const json v = json::parse(slurp(out / "paper_values.json"));
  EXPECT_EQ(v["paper"]["kstar_dx"].get<double>(), 0.372);
  // The default setting (cubic, square, along x, abs 0.005) is among the rows, with the library value.
  bool found = false;
  for (const json& s : v["settings"]) {
    if (s["kernel"] == "cubic" && s["lattice"] == "square" && !s["all_directions"].get<bool>() &&
        s["form"] == "directional" && s["criterion"] == "abs" && s["correction"] == "none") {
      found = true;
      EXPECT_EQ(s["kstar_dx"].get<double>(), library_kstar("cubic", 1.02, sphdrp::LatticeKind::square).kstar_dx);
    }
  }
  EXPECT_TRUE(found);
  // The tolerance that reproduces 0.372 does.
  EXPECT_TRUE(IsNear(v["abs_tol_for_paper_value"]["kstar_dx_with_this_tol"].get<double>(), 0.372, 1e-6));
  // Figure 4 on the line: q = 1 gives the cd2 value, not 0.
  EXPECT_TRUE(IsNear(v["figure4"]["claims"]["q1_line"]["kstar_dx"].get<double>(), 0.311, 5e-4));
  const Csv sweep = parse_csv(slurp(out / "fig4_sweep_square.csv"));
  EXPECT_EQ(sweep.header, (std::vector<std::string>{"q", "kstar_dx", "ppw", "neighbours"}));
  EXPECT_EQ(sweep.rows.size(), 4500u);  // q = 0.501 .. 5 step 0.001 (q = 0.5 skipped)
  // A second run into a path that is a file fails with status 2 and leaves the file alone.
  const fs::path file = dir.path / "plain";
  { std::ofstream(file) << "keep"; }
  const CliRun bad = run(fmt::format("paper --out '{}'", file.string()));
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(lines(bad.err), 1);
  EXPECT_TRUE(StartsWith(bad.err, "sphdrp paper: --out"));
  EXPECT_EQ(slurp(file), "keep");
  const std::string report = slurp(out / "report.md");
  EXPECT_TRUE(Contains(report, "0.372"));
  EXPECT_TRUE(Contains(report, "sphdrp kstar"));
}
