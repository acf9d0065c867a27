#include "sphdrp/api/rank.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>

#include "sphdrp/api/analysis.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/common/limits.hpp"
#include "sphdrp/dispersion/resolution.hpp"
#include "sphdrp/dispersion/sweep.hpp"
#include "sphdrp/kernels/kernel.hpp"

namespace sphdrp::api {

namespace {

// One kernel of the ranking: its name as given (a built-in name or a file) and as loaded.
struct RankKernel {
  std::string given;
  Kernel kernel;
  std::optional<double> design_q;
};

struct RankSkipped {
  std::string file;
  std::string reason;
};

// The best q of one sweep and its band.
struct RankEntry {
  std::string criterion;
  std::string kernel;
  int neighbours = 0;
  double q = std::numeric_limits<double>::quiet_NaN();
  double kstar = std::numeric_limits<double>::quiet_NaN();
  double ppw = std::numeric_limits<double>::quiet_NaN();
  double band_lo = std::numeric_limits<double>::quiet_NaN();
  double band_hi = std::numeric_limits<double>::quiet_NaN();
  std::string note;
  bool ranked = false;
};

void check_rank_request(const RankRequest& req) {
  if (req.dim && (*req.dim < 1 || *req.dim > 3))
    throw invalid_input("dim", fmt::format("{} is outside 1..3", *req.dim));
  for (const std::string& c : req.criteria) {
    try {
      (void)parse_criterion(c);
    } catch (const invalid_input& e) {
      throw invalid_input("criteria", e.detail());
    }
  }
  if (req.criteria.empty()) throw invalid_input("criteria", "give at least one of abs, phase, group");
  for (std::size_t i = 0; i < req.criteria.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (req.criteria[i] == req.criteria[j])
        throw invalid_input("criteria",
                            fmt::format("'{}' is given twice; valid: abs, phase, group, each once", req.criteria[i]));
  require_finite_positive("tol", req.tol);
  (void)parse_form(req.form);
  (void)parse_correction(req.correction);
  (void)sweep_grid(req.q_min, req.q_max, req.q_step);  // q_min, q_max, q_step in the sweep's words
  if (req.min_neighbours < 0 || req.min_neighbours > 1000000)
    throw invalid_input("min_neighbours", fmt::format("{} is outside 0..1000000", req.min_neighbours));
  if (!std::isfinite(req.band) || !(req.band > 0.0) || !(req.band < 100.0))
    throw invalid_input("band", fmt::format("{} must be a percentage in (0, 100)", req.band));
  if (req.threads < 0 || req.threads > 1024)
    throw invalid_input("threads", fmt::format("{} is outside 0..1024", req.threads));
}

// The kernels of the ranking: `kernels` (default every built-in; a file designed for another
// lattice is refused), then the files of kernel_dir designed for the lattice (others skipped).
std::vector<RankKernel> rank_kernels(const RankRequest& req, const Lattice& lattice,
                                     std::vector<RankSkipped>& skipped) {
  std::vector<std::string> names = req.kernels;
  // Default: every built-in kernel but cubic_eq4, the paper's literal Eq. 4, whose
  // normalisation is wrong (it integrates to 1.5 in 2D): its k*dx rests on a slope error that
  // happens to cancel at some q, not on a kernel anyone should run. Named, it is ranked too.
  if (names.empty())
    for (const std::string& n : builtin_kernel_names())
      if (n != "cubic_eq4") names.push_back(n);
  std::vector<RankKernel> out;
  for (const std::string& n : names) {
    Kernel k = [&] {
      try {
        Kernel r = resolve_kernel(n);
        require_design_lattice(r, n, lattice.name(), "the ranking");
        return r;
      } catch (const invalid_input& e) {
        throw invalid_input("kernels", e.detail());
      }
    }();
    if (!k.supports_dim(lattice.dim()))
      throw invalid_input("kernels", fmt::format("'{}' is not defined in {}D", k.name(), lattice.dim()));
    out.push_back({n, k, k.design_q()});
  }
  if (!req.kernel_dir.empty()) {
    if (!std::filesystem::is_directory(req.kernel_dir))
      throw invalid_input("kernel_dir", fmt::format("'{}' is not a directory", req.kernel_dir));
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(req.kernel_dir))
      if (e.path().extension() == ".json") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const std::string& f : files) {
      std::optional<Kernel> k;
      try {  // a bad file of the directory is --kernel-dir's
        k = resolve_kernel(f);
      } catch (const invalid_input& e) {
        throw invalid_input("kernel_dir", e.detail());
      }
      const auto design = k->design_lattice();
      if ((design && *design != lattice.name()) || !k->supports_dim(lattice.dim()))
        skipped.push_back({f, fmt::format("designed for the {} lattice; the ranking's lattice is {}",
                                          design.value_or("?"), lattice.name())});
      else
        out.push_back({f, *k, k->design_q()});
    }
  }
  return out;
}

// The best admissible point of a sweep (largest k*dx; ties: the smaller q) and its band: the
// run of admissible points around it with k*dx >= (1 - band/100) k*dx_best.
RankEntry best_of(const std::vector<SweepPoint>& pts, const RankRequest& req, const std::string& criterion,
                  const std::string& kernel) {
  RankEntry e;
  e.criterion = criterion;
  e.kernel = kernel;
  auto admissible = [&](std::size_t i) { return pts[i].neighbours >= req.min_neighbours; };
  std::size_t ib = pts.size();
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (admissible(i) && (ib == pts.size() || pts[i].point.kstar_dx > pts[ib].point.kstar_dx)) ib = i;
  if (ib == pts.size()) {
    e.note = pts.empty() ? "no q of the range has a neighbour inside the support"
                         : fmt::format("no q of the range has >= {} neighbours", req.min_neighbours);
    return e;
  }
  const SweepPoint& b = pts[ib];
  e.q = b.q;
  e.kstar = b.point.kstar_dx;
  e.ppw = b.point.ppw;
  e.neighbours = b.neighbours;
  if (!(e.kstar > 0.0)) {
    e.note = "the criterion fails as k dx -> 0 at every q of the range (k*dx = 0)";
    e.band_lo = e.band_hi = e.q;
    e.ranked = true;
    return e;
  }
  const double floor = (1.0 - req.band / 100.0) * e.kstar;
  std::size_t lo = ib, hi = ib;
  while (lo > 0 && admissible(lo - 1) && pts[lo - 1].point.kstar_dx >= floor) --lo;
  while (hi + 1 < pts.size() && admissible(hi + 1) && pts[hi + 1].point.kstar_dx >= floor) ++hi;
  e.band_lo = pts[lo].q;
  e.band_hi = pts[hi].q;
  std::vector<std::string> notes;
  if (b.point.status == DeviationStatus::holds_to_limit) notes.emplace_back("holds up to k dx = pi");
  if (ib == 0 || !admissible(ib - 1))
    notes.emplace_back("best at the low end of the admissible range (lower q_min to tell)");
  else if (ib + 1 == pts.size())
    notes.emplace_back("best at q_max (raise it to tell)");
  if (lo == 0 || !admissible(lo - 1) || hi + 1 == pts.size()) notes.emplace_back("band reaches the range's end");
  for (const auto& n : notes) e.note += (e.note.empty() ? "" : "; ") + n;
  e.ranked = true;
  return e;
}

}  // namespace

Document rank(const RankRequest& req, const std::string& command_line) {
  check_rank_request(req);
  const Lattice lattice = resolve_lattice(req.dim, req.lattice);
  std::vector<RankSkipped> skipped;
  const std::vector<RankKernel> kernels = rank_kernels(req, lattice, skipped);
  if (kernels.empty())
    throw invalid_input("kernel_dir", fmt::format("no kernel to rank: '{}' holds no kernel file designed for the {} "
                                                  "lattice and `kernels` names none",
                                                  req.kernel_dir, lattice.name()));
  const std::vector<double> grid = sweep_grid(req.q_min, req.q_max, req.q_step);

  // Progress: one meter over every (kernel, criterion, q) point; each sweep's own ticks (on
  // this thread) advance it by what that sweep has done since its last tick.
  long long total = 0;
  for (const auto& k : kernels) {
    const double floor = 1.0 / k.kernel.support_factor();
    total += static_cast<long long>(
        std::count_if(grid.begin(), grid.end(), [&](double q) { return q > floor * (1.0 + 1e-15); }));
  }
  total *= static_cast<long long>(req.criteria.size());
  ProgressMeter meter(req.quiet ? ProgressCallback{} : req.progress, "rank", "points", total);

  std::vector<RankEntry> entries;
  Json curves = Json::array();
  for (const std::string& cname : req.criteria) {
    const Criterion criterion = parse_criterion(cname);
    for (const RankKernel& k : kernels) {
      SweepSettings st;
      st.q_min = req.q_min;
      st.q_max = req.q_max;
      st.q_step = req.q_step;
      st.all_directions = req.all_directions && lattice.dim() > 1;
      st.form = parse_form(req.form);
      st.correction = parse_correction(req.correction);
      st.deviation.criterion = criterion;
      st.deviation.tol = req.tol;
      st.threads = static_cast<unsigned>(req.threads);
      long long seen = 0;
      if (meter.active())
        st.progress = [&meter, &seen](const ProgressTick& t) {
          if (t.done > seen) meter.advance(t.done - seen);
          seen = std::max(seen, t.done);
        };
      SweepResult r = sweep(k.kernel, lattice, st);
      if (meter.active() && static_cast<long long>(r.points.size()) > seen)
        meter.advance(static_cast<long long>(r.points.size()) - seen);
      entries.push_back(best_of(r.points, req, cname, k.given));
      Json qs = Json::array(), ks = Json::array(), ns = Json::array();
      for (const SweepPoint& p : r.points) {
        qs.push_back(p.q);
        ks.push_back(p.point.kstar_dx);
        ns.push_back(p.neighbours);
      }
      curves.push_back(Json{{"kernel", k.given},
                            {"criterion", cname},
                            {"design_q", k.design_q ? Json(*k.design_q) : Json(nullptr)},
                            {"q", qs},
                            {"kstar_dx", ks},
                            {"neighbours", ns}});
    }
  }
  meter.finish();

  Document doc;
  Json criteria_words = Json::object();
  for (const std::string& c : req.criteria) criteria_words[c] = criterion_text(parse_criterion(c), req.tol);
  doc.metadata = metadata_json(
      command_line,
      Json{{"form", req.form == "acoustic" ? "acoustic (kbar = |Ghat(k)|, omega = c0 |Ghat| of Eqs. 11-13)"
                                           : "directional (Eq. 20: kbar = e.Ghat(k))"},
           {"correction", req.correction},
           {"criteria", criteria_words},
           {"directions", req.all_directions && lattice.dim() > 1
                              ? "the minimum of k*dx over all wave directions (the lattice's symmetry sector)"
                              : "along x"},
           {"neighbours", "particles inside the support radius kappa h, the particle itself excluded"},
           {"ranking",
            "per criterion, kernels by their largest k*dx over the q range (larger first; ties: fewer neighbours, "
            "then the name); q values with fewer than min_neighbours neighbours left out"},
           {"band", fmt::format("band_q_min..band_q_max: the q values around the best where k*dx >= (1 - {}/100) "
                                "k*dx_best (admissible q only)",
                                req.band)}});
  Json& f = doc.fields;
  f["dim"] = lattice.dim();
  f["lattice"] = lattice.name();
  f["form"] = req.form;
  f["correction"] = req.correction;
  f["all_directions"] = req.all_directions && lattice.dim() > 1;
  f["tol"] = req.tol;
  Json cl = Json::array();
  for (const auto& c : req.criteria) cl.push_back(c);
  f["criteria"] = cl;
  f["q_min"] = req.q_min;
  f["q_max"] = req.q_max;
  f["q_step"] = req.q_step;
  f["min_neighbours"] = req.min_neighbours;
  f["band_percent"] = req.band;
  f["n_kernels"] = kernels.size();

  doc.table_name = "ranking";
  doc.table.columns = {"criterion", "rank",       "kernel",     "q",          "kstar_dx",
                       "ppw",       "neighbours", "band_q_min", "band_q_max", "note"};
  for (const std::string& cname : req.criteria) {
    std::vector<const RankEntry*> group;
    for (const auto& e : entries)
      if (e.criterion == cname) group.push_back(&e);
    std::stable_sort(group.begin(), group.end(), [](const RankEntry* a, const RankEntry* b) {
      if (a->ranked != b->ranked) return a->ranked;
      if (!a->ranked) return false;
      if (a->kstar != b->kstar) return a->kstar > b->kstar;
      if (a->neighbours != b->neighbours) return a->neighbours < b->neighbours;
      return a->kernel < b->kernel;
    });
    int rank_no = 0;
    for (const RankEntry* e : group) {
      const Json r = e->ranked ? Json(++rank_no) : Json(nullptr);
      doc.table.rows.push_back({cname, r, e->kernel, number_or_null(e->q), number_or_null(e->kstar),
                                number_or_null(e->ppw), e->ranked ? Json(e->neighbours) : Json(nullptr),
                                number_or_null(e->band_lo), number_or_null(e->band_hi), e->note});
    }
  }
  if (req.curves) doc.extra["curves"] = std::move(curves);
  if (!req.kernel_dir.empty()) {
    Json sk = Json::array();
    std::string names;
    for (const auto& k : skipped) {
      sk.push_back({{"file", k.file}, {"reason", k.reason}});
      names += fmt::format("{}{}", names.empty() ? "" : ", ", k.file);
    }
    doc.extra["skipped_kernels"] = sk;
    if (!skipped.empty())
      add_warning(doc, fmt::format("skipped {} kernel file(s) of '{}' designed for another lattice than {}: {}",
                                   skipped.size(), req.kernel_dir, lattice.name(), names));
  }
  return doc;
}

const FieldTable<RankRequest>& rank_fields() {
  using R = RankRequest;
  static const FieldTable<R> tbl = [] {
    FieldTable<R> t{"rank",
                    "every kernel on a lattice, ranked per criterion by its largest k*dx over q = h/dx: the best q, "
                    "k*dx, PPW and neighbours, and the robustness band of q (k*dx within `band` percent of the "
                    "best). Table ranking: criterion, rank, kernel, q, kstar_dx, ppw, neighbours, band_q_min, "
                    "band_q_max, note; with `curves` every sweep's points too",
                    {}};
    auto add = [&](FieldInfo info, auto member) { t.fields.push_back(bind<R>(std::move(info), member)); };
    add(
        {.name = "kernels",
         .help = "kernels to rank, comma-separated: built-in names and kernel files *.json (refused unless designed "
                 "for the lattice)",
         .range = "built-in names and kernel files",
         .default_note = "every built-in kernel but cubic_eq4 (the paper's mis-normalised Eq. 4)"},
        [](auto& r) -> auto& { return r.kernels; });
    add(
        {.name = "kernel_dir",
         .help = "also rank every *.json kernel file in this directory designed for the lattice (swept over q like "
                 "the others; the curves give its design q); the others are skipped and listed (JSON "
                 "skipped_kernels, one warning line)",
         .range = "a directory",
         .default_note = "none"},
        [](auto& r) -> auto& { return r.kernel_dir; });
    add(
        dim_option("2, or the dimension of `lattice`"), [](auto& r) -> auto& { return r.dim; });
    add(
        lattice_option("line|square|cubic by `dim`"), [](auto& r) -> auto& { return r.lattice; });
    add(
        {.name = "criteria",
         .help = "criteria, comma-separated, each ranked on its own: abs |kbar dx - k dx| <= tol (Tam & Webb), "
                 "phase |kbar/k - 1| <= tol (phase error over a distance: time-domain runs), group |d kbar/dk - 1| "
                 "<= tol (a pulse's envelope speed)",
         .range = "abs, phase, group",
         .choices = {"abs", "phase", "group"}},
        [](auto& r) -> auto& { return r.criteria; });
    add(
        {.name = "tol", .help = "tolerance of every criterion", .range = "> 0"},
        [](auto& r) -> auto& { return r.tol; });
    add(
        form_option("acoustic"), [](auto& r) -> auto& { return r.form; });
    add(
        correction_option(), [](auto& r) -> auto& { return r.correction; });
    add(
        {.name = "all_directions",
         .help = "the minimum of k*dx over all wave directions at every q (off: along x only)",
         .range = "a flag",
         .default_note = "on",
         .negated = true},
        [](auto& r) -> auto& { return r.all_directions; });
    add(
        {.name = "q_min",
         .help = "first q (q values <= 1/kappa, no neighbour in the support, are skipped per kernel)",
         .range = "in (0, 20]"},
        [](auto& r) -> auto& { return r.q_min; });
    add(
        {.name = "q_max", .help = "last q", .range = "finite, >= `q_min` and <= 20"},
        [](auto& r) -> auto& { return r.q_max; });
    add(
        {.name = "q_step", .help = "q step; at most 1e7 points", .range = "> 0"},
        [](auto& r) -> auto& { return r.q_step; });
    add(
        {.name = "min_neighbours",
         .help = "leave out the q values with fewer neighbours inside the support (the particle itself excluded)",
         .range = "an integer in 0..1000000"},
        [](auto& r) -> auto& { return r.min_neighbours; });
    add(
        {.name = "band",
         .help = "robustness band: the q values around the best where k*dx stays within this percentage of its best",
         .range = "a percentage in (0, 100)"},
        [](auto& r) -> auto& { return r.band; });
    add(
        {.name = "threads",
         .help = "worker threads, 0 = all cores (the result does not depend on it)",
         .range = "an integer in 0..1024"},
        [](auto& r) -> auto& { return r.threads; });
    add(
        {.name = "curves",
         .help = "add the member curves: every sweep's q, kstar_dx and neighbours (for a figure; JSON is the format "
                 "that suits it)",
         .range = "a flag"},
        [](auto& r) -> auto& { return r.curves; });
    add(
        quiet_option(), [](auto& r) -> auto& { return r.quiet; });
    return t;
  }();
  return tbl;
}

}  // namespace sphdrp::api
