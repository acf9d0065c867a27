// Tests of sphdrp/kernels/kernel_file.hpp: an exact JSON round trip, loading through
// resolve_kernel (--q defaults to the design q), and one-line rejections of corrupt files
// (missing field, NaN, not normalised, wrong support, unknown dimension, bad decay).

#include "sphdrp/kernels/kernel_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/test_support.hpp"
#include "sphdrp/common/constants.hpp"
#include "sphdrp/kernels/builtin.hpp"

namespace sphdrp {
namespace {

using test::Contains;
using test::IsNear;
using test::StartsWith;

// The cubic spline M4 as spline data (exact on knots 0, 1, 2 and midpoints; see
// spline_kernel_test.cpp), with awkward doubles in the metadata to exercise the round trip.
KernelFile m4_file() {
  KernelFile f;
  f.name = "m4_file";
  f.description = "M4 written as a quintic Hermite spline";
  f.valid_dims = {1, 2};
  f.support_factor = 2.0;
  f.design_q = 1.0;
  f.design_lattice = "line";
  f.design_radius = 2.0;
  f.knots.t = {0.0, 0.5, 1.0, 1.5, 2.0};
  for (double q : f.knots.t) {
    if (q < 1.0) {
      f.knots.w.push_back(1.0 - 1.5 * q * q + 0.75 * q * q * q);
      f.knots.dw.push_back(-3.0 * q + 2.25 * q * q);
      f.knots.d2w.push_back(-3.0 + 4.5 * q);
    } else {
      const double a = 2.0 - q;
      f.knots.w.push_back(a * a * a / 4.0);
      f.knots.dw.push_back(-0.75 * a * a);
      f.knots.d2w.push_back(1.5 * a);
    }
  }
  f.sigma[1] = 2.0 / 3.0;
  f.sigma[2] = 10.0 / (7.0 * pi);
  f.objective.kind = "kstar";
  f.objective.eta = 0.1 + 0.2;  // 0.30000000000000004
  f.objective.directions = 1;
  f.achieved.kstar_dx = 0.31131 + 1e-17;
  f.achieved.ppw = 2.0 * pi / f.achieved.kstar_dx;
  f.achieved.max_symbol_norm = 1.0 / 3.0;
  f.achieved.neighbours = 2;
  f.achieved.small_k_slope = std::nextafter(1.0, 2.0);
  f.provenance.command = "sphdrp design --dim 1 \"quoted\"";
  f.provenance.algorithm = "LD_SLSQP";
  f.provenance.seed = 18446744073709551615ull;
  f.provenance.tool = "sphdrp test";
  f.provenance.elapsed_s = 1e-300;
  return f;
}

std::filesystem::path temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "sphdrp_kernel_file_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// The detail of the invalid_input on `kernel` that loading `text` from a file throws, or a marker.
std::string load_error(const std::string& text, const std::string& name) {
  const auto p = temp_file(name);
  write_text(p, text);
  try {
    (void)load_kernel_file(p);
  } catch (const invalid_input& e) {
    return e.parameter() == "kernel" ? e.detail() : "<invalid_input on " + e.parameter() + ">";
  } catch (...) {
    return "<threw something other than sphdrp::invalid_input>";
  }
  return "<did not throw>";
}

TEST(KernelFile, JsonRoundTripIsExact) {
  const KernelFile f = m4_file();
  const std::string text = to_json(f);
  const KernelFile g = parse_kernel_file(text, "mem");
  EXPECT_EQ(to_json(g), text);
  EXPECT_EQ(g.knots.t, f.knots.t);
  EXPECT_EQ(g.knots.w, f.knots.w);
  EXPECT_EQ(g.knots.dw, f.knots.dw);
  EXPECT_EQ(g.knots.d2w, f.knots.d2w);
  EXPECT_EQ(g.sigma, f.sigma);
  EXPECT_EQ(*g.objective.eta, *f.objective.eta);  // bitwise: 0.30000000000000004
  EXPECT_EQ(g.achieved.kstar_dx, f.achieved.kstar_dx);
  EXPECT_EQ(g.achieved.small_k_slope, f.achieved.small_k_slope);
  EXPECT_EQ(g.provenance.seed, f.provenance.seed);
  EXPECT_EQ(g.provenance.elapsed_s, f.provenance.elapsed_s);
  EXPECT_EQ(g.provenance.command, f.provenance.command);
  EXPECT_FALSE(g.objective.robust_q.has_value());
}

TEST(KernelFile, LoadedKernelIsTheCubicSplineAndQDefaultsToTheDesignQ) {
  const auto p = temp_file("m4.json");
  write_text(p, to_json(m4_file()));
  const Kernel k = resolve_kernel(p.string());
  EXPECT_EQ(k.name(), "m4_file");
  ASSERT_TRUE(k.design_q().has_value());
  EXPECT_EQ(*k.design_q(), 1.0);
  EXPECT_EQ(*k.design_lattice(), "line");
  const Kernel c = builtin_kernel("cubic");
  for (double r : {0.0, 0.3, 0.99, 1.4, 1.97})
    for (int d : {1, 2}) EXPECT_TRUE(IsNear(k.value(r, 1.0, d), c.value(r, 1.0, d), 1e-14)) << r << " " << d;
  EXPECT_FALSE(k.supports_dim(3));
}

// Each corruption: the one-line message names the file and the field.
TEST(KernelFile, CorruptFilesAreRejectedWithOneLine) {
  using json = nlohmann::json;
  const json good = json::parse(to_json(m4_file()));
  struct CorruptCase {
    std::string name, field;
    std::function<void(json&)> corrupt;
  };
  const std::vector<CorruptCase> cases = {
      {"missing_sigma", "sigma: missing required field", [](json& j) { j.erase("sigma"); }},
      {"missing_name", "name: missing required field", [](json& j) { j.erase("name"); }},
      {"missing_q", "design.q: missing required field", [](json& j) { j["design"].erase("q"); }},
      {"not_normalised", "sigma.1: not normalised", [](json& j) { j["sigma"]["1"] = 2.0 / 3.0 * (1.0 + 1e-9); }},
      {"wrong_support", "support_factor:",
       [](json& j) {
         j["support_factor"] = 2.5;
         j["design"]["radius"] = 2.5;
       }},
      {"wrong_radius", "design.radius:", [](json& j) { j["design"]["radius"] = 3.0; }},
      {"unknown_dim", "valid_dims[1]: unknown dimension 4",
       [](json& j) {
         j["valid_dims"] = {1, 4};
       }},
      {"unknown_lattice", "design.lattice: unknown lattice", [](json& j) { j["design"]["lattice"] = "triangle"; }},
      {"string_number", "representation.w[2]: must be a number", [](json& j) { j["representation"]["w"][2] = "x"; }},
      {"no_decay", "representation:", [](json& j) { j["representation"]["w"][4] = 0.01; }},
      {"slope_at_origin", "representation:", [](json& j) { j["representation"]["dwdq"][0] = 0.2; }},
      {"short_array", "representation:", [](json& j) { j["representation"]["d2wdq2"].erase(1); }},
      {"bad_format", "format:", [](json& j) { j["format"] = "other"; }},
  };
  for (const CorruptCase& c : cases) {
    json j = good;
    c.corrupt(j);
    const std::string file = c.name + ".json";
    const std::string msg = load_error(j.dump(2), file);
    EXPECT_TRUE(StartsWith(msg, temp_file(file).string() + ": " + c.field)) << c.name;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << c.name << ": " << msg;
  }
  // NaN is not JSON: the text is rejected by the parser with one line naming the file.
  std::string text = good.dump(2);
  const std::string key = "\"elapsed_s\": 1e-300";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "\"elapsed_s\": NaN");
  const std::string msg = load_error(text, "nan.json");
  EXPECT_TRUE(StartsWith(msg, temp_file("nan.json").string() + ": ")) << msg;
  EXPECT_TRUE(Contains(msg, "NaN")) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
  // A missing file.
  try {
    (void)load_kernel_file(temp_file("does_not_exist.json"));
    ADD_FAILURE() << "no error for a missing file";
  } catch (const invalid_input& e) {
    EXPECT_EQ(e.parameter(), "kernel");
    EXPECT_TRUE(Contains(e.detail(), "cannot be opened"));
  }
}

}  // namespace
}  // namespace sphdrp
