#include "sphdrp/dispersion/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "sphdrp/common/errors.hpp"
#include "sphdrp/common/limits.hpp"
#include "sphdrp/common/progress.hpp"

namespace sphdrp {
namespace {

// The directional symbol of the plain SPH gradient along e, prepared once per sweep when every
// projection s_j = u.o_j (u = e/|e|) of the neighbour list is an integer (the line, and the
// axes of the square and cubic lattices). Since w_j = f(r_j) o_j with
// f(r) = -V sigma_d / q^(d+1) w'(r/q) / r (gradient_operator.hpp), the coefficient of
// sin(m x) is (modified_wavenumber.hpp)
//   c_m(q) = 2 sum_{j: s_j = m, r_j < kappa q} f(r_j) s_j
//          = 2 sum_{distinct r < kappa q} f(r) weight(r, m),  weight(r, m) = sum_{r_j = r, s_j = m} s_j,
// so each q costs one kernel derivative per distinct radius and one multiply-add per
// (radius, harmonic) pair, with no operator, no sort and no per-neighbour rounding; the
// result equals ModifiedWavenumber(sph_gradient(...), e, directional) up to the order of the
// additions.
struct AxisSeries {
  std::vector<double> radius;         ///< distinct r of neighbours with s_j > 0, ascending
  std::vector<double> inv_radius;     ///< 1 / r (multiplications instead of divisions per q)
  std::vector<std::size_t> first;     ///< terms of radius i: [first[i], first[i + 1])
  std::vector<std::size_t> harmonic;  ///< m - 1
  std::vector<double> weight;         ///< sum of s_j over the neighbours at that radius and m
  std::vector<std::size_t> top;       ///< the largest m at radius i
  std::size_t harmonics = 0;
};

// Empty (radius.empty()) when some projection is not an integer: the sweep then builds each
// operator. Projections and the integer test follow ModifiedWavenumber's constructor.
AxisSeries axis_series(const std::vector<Offset>& neighbours, const Vec3& e) {
  AxisSeries a;
  const double en = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  if (!(en > 0.0)) return a;
  const Vec3 u{e[0] / en, e[1] / en, e[2] / en};
  for (const Offset& o : neighbours) {
    const double s = u[0] * o.x[0] + u[1] * o.x[1] + u[2] * o.x[2];
    if (s <= 1e-12) continue;
    if (std::abs(s - std::round(s)) > 1e-12) return {};
    const auto h = static_cast<std::size_t>(std::lround(s)) - 1;
    if (a.radius.empty() || o.r != a.radius.back()) {
      a.radius.push_back(o.r);
      a.inv_radius.push_back(1.0 / o.r);
      a.first.push_back(a.harmonic.size());
    }
    std::size_t t = a.first.back();
    while (t < a.harmonic.size() && a.harmonic[t] != h) ++t;
    if (t == a.harmonic.size()) {
      a.harmonic.push_back(h);
      a.weight.push_back(0.0);
    }
    a.weight[t] += s;
    a.harmonics = std::max(a.harmonics, h + 1);
  }
  a.first.push_back(a.harmonic.size());
  for (std::size_t i = 0; i + 1 < a.first.size(); ++i) {
    std::size_t top = 0;
    for (std::size_t t = a.first[i]; t < a.first[i + 1]; ++t) top = std::max(top, a.harmonic[t] + 1);
    a.top.push_back(top);
  }
  return a;
}

// The symbol at h = q dx from the prepared series; nullopt-like empty coefficients when no
// neighbour contributes (the caller then lets sph_gradient report it).
std::vector<double> axis_coefficients(const AxisSeries& a, const Kernel& kernel, double q, int dim,
                                      double volume_sigma) {
  const double radius = kernel.support_radius(q);
  double qpow = q;  // q^(d+1)
  for (int i = 0; i < dim; ++i) qpow *= q;
  const double scale = volume_sigma / qpow, inv_q = 1.0 / q;
  std::vector<double> c(a.harmonics, 0.0);
  double* cm = c.data();
  const double* rad = a.radius.data();
  const double* inv_rad = a.inv_radius.data();
  const std::size_t* first = a.first.data();
  const std::size_t* harmonic = a.harmonic.data();
  const double* weight = a.weight.data();
  const std::size_t nr = a.radius.size();
  std::size_t used = 0;
  for (std::size_t i = 0; i < nr && rad[i] < radius; ++i) {
    const double dw = kernel.dwdq(rad[i] * inv_q, dim);
    if (dw == 0.0) continue;
    const double f2 = -2.0 * scale * dw * inv_rad[i];
    const std::size_t end = first[i + 1];
    for (std::size_t t = first[i]; t < end; ++t) cm[harmonic[t]] += f2 * weight[t];
    used = std::max(used, a.top[i]);
  }
  c.resize(used);
  return c;
}

}  // namespace

std::vector<double> sweep_grid(double q_min, double q_max, double q_step) {
  require_finite_positive("q_min", q_min);
  require_q("q_min", q_min);
  if (!std::isfinite(q_max) || !(q_max >= q_min))
    throw invalid_input("q_max", fmt::format("{} must be finite and >= `q_min` {}", q_max, q_min));
  require_q("q_max", q_max);
  require_finite_positive("q_step", q_step);
  const double count = std::floor((q_max - q_min) / q_step + 1e-9) + 1.0;
  if (count > 1e7)
    throw invalid_input(
        "q_step",
        fmt::format("the sweep has {:.0f} points; at most 1e7 are allowed (raise `q_step` or narrow the range)",
                    count));
  std::vector<double> qs(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < qs.size(); ++i) qs[i] = q_min + static_cast<double>(i) * q_step;
  return qs;
}

SweepResult sweep(const Kernel& kernel, const Lattice& lattice, const SweepSettings& st) {
  validate(st.deviation);
  if (!kernel.supports_dim(lattice.dim()))
    throw invalid_input("kernel", fmt::format("'{}' is not defined in {}D", kernel.name(), lattice.dim()));
  std::vector<double> qs = sweep_grid(st.q_min, st.q_max, st.q_step);
  const double q_floor = 1.0 / kernel.support_factor();
  qs.erase(std::remove_if(qs.begin(), qs.end(), [&](double q) { return q <= q_floor * (1.0 + 1e-15); }), qs.end());
  // One neighbour list for the largest support; every q takes its prefix.
  const std::vector<Offset> neighbours =
      qs.empty() ? std::vector<Offset>{} : lattice.neighbours(kernel.support_radius(qs.back()) * (1.0 + 1e-12));

  // Fast path (plain operator, directional form, one direction with integer projections).
  const AxisSeries axis = st.correction == Correction::none && st.form == SymbolForm::directional &&
                                  !st.all_directions && !neighbours.empty()
                              ? axis_series(neighbours, st.direction)
                              : AxisSeries{};
  const double volume_sigma = lattice.particle_volume() * kernel.sigma(lattice.dim());
  std::vector<double> harmonics(axis.harmonics);
  for (std::size_t m = 0; m < harmonics.size(); ++m) harmonics[m] = static_cast<double>(m + 1);

  SweepResult result;
  result.points.resize(qs.size());
  unsigned threads = st.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : st.threads;
  // At least 16 q values per thread (1 for all directions, where each costs milliseconds or more).
  const std::size_t per_thread = st.all_directions ? 1 : 16;
  threads = std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(1, qs.size() / per_thread)));

  // q values done, counted by every thread; reported from this one (after each of its
  // points and once the workers have joined).
  ProgressMeter meter(st.progress, "sweep", "q values", static_cast<long long>(qs.size()));
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](std::size_t begin, std::size_t end) {
    try {
      for (std::size_t i = begin; i < end; ++i) {
        const double q = qs[i];
        SweepPoint& sp = result.points[i];
        sp.q = q;
        const double radius = kernel.support_radius(q);
        sp.neighbours = static_cast<int>(std::lower_bound(neighbours.begin(), neighbours.end(), radius,
                                                          [](const Offset& o, double r) { return o.r < r; }) -
                                         neighbours.begin());
        std::vector<double> c;
        if (!axis.radius.empty()) c = axis_coefficients(axis, kernel, q, lattice.dim(), volume_sigma);
        if (!c.empty()) {
          std::vector<double> s(harmonics.begin(), harmonics.begin() + static_cast<std::ptrdiff_t>(c.size()));
          const ModifiedWavenumber mw(std::move(s), std::move(c));
          sp.point = deviating_point(mw, st.deviation);
          meter.advance();
          continue;
        }
        const GradientOperator op = with_correction(sph_gradient(kernel, q, lattice, &neighbours), st.correction);
        if (st.all_directions) {
          const DirectionalMinimum m = deviating_point_all_directions(op, lattice, st.form, st.deviation);
          sp.point = m.point;
          sp.theta_deg = m.theta_deg;
        } else {
          sp.point = deviating_point(op, st.direction, st.form, st.deviation);
        }
        meter.advance();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  };
  // Blocks of q are handed out on demand, which balances the cost (it grows with q) and lets
  // the threads that do run take over the blocks of one the machine does not schedule.
  // Each point depends on its q alone, so the result does not depend on who computes it.
  // An all-directions point costs milliseconds to a second: one q per block, so that the
  // threads end together (a 3D sweep's last blocks are its costliest).
  std::vector<std::thread> pool;
  const std::size_t block = st.all_directions ? 1 : 32;
  std::atomic<std::size_t> next{0};
  auto drain = [&] {
    for (std::size_t b; (b = next.fetch_add(block)) < qs.size();) work(b, std::min(qs.size(), b + block));
  };
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(drain);
  drain();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  meter.finish();
  result.peaks = find_peaks(result.points, st.min_prominence);
  return result;
}

std::vector<SweepPeak> find_peaks(const std::vector<SweepPoint>& pts, double min_prominence) {
  std::vector<SweepPeak> peaks;
  const std::size_t n = pts.size();
  auto k = [&](std::size_t i) { return pts[i].point.kstar_dx; };
  for (std::size_t i = 0; i < n; ++i) {
    // A local maximum, plateaus reported at their first point.
    if (i > 0 && !(k(i) > k(i - 1))) continue;
    std::size_t j = i;
    while (j + 1 < n && k(j + 1) == k(i)) ++j;
    if (j + 1 < n && k(j + 1) > k(i)) continue;
    if (k(i) <= 0.0) continue;
    // Prominence: descend each side until a higher point (or the end); the key col is the
    // higher of the two minima.
    double left_min = k(i), right_min = k(i);
    bool left_higher = false, right_higher = false;
    for (std::size_t a = i; a-- > 0;) {
      if (k(a) > k(i)) {
        left_higher = true;
        break;
      }
      left_min = std::min(left_min, k(a));
    }
    for (std::size_t b = j + 1; b < n; ++b) {
      if (k(b) > k(i)) {
        right_higher = true;
        break;
      }
      right_min = std::min(right_min, k(b));
    }
    double col;
    if (left_higher && right_higher)
      col = std::max(left_min, right_min);
    else if (left_higher)
      col = left_min;
    else if (right_higher)
      col = right_min;
    else
      col = std::min(left_min, right_min);  // the global maximum
    const double prom = k(i) - col;
    if (prom >= min_prominence) peaks.push_back({pts[i].q, k(i), pts[i].point.ppw, prom});
  }
  return peaks;
}

}  // namespace sphdrp
