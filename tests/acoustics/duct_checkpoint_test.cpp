// Tests of sphdrp/acoustics/duct_checkpoint.hpp and run(..., resume): a run stopped after k
// steps, checkpointed, encoded, decoded and continued by a new solver gives the uninterrupted
// run's probe records bit for bit (leapfrog and RK4, double and single precision, the PML
// absorbing the pulse at the checkpoint, the closed box's invariant); the record streamed by
// the resumed run (replayed rows, then new ones) is the uninterrupted one's; the PML's p_y is
// part of the state (without it the records differ); a truncated, extended or altered file
// and another configuration are refused on "resume".

#include "sphdrp/acoustics/duct_checkpoint.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/temp_files.hpp"
#include "common/test_support.hpp"
#include "design/invalid_input_of.hpp"
#include "sphdrp/acoustics/duct_solver.hpp"

using namespace sphdrp::acoustics;
using sphdrp::test::Contains;
using sphdrp::test::invalid_input_of;

namespace {

/// A 0.6 m x 0.09 m duct (20 x 3 particles, 20 PML columns): the pulse (t0 = 4.5 ms) is inside
/// the PML around step 150; 273 steps in all.
DuctConfig tiny_duct(sphdrp::Integrator integrator, Precision precision) {
  DuctConfig c;
  c.length = 0.6;
  c.height = 0.09;
  c.t_end = 0.012;
  c.integrator = integrator;
  c.precision = precision;
  c.probes = {{0.3, 0.045}, {0.57, 0.0}};
  c.quiet = true;
  c.threads = 1;
  return c;
}

struct Rows {
  std::vector<long> n;
  std::vector<double> t, p, u, v;
};

/// Stops at step `stop_at`, checkpointing every `every` steps; returns every checkpoint.
std::vector<DuctCheckpoint> stopped_run(const DuctConfig& c, long stop_at, long every) {
  DuctSolver s(c);
  std::vector<DuctCheckpoint> saved;
  RunCallbacks cb;
  cb.stop = [&]() -> std::string { return s.steps() == stop_at ? "test" : ""; };
  cb.checkpoint = [&](const DuctCheckpoint& k) { saved.push_back(k); };
  cb.checkpoint_every = every;
  const RunResult r = run(s, cb);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.steps, stop_at);
  return saved;
}

void expect_same_records(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.t, b.t);
  ASSERT_EQ(a.probes.size(), b.probes.size());
  for (std::size_t i = 0; i < a.probes.size(); ++i) {
    // EXPECT_EQ on vectors of double: bit-identical values (no NaN in a record of a stable run).
    EXPECT_EQ(a.probes[i].p, b.probes[i].p) << "probe " << i;
    EXPECT_EQ(a.probes[i].u, b.probes[i].u) << "probe " << i;
    EXPECT_EQ(a.probes[i].v, b.probes[i].v) << "probe " << i;
  }
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.complete, b.complete);
}

Rows streamed(DuctSolver& s, const DuctCheckpoint* from, RunResult* result) {
  Rows rows;
  RunCallbacks cb;
  cb.record = [&](long n, double t, const std::vector<ProbeRow>& r) {
    rows.n.push_back(n);
    rows.t.push_back(t);
    for (const auto& x : r) {
      rows.p.push_back(x.p);
      rows.u.push_back(x.u);
      rows.v.push_back(x.v);
    }
  };
  *result = run(s, cb, from);
  return rows;
}

struct Scheme {
  sphdrp::Integrator integrator;
  Precision precision;
};

class DuctResume : public ::testing::TestWithParam<Scheme> {};

TEST_P(DuctResume, ContinuesToTheUninterruptedRecordBitForBit) {
  const DuctConfig c = tiny_duct(GetParam().integrator, GetParam().precision);
  DuctSolver whole(c);
  RunResult full;
  const Rows full_rows = streamed(whole, nullptr, &full);
  ASSERT_TRUE(full.complete);
  ASSERT_EQ(full.steps, 273);

  // Checkpoints at 64 and 128 (every 64 steps) and at the stop, step 150.
  const std::vector<DuctCheckpoint> saved = stopped_run(c, 150, 64);
  ASSERT_EQ(saved.size(), 3U);
  EXPECT_EQ(saved[0].steps, 64);
  EXPECT_EQ(saved[1].steps, 128);
  EXPECT_EQ(saved[2].steps, 150);
  DuctSolver probe_solver(c);
  const std::size_t n = probe_solver.scene().size(), pml = n - probe_solver.scene().first_pml();
  ASSERT_GT(pml, 0U);
  // The PML is absorbing the pulse at step 150: its split pressure p_y is part of the state.
  {
    const DuctCheckpoint& k = saved[2];
    const std::size_t sb = static_cast<std::size_t>(k.scalar_bytes);
    const std::string py = k.state.substr(3 * n * sb);
    ASSERT_EQ(py.size(), pml * sb);
    EXPECT_NE(py, std::string(py.size(), '\0')) << "p_y is zero at the checkpoint: the test would not see it";
  }
  for (const DuctCheckpoint& k : saved) {
    SCOPED_TRACE(k.steps);
    DuctCheckpoint written = k;
    written.fingerprint = config_fingerprint(c);
    written.version = "test";
    written.snapshots = {{0.0, "snapshot_000000.vtu"}};
    const std::string bytes = encode_checkpoint(written, n, pml);
    const DuctCheckpoint back = decode_checkpoint(bytes, "checkpoint.bin");
    EXPECT_EQ(back.state, k.state);
    EXPECT_EQ(back.snapshots, written.snapshots);
    EXPECT_EQ(back.version, "test");
    DuctSolver again(c);  // a new solver, as a new process would build
    RunResult rest;
    const Rows rows = streamed(again, &back, &rest);
    EXPECT_EQ(rest.resumed_from, k.steps);
    expect_same_records(full, rest);
    // Streamed: the rows held by the checkpoint replayed, then the new ones, as the whole run's.
    EXPECT_EQ(rows.n, full_rows.n);
    EXPECT_EQ(rows.t, full_rows.t);
    EXPECT_EQ(rows.p, full_rows.p);
    EXPECT_EQ(rows.u, full_rows.u);
    EXPECT_EQ(rows.v, full_rows.v);
  }

  // A resumed run checkpoints too (at 192, then at its stop, 220): each continues to the same record.
  {
    DuctSolver second(c);
    std::vector<DuctCheckpoint> again;
    RunCallbacks cb;
    cb.stop = [&]() -> std::string { return second.steps() == 220 ? "again" : ""; };
    cb.checkpoint = [&](const DuctCheckpoint& k) { again.push_back(k); };
    cb.checkpoint_every = 64;
    const RunResult part = run(second, cb, &saved[1]);  // from step 128
    EXPECT_EQ(part.steps, 220);
    ASSERT_EQ(again.size(), 2U);
    EXPECT_EQ(again[0].steps, 192);
    EXPECT_EQ(again[1].steps, 220);
    for (const DuctCheckpoint& k : again) {
      DuctSolver third(c);
      expect_same_records(full, run(third, {}, &k));
    }
  }

  // The test sees the PML's state: continuing without p_y gives another record.
  DuctCheckpoint no_py = saved[2];
  const std::size_t sb = static_cast<std::size_t>(no_py.scalar_bytes);
  std::memset(no_py.state.data() + 3 * n * sb, 0, pml * sb);
  DuctSolver wrong(c);
  const RunResult differs = run(wrong, {}, &no_py);
  EXPECT_NE(differs.probes[1].p, full.probes[1].p);
}

INSTANTIATE_TEST_SUITE_P(Schemes, DuctResume,
                         ::testing::Values(Scheme{sphdrp::Integrator::leapfrog, Precision::double_precision},
                                           Scheme{sphdrp::Integrator::rk4, Precision::double_precision},
                                           Scheme{sphdrp::Integrator::leapfrog, Precision::single_precision},
                                           Scheme{sphdrp::Integrator::rk4, Precision::single_precision}),
                         [](const auto& p) {
                           return std::string(p.param.integrator == sphdrp::Integrator::leapfrog ? "leapfrog" : "rk4") +
                                  (p.param.precision == Precision::single_precision ? "_single" : "_double");
                         });

TEST(DuctResumeRun, ClosedBoxKeepsTheInvariantItStartedWith) {
  DuctConfig c = closed_box(0.3, 0.3);
  c.t_end = 200 * c.dt;
  c.threads = 1;
  DuctSolver whole(c);
  const RunResult full = run(whole);
  const std::vector<DuctCheckpoint> saved = stopped_run(c, 77, 1000);
  ASSERT_EQ(saved.size(), 1U);  // only the one at the stop
  DuctSolver again(c);
  const RunResult rest = run(again, {}, &saved[0]);
  expect_same_records(full, rest);
  EXPECT_EQ(rest.invariant_begin, full.invariant_begin);
  EXPECT_EQ(rest.invariant_end, full.invariant_end);
  EXPECT_EQ(rest.mean_pressure_begin, full.mean_pressure_begin);
}

TEST(DuctResumeRun, StoppedBeforeItsFirstStepAnEmptyRecordResumes) {
  // A signal before step 0: the checkpoint holds no rows (and the closed box no p_y).
  for (const DuctConfig& c : {tiny_duct(sphdrp::Integrator::leapfrog, Precision::double_precision), [] {
                                DuctConfig b = closed_box(0.3, 0.3);
                                b.t_end = 50 * b.dt;
                                return b;
                              }()}) {
    DuctCheckpoint k = stopped_run(c, 0, 1000).at(0);
    EXPECT_EQ(k.steps, 0);
    EXPECT_TRUE(k.t.empty());
    k.fingerprint = config_fingerprint(c);
    DuctSolver s(c);
    const std::size_t n = s.scene().size(), pml = n - s.scene().first_pml();
    const DuctCheckpoint back = decode_checkpoint(encode_checkpoint(k, n, pml), "checkpoint.bin");
    DuctSolver whole(c);
    expect_same_records(run(whole), run(s, {}, &back));
  }
}

TEST(DuctResumeRun, RefusesACheckpointOfAnotherRun) {
  const DuctConfig c = tiny_duct(sphdrp::Integrator::leapfrog, Precision::double_precision);
  const std::vector<DuctCheckpoint> saved = stopped_run(c, 20, 1000);
  ASSERT_EQ(saved.size(), 1U);
  DuctConfig longer = c;
  longer.t_end = 0.02;  // other planned steps
  DuctSolver s(longer);
  EXPECT_THROW((void)run(s, {}, &saved[0]), std::invalid_argument);
  DuctCheckpoint short_record = saved[0];
  short_record.p[0].pop_back();
  DuctSolver s2(c);
  EXPECT_THROW((void)run(s2, {}, &short_record), std::invalid_argument);
}

TEST(DuctCheckpointFile, RefusesTruncatedExtendedAndAlteredBytes) {
  const DuctConfig c = tiny_duct(sphdrp::Integrator::rk4, Precision::double_precision);
  DuctCheckpoint k = stopped_run(c, 30, 1000).at(0);
  k.fingerprint = config_fingerprint(c);
  DuctSolver s(c);
  const std::size_t n = s.scene().size(), pml = n - s.scene().first_pml();
  const std::string bytes = encode_checkpoint(k, n, pml);
  EXPECT_EQ(read_checkpoint_header(bytes, "f").file_size(), bytes.size());
  auto refusal = [](const std::string& b) { return invalid_input_of([&] { (void)decode_checkpoint(b, "ck.bin"); }); };
  for (const std::size_t keep : {std::size_t{0}, std::size_t{10}, checkpoint_header_size, bytes.size() - 1}) {
    const auto r = refusal(bytes.substr(0, keep));
    EXPECT_EQ(r.parameter, "resume") << keep;
    EXPECT_TRUE(Contains(r.detail, "truncated")) << r.detail;
    EXPECT_TRUE(Contains(r.detail, "'ck.bin'")) << r.detail;
  }
  EXPECT_TRUE(Contains(refusal(bytes + "x").detail, "too long"));
  std::string altered = bytes;
  altered[checkpoint_header_size + 100] ^= 0x01;  // one bit of the state
  EXPECT_TRUE(Contains(refusal(altered).detail, "checksum")) << refusal(altered).detail;
  std::string magic = bytes;
  magic[0] = 'X';
  EXPECT_TRUE(Contains(refusal(magic).detail, "SPHDRPCK"));
  std::string version = bytes;
  version[8] = 9;
  EXPECT_TRUE(Contains(refusal(version).detail, "format version 9"));
  EXPECT_EQ(refusal(bytes).parameter, "<did not throw>");

  // The file against the configuration.
  sphdrp::test::TempDir tmp;
  const auto path = tmp.path / checkpoint_name;
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(check_checkpoint_file(path, c).steps, 30);
  DuctConfig other = c;
  other.q = 1.5;
  const auto r = invalid_input_of([&] { (void)check_checkpoint_file(path, other); });
  EXPECT_EQ(r.parameter, "resume");
  EXPECT_TRUE(Contains(r.detail, "another configuration")) << r.detail;
  DuctConfig single = c;
  single.precision = Precision::single_precision;
  EXPECT_EQ(invalid_input_of([&] { (void)check_checkpoint_file(path, single); }).parameter, "resume");
  // What is not computed is not in the fingerprint.
  DuctConfig elsewhere = c;
  elsewhere.out = "elsewhere";
  elsewhere.quiet = !c.quiet;
  elsewhere.checkpoint_every = 7;
  EXPECT_EQ(config_fingerprint(elsewhere), config_fingerprint(c));
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  EXPECT_TRUE(Contains(invalid_input_of([&] { (void)check_checkpoint_file(path, c); }).detail, "truncated"));
  EXPECT_TRUE(
      Contains(invalid_input_of([&] { (void)check_checkpoint_file(tmp.path / "none", c); }).detail, "does not exist"));
}

}  // namespace
