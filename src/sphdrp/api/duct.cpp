#include "sphdrp/api/duct.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iterator>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sphdrp/acoustics/duct_report.hpp"
#include "sphdrp/acoustics/duct_solver.hpp"
#include "sphdrp/api/document.hpp"
#include "sphdrp/api/output.hpp"

namespace sphdrp::api {

namespace ac = sphdrp::acoustics;
namespace fs = std::filesystem;

namespace {

/// The files of a run written while it goes (DuctFiles::write). Probe rows are written through
/// (write(2)) at least every flush_interval, at every progress report and when the run ends; a
/// write per row and step cost 15 % of the default duct's step time.
class StreamedFiles {
 public:
  StreamedFiles(const ac::DuctSolver& solver, const fs::path& dir) : dir_(dir), pulse_(solver.pulse()) {
    const ac::DuctScene& s = solver.scene();
    closed_ = s.closed();
    for (const auto& pr : solver.config().effective_probes()) {
      // The particle run() records (nearest to the requested point).
      const std::size_t index = s.nearest(pr.x, pr.y);
      const double x = s.x(s.column(index)), y = s.y(s.row(index));
      const std::size_t i = files_.size();
      files_.emplace_back((dir_ / fmt::format("probe_{}.csv", i)).string());
      pending_.emplace_back();
      x_.push_back(x);
      files_.back().append(fmt::format(
          "# tool: sphdrp\n# version: {}\n# file: probe {} of a `sphdrp duct` run at ({:.9g}, {:.9g}) m, the "
          "particle nearest to ({:.9g}, {:.9g}) m\n# status: partial, one row per step appended while the run "
          "goes (written through every 20 ms); when it ends this file is replaced by the complete record, columns "
          "t,p,p_exact,p_predicted,u,v (summary.json is written last)\nt,p,p_exact,u,v\n",
          version(), i, x, y, pr.x, pr.y));
    }
  }

  /// Appends row n of every probe (the same formatting as probe_csv()).
  void row(double t, const std::vector<ac::ProbeRow>& rows) {
    for (std::size_t i = 0; i < rows.size() && i < files_.size(); ++i) {
      const double pe = closed_ ? std::nan("") : pulse_.pressure(t, x_[i]);
      fmt::format_to(std::back_inserter(pending_[i]), "{:.9g},{:.12g},{:.12g},{:.12g},{:.12g}\n", t, rows[i].p, pe,
                     rows[i].u, rows[i].v);
    }
    if (std::chrono::steady_clock::now() - last_flush_ >= flush_interval) flush();
  }

  /// Writes the rows appended since the last flush through to the files.
  void flush() {
    for (std::size_t i = 0; i < files_.size(); ++i) {
      if (!pending_[i].empty()) files_[i].append(pending_[i]);
      pending_[i].clear();
    }
    last_flush_ = std::chrono::steady_clock::now();
  }

  /// Writes the solver's state as snapshot_<step>.vtu and rewrites duct.pvd (each atomically).
  void snapshot(const ac::DuctSolver& s) {
    const std::string name = fmt::format("snapshot_{:06d}.vtu", s.steps());
    if (!snapshots_.empty() && snapshots_.back().second == name) return;
    write_output(ac::vtu_snapshot(s), (dir_ / name).string());
    snapshots_.emplace_back(s.time(), name);
    write_output(ac::pvd_collection(snapshots_), (dir_ / "duct.pvd").string());
  }

  /// Closes the streamed probe files (before they are replaced by the complete ones).
  void close() {
    flush();
    for (auto& f : files_) f.close();
  }

  [[nodiscard]] const std::vector<std::pair<double, std::string>>& snapshots() const { return snapshots_; }

 private:
  fs::path dir_;
  ac::GaussianPulse pulse_;
  bool closed_ = false;
  std::vector<AppendedFile> files_;
  std::vector<double> x_;
  std::vector<std::string> pending_;  ///< per probe: rows not yet written through
  static constexpr std::chrono::milliseconds flush_interval{20};
  std::chrono::steady_clock::time_point last_flush_ = std::chrono::steady_clock::now();
  std::vector<std::pair<double, std::string>> snapshots_;  ///< (time, name): a few bytes each
};

}  // namespace

DuctRun run_duct(const ac::DuctConfig& c, const DuctProgress& progress, DuctFiles files,
                 const std::string& command_line) {
  const bool write = files == DuctFiles::write;
  if (write) check_output_directory(c.out, c.overwrite);  // before anything runs: nothing touched
  // The record: a kernel file's bytes are read now (--overwrite may empty the directory holding
  // it) and must still be the ones resolve_config hashed.
  std::optional<std::string> kernel_bytes, kernel_path;
  if (write && c.design) {
    kernel_bytes = ac::kernel_file_bytes(c);
    kernel_path = ac::kernel_copy_name;
  }
  DuctRun out;
  out.run_toml = ac::run_toml(c, version(), command_line, kernel_path);
  const FieldJson record = {
      {"version", version()}, {"command_line", command_line}, {"resolved", ac::recorded_options(c, kernel_path)}};
  auto say = [&](const std::string& line) {
    if (progress.say) progress.say(line);
  };
  if (const double alias = c.source_spectrum_at_nyquist(); alias >= 1e-4)
    say(fmt::format(
        "duct: warning: the pulse's spectrum at the step's Nyquist frequency 1/(2 dt) = {:.4g} Hz is {:.2g} "
        "of its peak: the inflow zone, sampled at the steps, aliases it into the band (lower the config's "
        "{}, or --dt)",
        0.5 / c.dt, alias, c.source == ac::SourceKind::gaussian ? "bandwidth" : "frequency, raise its cycles"));
  const auto t_setup = std::chrono::steady_clock::now();
  ac::DuctSolver solver(c);
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
  say(fmt::format("duct: {} particles ({} x {}), {} operator, {} precision, {} ({:.3g} s), cfl {:.4g} (limit {:.4g})",
                  solver.scene().size(), solver.scene().nx(), solver.scene().ny(), ac::to_string(c.op),
                  ac::to_string(c.precision), sphdrp::to_string(c.integrator), setup_s, solver.stability().cfl,
                  solver.stability().cfl_limit));

  // The set-up succeeded: only now is the directory emptied (overwrite) or created.
  std::optional<StreamedFiles> stream;
  std::vector<std::string> names;  // summary.json's "files": the record, the snapshots as taken, the rest
  if (write) {
    prepare_output_directory(c.out, c.overwrite);
    if (kernel_bytes) {
      write_output(*kernel_bytes, (fs::path(c.out) / ac::kernel_copy_name).string());
      names.emplace_back(ac::kernel_copy_name);
    }
    write_output(out.run_toml, (fs::path(c.out) / ac::run_record_name).string());
    names.emplace_back(ac::run_record_name);
    stream.emplace(solver, fs::path(c.out));
  }
  std::string stop_answer;  // the last non-empty answer of progress.stop
  std::function<std::string()> stop;
  if (progress.stop)
    stop = [&]() {
      std::string why = progress.stop();
      if (!why.empty()) stop_answer = why;
      return why;
    };
  ac::RunCallbacks cb;
  if (progress.step || progress.ticks || stream)
    cb.progress = [&](long step, long total, double wall) {
      if (stream) stream->flush();  // what a progress report counts is on disk
      if (progress.step) progress.step(step, total, wall);
      if (progress.ticks) {
        ProgressTick t;
        t.what = "duct";
        t.unit = "steps";
        t.done = step;
        t.total = total;
        t.elapsed_s = wall;
        t.simulated_s = static_cast<double>(step) * c.dt;
        t.work_per_unit = static_cast<double>(solver.scene().size());
        t.work_unit = "particle-steps";
        progress.ticks(t);
      }
    };
  cb.stop = stop;
  if (stream) {
    cb.record = [&](long, double t, const std::vector<ac::ProbeRow>& rows) { stream->row(t, rows); };
    if (c.vtk_every > 0) cb.snapshot = [&](const ac::DuctSolver& s) { stream->snapshot(s); };
  }
  ac::RunResult result = ac::run(solver, cb);
  result.setup_s = setup_s;
  ac::DuctAnalysis analysis = ac::analyse(solver, result);
  if (c.pml_reference && !result.interrupted) {
    analysis.reference = ac::reference_reflection(c, result, stop);
    if (!analysis.reference->complete) {
      // Stopped during the reference run: the duct's own record is whole, the run as asked is not.
      result.complete = false;
      result.interrupted = true;
      result.stopped_reason = stop_answer;
      analysis.reference.reset();
    } else {
      say(fmt::format("duct: reflection against a {:.4g} m reference duct: {:.3g} of A",
                      analysis.reference->reference_length, analysis.reference->reflection));
    }
  }
  std::vector<std::pair<std::string, std::string>> finals;  // the files written when the run ends
  for (std::size_t i = 0; i < result.probes.size(); ++i) {
    out.probe_csv.push_back(ac::probe_csv(result, analysis, i));
    finals.emplace_back(fmt::format("probe_{}.csv", i), out.probe_csv.back());
  }
  if (!analysis.dispersion.empty()) {
    out.dispersion_csv = ac::dispersion_csv(analysis, c.dx);
    finals.emplace_back("dispersion_measured.csv", out.dispersion_csv);
  }
  if (stream) {
    for (const auto& sn : stream->snapshots()) names.push_back(sn.second);
    if (!stream->snapshots().empty()) finals.emplace_back("duct.pvd", ac::pvd_collection(stream->snapshots()));
    out.snapshots = static_cast<long>(stream->snapshots().size());
  }
  for (const auto& fl : finals) names.push_back(fl.first);
  out.summary_json = ac::summary_json(solver, result, analysis, names, record);
  if (stream) {
    stream->close();
    for (const auto& [name, text] : finals) write_output(text, (fs::path(c.out) / name).string());
    write_output(out.summary_json, (fs::path(c.out) / "summary.json").string());  // last
    out.files = names;
    out.files.emplace_back("summary.json");
  }
  out.complete = result.complete;
  out.interrupted = result.interrupted;
  out.stopped_reason = result.stopped_reason;
  out.steps = result.steps;
  out.steps_planned = result.steps_planned;
  if (!result.complete) return out;

  for (std::size_t i = 0; i < analysis.metrics.size() && !solver.scene().closed(); ++i)
    out.report.push_back(fmt::format(
        "duct: probe {} at ({:.4g}, {:.4g}) m: rel_l2_error {:.4g}, prediction_rel_diff {:.4g}", i, result.probes[i].x,
        result.probes[i].y, analysis.metrics[i].rel_l2_error, analysis.metrics[i].prediction_rel_diff));
  if (solver.scene().closed() && c.integrator == sphdrp::Integrator::leapfrog)
    out.report.push_back(
        fmt::format("duct: closed box: leapfrog invariant {:.6g} -> {:.6g} (relative drift {:.3g}), mean p {:.6g} -> "
                    "{:.6g} Pa",
                    result.invariant_begin, result.invariant_end,
                    (result.invariant_end - result.invariant_begin) / result.invariant_begin,
                    result.mean_pressure_begin, result.mean_pressure_end));
  out.report.push_back(
      fmt::format("duct: {:.4g} particle-steps/s, wall {:.3g} s; results in {}",
                  static_cast<double>(solver.scene().size()) * static_cast<double>(result.steps) / result.wall_s,
                  result.wall_s, c.out));
  return out;
}

}  // namespace sphdrp::api
