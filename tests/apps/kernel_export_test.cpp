// `sphdrp kernels conventions|convert|export` (api/kernel_export.hpp): the C header of a built-in
// and of a designed kernel, compiled with the system C compiler, evaluates as `sphdrp kernels
// eval` (1e-12, absolute near zeros) in every dimension they are defined in, zero outside the
// support; conversions between the codes' smoothing lengths round-trip; the csv export is the
// eval table; bad input is refused with one line naming the option, exit 2, no file (numbers out
// of range: the hostile battery, hostile_test.cpp, which lists these commands).
// The Python export against `sphdrp kernels eval` and a PySPH interface spec:
// tests/python/test_kernel_export.py.

#include "sphdrp/api/kernel_export.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/temp_files.hpp"
#include "sphdrp/common/errors.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sphdrp::test::CliRun;
using sphdrp::test::run_cli;
using sphdrp::test::slurp;
using sphdrp::test::TempDir;

std::string shell_arg(const std::string& a) {
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string data_kernel(const std::string& name) {
  return std::string(SPHDRP_SOURCE_DIR) + "/data/kernels/" + name + ".json";
}

/// (w, dwdq) of `sphdrp kernels eval` at the q values.
std::vector<std::pair<double, double>> eval_cli(const std::string& kernel, int dim, const std::vector<double>& qs) {
  std::string at;
  for (double q : qs) at += (at.empty() ? "" : ",") + fmt::format("{}", q);
  const CliRun r =
      run_cli(fmt::format("kernels eval --kernel {} --dim {} --at {} --format json", shell_arg(kernel), dim, at));
  std::vector<std::pair<double, double>> out;
  if (r.status != 0) {
    ADD_FAILURE() << "kernels eval failed: " << r.err;
    return out;
  }
  const json doc = json::parse(r.out);
  for (const auto& s : doc.at("samples")) out.emplace_back(s.at("w").get<double>(), s.at("dwdq").get<double>());
  return out;
}

/// |a - b| <= 1e-12 max(|b|, scale): relative, absolute near zeros (scale: the column's largest magnitude).
bool agrees(double a, double b, double scale) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(b), scale); }

struct Exported {
  std::string kernel, prefix;
  std::vector<int> dims;
};

TEST(KernelExportC, CompiledHeaderEvaluatesAsKernelsEval) {
  if (std::system("command -v cc > /dev/null 2>&1") != 0) GTEST_SKIP() << "no system C compiler (cc)";
  TempDir dir("sphdrp_export_c");
  // A built-in kernel with a different 1D form, one with exp, and designed kernels (1D, 2D, 3D).
  const std::vector<Exported> kernels = {
      {"wendland_c4", "sphdrp_wendland_c4", {1, 2, 3}},
      {"gaussian", "g", {1, 2, 3}},
      {data_kernel("drp_square_abs"), "sphdrp_drp_square_abs", {2}},
      {data_kernel("drp_line_phase"), "sphdrp_drp_line_phase", {1}},
      {data_kernel("drp_cubic_abs"), "sphdrp_drp_cubic_abs", {3}},
  };
  std::string driver = "#include <stdio.h>\n";
  for (std::size_t i = 0; i < kernels.size(); ++i) {
    const fs::path h = dir.path / fmt::format("k{}.h", i);
    const std::string name = kernels[i].prefix == "g" ? " --name g" : "";
    const CliRun r = run_cli(fmt::format("kernels export --kernel {} --format c --out {}{}",
                                         shell_arg(kernels[i].kernel), shell_arg(h.string()), name));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, "");
    driver += fmt::format("#include \"k{}.h\"\n", i);
  }
  // The q values: interior points, the knots' neighbourhood, the support radius and beyond.
  driver += "int main(void) {\n  int d, i;\n";
  for (const Exported& k : kernels) {
    const std::string P = [&] {
      std::string s;
      for (char c : k.prefix) s += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      return s;
    }();
    driver += fmt::format(
        "  for (d = 1; d <= 3; ++d) {{\n"
        "    if (!{0}_supports_dim(d)) continue;\n"
        "    for (i = 0; i <= 64; ++i) {{\n"
        "      const double q = {1}_SUPPORT_FACTOR * i / 56.0;\n"
        "      printf(\"{0} %d %.17g %.17g %.17g %.17g\\n\", d, q, {0}_W(q, 1.0, d), {0}_dWdr(q, 1.0, d), "
        "{0}_W(-q * 0.37, 0.37, d) * 0.37 * 0.37 * 0.37 / (d == 1 ? 0.37 * 0.37 : d == 2 ? 0.37 : 1.0));\n"
        "    }}\n"
        "  }}\n",
        k.prefix, P);
  }
  driver += "  return 0;\n}\n";
  { std::ofstream(dir.path / "driver.c") << driver; }
  const CliRun cc = sphdrp::test::run_shell(
      fmt::format("cd {} && cc -std=c99 -Wall -Wextra -Wpedantic -Werror -O2 -o driver driver.c -lm && ./driver",
                  shell_arg(dir.path.string())));
  ASSERT_EQ(cc.status, 0) << cc.err;
  // prefix -> dim -> rows (q, W, dWdr, W at h = 0.37 scaled to h = 1)
  std::map<std::string, std::map<int, std::vector<std::array<double, 4>>>> rows;
  std::istringstream in(cc.out);
  for (std::string prefix; in >> prefix;) {
    int d = 0;
    std::array<double, 4> v{};
    in >> d >> v[0] >> v[1] >> v[2] >> v[3];
    rows[prefix][d].push_back(v);
  }
  for (const Exported& k : kernels) {
    ASSERT_EQ(rows[k.prefix].size(), k.dims.size()) << k.kernel;
    for (int d : k.dims) {
      const auto& r = rows[k.prefix][d];
      ASSERT_EQ(r.size(), 65u);
      std::vector<double> qs;
      for (const auto& v : r) qs.push_back(v[0]);
      const auto ref = eval_cli(k.kernel, d, qs);
      ASSERT_EQ(ref.size(), qs.size()) << k.kernel;
      double wmax = 0.0, dmax = 0.0;
      for (const auto& [w, dw] : ref) wmax = std::max(wmax, std::abs(w)), dmax = std::max(dmax, std::abs(dw));
      int outside = 0;
      for (std::size_t i = 0; i < r.size(); ++i) {
        EXPECT_TRUE(agrees(r[i][1], ref[i].first, wmax))
            << k.kernel << " " << d << "D q " << qs[i] << ": " << r[i][1] << " vs " << ref[i].first;
        EXPECT_TRUE(agrees(r[i][2], ref[i].second, dmax)) << k.kernel << " " << d << "D q " << qs[i];
        // W(r, h) = W(r/h, 1) / h^d, with |r| (the header takes a signed r).
        EXPECT_TRUE(agrees(r[i][3], ref[i].first, wmax)) << k.kernel << " " << d << "D h 0.37, q " << qs[i];
        if (i >= 56) {  // q >= the support radius
          EXPECT_EQ(r[i][1], 0.0) << k.kernel;
          EXPECT_EQ(r[i][2], 0.0) << k.kernel;
          ++outside;
        }
      }
      EXPECT_EQ(outside, 9);
    }
  }
}

/// An export request (named members set, the others at their defaults).
sphdrp::api::KernelExportRequest export_request(const std::string& kernel, const std::string& format,
                                                const std::string& name = "") {
  sphdrp::api::KernelExportRequest r;
  r.kernel = kernel;
  r.format = format;
  r.name = name;
  return r;
}

/// q from one convention's value: member `field` of the request set to `value`.
double q_from(const std::string& kernel, int dim, std::optional<double> sphdrp::api::KernelConvertRequest::*field,
              double value) {
  sphdrp::api::KernelConvertRequest r;
  r.kernel = kernel;
  r.dim = dim;
  r.*field = value;
  return sphdrp::api::kernel_convert(r).q;
}

TEST(KernelExportC, HeaderHoldsTheSplineCoefficientsWith17Digits) {
  const sphdrp::api::KernelExport e =
      sphdrp::api::kernel_export(export_request(data_kernel("drp_square_abs"), "c"), "test");
  EXPECT_EQ(e.name, "sphdrp_drp_square_abs");
  EXPECT_NE(e.text.find("#ifndef SPHDRP_DRP_SQUARE_ABS_H"), std::string::npos);
  EXPECT_NE(e.text.find("0.32258064516129031"), std::string::npos);  // the first inner knot, 1/3.1, 17 digits
  EXPECT_EQ(e.text.find("exp("), std::string::npos);
}

TEST(KernelExportCsv, IsTheEvalTableOnTheSupport) {
  const CliRun r = run_cli("kernels export --kernel quintic --format csv --dim 3 --n 7");
  ASSERT_EQ(r.status, 0) << r.err;
  const CliRun e = run_cli("kernels eval --kernel quintic --dim 3 --at 0,0.5,1,1.5,2,2.5,3");
  ASSERT_EQ(e.status, 0) << e.err;
  auto table = [](const std::string& text) {
    std::string rows;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && line[0] != '#') rows += line + "\n";
    return rows;
  };
  EXPECT_EQ(table(r.out), table(e.out));
  EXPECT_NE(table(r.out).find("q,w,dwdq\n0,"), std::string::npos);
}

// ---- conversions ----------------------------------------------------------------------------

TEST(KernelConvert, EachConventionRoundTrips) {
  namespace api = sphdrp::api;
  for (const std::string& kernel : {std::string("cubic"), std::string("quintic"), std::string("wendland_c2"),
                                    std::string("gaussian"), data_kernel("drp_square_abs")}) {
    for (int dim : {1, 2, 3}) {
      if (kernel.find("drp_square") != std::string::npos && dim != 2) continue;
      for (double q : {0.6, 1.02, 1.3, 2.7}) {
        api::KernelConvertRequest req;
        req.kernel = kernel;
        req.dim = dim;
        req.q = q;
        const api::KernelConversion c = api::kernel_convert(req);
        EXPECT_EQ(c.q, q);
        EXPECT_EQ(c.pysph_hdx, q);
        EXPECT_EQ(c.dualsphysics_hdp, q);
        EXPECT_DOUBLE_EQ(c.support_radius_dx, c.kappa * q);
        EXPECT_DOUBLE_EQ(c.splishsplash_support_radius_particle_radii, 2.0 * c.kappa * q);
        using R = api::KernelConvertRequest;
        EXPECT_EQ(q_from(kernel, dim, &R::hdx, c.pysph_hdx), q);
        EXPECT_EQ(q_from(kernel, dim, &R::hdp, c.dualsphysics_hdp), q);
        EXPECT_NEAR(q_from(kernel, dim, &R::support_radius, c.splishsplash_support_radius_dx), q, 1e-15 * q);
        if (dim == 1) {
          EXPECT_FALSE(c.dualsphysics_coefh.has_value());
        } else {
          ASSERT_TRUE(c.dualsphysics_coefh.has_value());
          EXPECT_NEAR(*c.dualsphysics_coefh, q / std::sqrt(double(dim)), 1e-16 * q);
          EXPECT_NEAR(q_from(kernel, dim, &R::coefh, *c.dualsphysics_coefh), q, 2e-16 * q);
        }
      }
    }
  }
}

TEST(KernelConvert, CommandLineGivesEveryConvention) {
  const CliRun r = run_cli("kernels convert --kernel wendland_c2 --coefh 0.92 --dim 3 --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["given"], "coefh");
  EXPECT_DOUBLE_EQ(j["q"].get<double>(), 0.92 * std::sqrt(3.0));
  EXPECT_EQ(j["pysph_class"], "WendlandQuintic");
  EXPECT_EQ(j["dualsphysics_kernel"], "Wendland (Kernel=2)");
  EXPECT_EQ(j["splishsplash_kernel"], "WendlandQuinticC2Kernel");
  EXPECT_DOUBLE_EQ(j["splishsplash_support_radius_dx"].get<double>(), 2.0 * 0.92 * std::sqrt(3.0));
  EXPECT_EQ(j["splishsplash_default_q"].get<double>(), 1.0);
  // A kernel file: its design q by default, and no built-in counterpart anywhere.
  const CliRun f = run_cli("kernels convert --format json --kernel " + shell_arg(data_kernel("drp_square_abs")));
  ASSERT_EQ(f.status, 0) << f.err;
  const json k = json::parse(f.out);
  EXPECT_EQ(k["given"], "design q");
  EXPECT_EQ(k["q"].get<double>(), 1.55);
  EXPECT_EQ(k["pysph_class"], "none (sphdrp kernels export --format pysph)");
  // Conventions: one row per built-in kernel.
  const CliRun c = run_cli("kernels conventions --format json");
  ASSERT_EQ(c.status, 0) << c.err;
  const json t = json::parse(c.out);
  ASSERT_EQ(t["kernels"].size(), 7u);
  EXPECT_EQ(t["kernels"][2]["kernel"], "wendland_c2");
  EXPECT_EQ(t["kernels"][2]["pysph_2d_3d"], "WendlandQuintic");
  EXPECT_NE(t["h_dualsphysics"].get<std::string>().find("coefh sqrt(d) dp"), std::string::npos);
}

// ---- refused ------------------------------------------------------------------------------

TEST(KernelExportRefuses, BadInputByNameWithNoOutput) {
  TempDir dir("sphdrp_export_bad");
  const std::string out = shell_arg((dir.path / "k.py").string());
  const std::string kfile = dir.path.string() + "/mine.json";
  fs::copy_file(data_kernel("drp_square_abs"), kfile);
  fs::create_directory(dir.path / "sub");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"kernels export --kernel cubic --format fortran --out " + out, "--format"},
      {"kernels export --kernel cubic --out " + out, "--format"},
      {"kernels export --format pysph --out " + out, "--kernel"},
      {"kernels export --kernel nosuch --format pysph --out " + out, "--kernel"},
      {"kernels export --kernel cubic --format pysph --out " + shell_arg((dir.path / "sub").string()), "--out"},
      {"kernels export --kernel cubic --format pysph --out " + shell_arg((dir.path / "no/k.py").string()), "--out"},
      {"kernels export --kernel " + shell_arg(kfile) + " --format c --out " + shell_arg(kfile), "--out"},
      {"kernels export --kernel cubic --format pysph --name class --out " + out, "--name"},
      {"kernels export --kernel cubic --format c --name 1abc --out " + out, "--name"},
      {"kernels export --kernel cubic --format c --name 'a-b' --out " + out, "--name"},
      {"kernels export --kernel cubic --format c --name 'a*/b' --out " + out, "--name"},
      {"kernels export --kernel cubic --format c --name " + std::string(65, 'x') + " --out " + out, "--name"},
      {"kernels export --kernel cubic --format csv --name k --out " + out, "--name"},
      {"kernels export --kernel cubic --format pysph --dim 2 --out " + out, "--dim"},
      {"kernels export --kernel cubic --format c --n 10 --out " + out, "--n"},
      {"kernels export --kernel " + shell_arg(data_kernel("drp_square_abs")) + " --format csv --dim 3 --out " + out,
       "--kernel"},
      {"kernels convert --kernel cubic", "--q"},
      {"kernels convert --kernel cubic --q 1.3 --hdx 1.3", "--q"},
      {"kernels convert --kernel cubic --coefh 0.9 --dim 1", "--coefh"},
      {"kernels convert --kernel " + shell_arg(data_kernel("drp_square_abs")) + " --dim 1", "--kernel"},
  };
  for (const auto& [args, option] : cases) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(": " + option), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir.path / "k.py")) << args;
  }
  EXPECT_EQ(slurp(kfile), slurp(data_kernel("drp_square_abs")));  // the input is untouched
  EXPECT_EQ(sphdrp::test::temporaries_in(dir.path), std::vector<std::string>{});
}

TEST(KernelExportRefuses, ANameFromTheKernelThatIsNoIdentifierAsksForName) {
  // A kernel file named like a C keyword after sanitising still exports under an explicit name.
  const sphdrp::api::KernelExport e = sphdrp::api::kernel_export(export_request("cubic", "pysph", "MyCubic"), "test");
  EXPECT_NE(e.text.find("class MyCubic(object):"), std::string::npos);
  EXPECT_THROW((void)sphdrp::api::kernel_export(export_request("cubic", "pysph", "None"), "test"),
               sphdrp::invalid_input);
}

}  // namespace
