// The support radius of a design: the lattice shells a radius holds (design.hpp), the warning
// for a radius that adds none over a smaller one, the criterion note, and the target-PPW search
// (design_kernel with `target_ppw`): one design per shell radius, smallest first, until the
// measured k*dx reaches 2 pi / P.
#include "sphdrp/design/radius_search.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/design/design.hpp"

namespace sphdrp::design {

namespace {

// Distinct neighbour distances of `lattice` below `radius`, increasing (the groups of
// design_problem.cpp, by the same relative tolerance).
std::vector<double> lattice_distances_below(const Lattice& lattice, double radius) {
  std::vector<double> out;
  for (const Offset& o : lattice.neighbours(radius))
    if (out.empty() || std::abs(o.r - out.back()) > 1e-9 * o.r) out.push_back(o.r);
  return out;
}

// The first lattice distance above r (the next shell is within 1 dx on every lattice).
double next_lattice_distance(const Lattice& lattice, double r) {
  for (double d : lattice_distances_below(lattice, r + 1.01))
    if (d > r * (1.0 + 1e-9)) return d;
  throw computation_error(
      fmt::format("design: no lattice distance in ({}, {}] on the {} lattice", r, r + 1.01, lattice.name()));
}

// A radius as written in lines: shortest form of a value rounded to 1e-3 (shell_radius), up to
// 4 significant digits for a lattice distance.
std::string radius_text(double r) { return fmt::format("{:.4g}", r); }

// Harmonics of the symbol along the x axis of the square and cubic lattices: the x projections
// m of the neighbours are the integers 1 .. ceil(R) - 1, so Ghat(k e_x) dx = sum_m c_m sin(m k dx)
// whatever the other shells, a consistent sine series of those harmonics. Its k*dx cannot
// exceed the best such series, which the line lattice's design at R = m + 0.1 finds (its
// variables are the c_m themselves); the design's k*dx, the minimum over directions, is at most
// the axis value. 0 on the line (harmonics are its shells) and the hexagonal lattice.
int axis_harmonics(const Lattice& lattice, double radius) {
  if (lattice.kind() != LatticeKind::square && lattice.kind() != LatticeKind::cubic) return 0;
  return static_cast<int>(std::ceil(radius)) - 1;
}

// The line design with `harmonics` harmonics, without the constraints that only lower it
// (nonneg, max_symbol_norm: dropping them keeps it an upper bound); empty if it fails.
std::optional<double> line_bound(const DesignRequest& request, int harmonics) {
  DesignRequest line = request;
  line.lattice = LatticeKind::line;
  line.target_ppw.reset();
  line.radius = harmonics + 0.1;
  line.q.reset();
  line.directions = 0;
  line.nonneg = false;
  line.max_symbol_norm.reset();
  line.progress = {};
  line.ticks = {};
  try {
    validate(line);
    return detail::design_at_radius(line).file.achieved.kstar_dx;
  } catch (const computation_error&) {
    return std::nullopt;
  }
}

// The slack on the line bound: the line design is a numerical optimum with the surrogate's 3 %
// margin (within 0.3 % of the exact best 3-harmonic series under abs 0.005); a radius is skipped
// only when even 1.02 times the bound is short of the target.
constexpr double axis_bound_slack = 1.02;

}  // namespace

double shell_radius(const Lattice& lattice, double r) {
  const double gap = next_lattice_distance(lattice, r) - r;
  return std::round((r + (gap > 0.12 ? 0.1 : 0.5 * gap)) * 1000.0) / 1000.0;
}

std::vector<double> shell_radii(const Lattice& lattice, double max_radius) {
  std::vector<double> out;
  for (double r : lattice_distances_below(lattice, max_radius)) {
    const double R = shell_radius(lattice, r);
    if (R <= max_radius) out.push_back(R);
  }
  return out;
}

Shells shells_within(const Lattice& lattice, double radius) {
  const std::vector<double> d = lattice_distances_below(lattice, radius);
  if (d.empty()) throw invalid_input("radius", fmt::format("{} holds no lattice neighbour", radius));
  Shells s;
  s.count = static_cast<int>(d.size());
  s.last = d.back();
  s.next = next_lattice_distance(lattice, s.last);
  s.equivalent = shell_radius(lattice, s.last);
  return s;
}

std::string no_new_shell_warning(const DesignRequest& r) {
  // robust_q samples the supports R (1 +- DELTA), nonneg the shape between the shells: then the
  // radius matters beyond the shells it holds.
  if (r.target_ppw || r.robust_q) return {};
  const Lattice lattice(r.lattice);
  if (const int m = axis_harmonics(lattice, r.radius); m > 0 && r.radius > m + 0.1 + 1e-9) {
    const std::optional<double> b = line_bound(r, m);
    return fmt::format(
        "radius {} adds no axis harmonic over radius {}: along the x axis of the {} lattice the symbol is a sine "
        "series of the harmonics 1..{} for every R in ({}, {}], whatever the other shells, so k*dx cannot exceed what "
        "those harmonics reach on the line lattice{}; the next radius that adds one is above {} dx (e.g. {})",
        r.radius, m + 0.1, lattice.name(), m, m, m + 1,
        b ? fmt::format(" (k*dx = {:.4f}, PPW {:.3f})", *b, two_pi / *b) : std::string(), m + 1, m + 1.1);
  }
  if (r.nonneg) return {};  // nonneg constrains the shape between the shells too
  const Shells s = shells_within(lattice, r.radius);
  if (!(r.radius > s.equivalent + 1e-9)) return {};
  return fmt::format(
      "radius {} adds no lattice shell over radius {}: on the {} lattice both hold the same {} shells (the last at "
      "{} dx), hence the same lattice operator and k*dx; the next radius that adds a shell is above {} dx (e.g. {})",
      r.radius, s.equivalent, lattice.name(), s.count, radius_text(s.last), radius_text(s.next),
      shell_radius(lattice, s.next));
}

std::string criterion_note(const DesignRequest& r) {
  if (r.integrator)
    return fmt::format(
        "criterion: fully discrete ({} at C = {}): the phase speed of the scheme as marched in time is "
        "bounded, which is what a time-domain run at that time step sees",
        sphdrp::to_string(*r.integrator), *r.cfl);
  if (r.criterion == Criterion::phase)
    return fmt::format(
        "criterion phase: |kbar/k - 1| <= {} bounds the relative phase-speed error at every k dx up to k*dx, so a "
        "wave accumulates at most 2 pi {} rad per wavelength travelled; this suits time-domain runs (a fully discrete "
        "design, sphdrp design --integrator, also accounts for the time step)",
        r.tol, r.tol);
  return fmt::format(
      "criterion abs: |kbar dx - k dx| <= {} lets the relative phase-speed error reach {}/(k dx) ({:.2g} % at k dx = "
      "0.2), which the well-resolved waves that carry most of a pulse accumulate over distance (up to {} rad per dx "
      "travelled); for time-domain runs use criterion phase, which bounds |kbar/k - 1| (or a fully discrete design, "
      "sphdrp design --integrator)",
      r.tol, r.tol, 100.0 * r.tol / 0.2, r.tol);
}

namespace detail {

DesignResult design_for_target(const DesignRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  auto say = [&](const std::string& line) {
    if (request.progress) request.progress(line);
  };
  const Lattice lattice(request.lattice);
  const double P = *request.target_ppw;
  RadiusSearch rec;
  rec.target_ppw = P;
  rec.target_kstar_dx = two_pi / P;
  rec.max_radius = request.max_radius;
  const std::vector<double> radii = shell_radii(lattice, request.max_radius);
  if (radii.empty())
    throw invalid_input("max_radius", fmt::format("{} holds no lattice shell radius (the smallest is {} dx)",
                                                  request.max_radius, shell_radius(lattice, 1.0)));
  const std::string what =
      request.robust_q ? fmt::format("the band's minimum k*dx (q +-{})", *request.robust_q) : std::string("k*dx");
  const std::string criterion = request.integrator
                                    ? fmt::format("{} {} at C = {}{}", sphdrp::to_string(request.criterion),
                                                  request.tol, *request.cfl, request.accumulated ? ", accumulated" : "")
                                    : fmt::format("{} {}", sphdrp::to_string(request.criterion), request.tol);
  say(fmt::format(
      "design: target {} PPW ({} >= {:.4f}, {}) on the {} lattice: one design per lattice shell, smallest radius "
      "first, {} radii up to max radius {} dx",
      P, what, rec.target_kstar_dx, criterion, lattice.name(), radii.size(), request.max_radius));
  const std::string note = criterion_note(request);
  say("design: note: " + note);

  double best_k = -1.0, best_bound = -1.0;
  std::size_t best_i = 0;
  std::map<int, std::optional<double>> bounds;  // axis harmonics -> the line design's k*dx
  for (std::size_t i = 0; i < radii.size(); ++i) {
    DesignRequest sub = request;
    sub.target_ppw.reset();
    sub.radius = radii[i];
    sub.q.reset();  // q = R/2 (kappa = 2)
    sub.progress = {};
    RadiusTrial t;
    t.radius = radii[i];
    const Shells sh = shells_within(lattice, t.radius);
    t.shells = sh.count;
    t.neighbours = static_cast<int>(lattice.neighbours(t.radius).size());
    const auto ti = std::chrono::steady_clock::now();
    const std::string head = fmt::format("design: radius {}/{}: R = {} dx ({} shell{}, {} neighbours)", i + 1,
                                         radii.size(), t.radius, t.shells, t.shells == 1 ? "" : "s", t.neighbours);
    if (const int m = axis_harmonics(lattice, t.radius); m > 0 && !request.robust_q) {
      if (!bounds.contains(m)) bounds[m] = line_bound(request, m);
      if (const std::optional<double> b = bounds[m]; b && *b * axis_bound_slack < rec.target_kstar_dx) {
        t.axis_bound_kstar_dx = *b;
        t.skipped = fmt::format(
            "along the x axis the symbol is a sine series of the harmonics 1..{} for every R in ({}, {}], and the line "
            "lattice's design with them reaches k*dx = {:.4f} (PPW {:.3f}), short of the target",
            m, m, m + 1, *b, two_pi / *b);
        t.elapsed_s = std::round(since(ti) * 1000.0) / 1000.0;
        rec.tried.push_back(t);
        best_bound = std::max(best_bound, *b);
        say(fmt::format("{}: skipped: {}", head, t.skipped));
        continue;
      }
    }
    std::optional<DesignResult> res;
    try {
      validate(sub);
      res.emplace(design_at_radius(sub));
    } catch (const computation_error& e) {  // e.g. a symbol bound that too few shells cannot meet
      t.failure = e.what();
    }
    t.elapsed_s = std::round(since(ti) * 1000.0) / 1000.0;
    if (!res) {
      rec.tried.push_back(t);
      say(fmt::format("{}: the design failed ({}), {:.1f} s", head, t.failure, t.elapsed_s));
      continue;
    }
    const KernelAchieved& a = res->file.achieved;
    const double k = a.robust_min_kstar_dx.value_or(a.kstar_dx);
    t.kstar_dx = k;
    rec.tried.push_back(t);
    const bool met = k >= rec.target_kstar_dx;
    say(fmt::format("{}: {} = {:.4f} (PPW {:.3f}){}, {:.1f} s", head, what, k, two_pi / k,
                    met ? ": meets the target" : "", t.elapsed_s));
    if (k > best_k) {
      best_k = k;
      best_i = i;
    }
    if (!met) continue;
    // Found: the file of this design, with the search and the notes.
    std::string previous = "it is the smallest shell radius";
    if (rec.tried.size() > 1) {
      const RadiusTrial& p = rec.tried[rec.tried.size() - 2];
      if (p.kstar_dx)
        previous = fmt::format("the previous shell radius {} dx reached PPW {:.3f}", p.radius, two_pi / *p.kstar_dx);
      else if (p.axis_bound_kstar_dx)
        previous = fmt::format(
            "the previous shell radius {} dx cannot reach it (its axis harmonics bound k*dx by {:.4f}, PPW {:.3f})",
            p.radius, *p.axis_bound_kstar_dx, two_pi / *p.axis_bound_kstar_dx);
      else
        previous = fmt::format("the design at the previous shell radius {} dx failed", p.radius);
    }
    const std::string chosen =
        fmt::format("radius {} dx chosen for {} PPW: {} neighbours ({} shell{}), {} = {:.4f} (PPW {:.3f}); {}",
                    t.radius, P, t.neighbours, t.shells, t.shells == 1 ? "" : "s", what, k, two_pi / k, previous);
    say("design: " + chosen);
    res->file.radius_search = std::move(rec);
    res->file.notes.push_back(chosen);
    res->file.notes.push_back(note);
    res->file.provenance.elapsed_s = std::round(since(t0) * 1000.0) / 1000.0;
    return std::move(*res);
  }
  if (best_k < 0.0 && best_bound > 0.0)
    throw invalid_input(
        "target_ppw",
        fmt::format("{} PPW (k*dx >= {:.4f}) cannot be reached at any shell radius up to `max_radius` {} dx ({} on "
                    "the {} lattice): the axis harmonics bound k*dx by {:.4f} (PPW {:.3f})",
                    P, rec.target_kstar_dx, request.max_radius, criterion, lattice.name(), best_bound,
                    two_pi / best_bound));
  if (best_k < 0.0)
    throw invalid_input("target_ppw", fmt::format("{}: no design succeeded at any shell radius up to `max_radius` {} "
                                                  "dx; the last failure: {}",
                                                  P, request.max_radius, rec.tried.back().failure));
  const RadiusTrial& b = rec.tried[best_i];
  throw invalid_input(
      "target_ppw",
      fmt::format("{} PPW (k*dx >= {:.4f}) is not reached at any shell radius up to `max_radius` {} dx ({} radii, {} "
                  "on the {} lattice): the best is PPW {:.3f} (k*dx = {:.4f}) at radius {} dx ({} neighbours)",
                  P, rec.target_kstar_dx, request.max_radius, radii.size(), criterion, lattice.name(), two_pi / best_k,
                  best_k, b.radius, b.neighbours));
}

}  // namespace detail

}  // namespace sphdrp::design
