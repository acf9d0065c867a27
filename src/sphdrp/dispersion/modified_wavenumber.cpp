#include "sphdrp/dispersion/modified_wavenumber.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"

namespace sphdrp {
namespace {

// sinc(u) = sin(u)/u and its derivative, stable for small u (series to u^6).
double sinc(double u) {
  if (std::abs(u) < 1e-3) {
    const double u2 = u * u;
    return 1.0 - u2 / 6.0 + u2 * u2 / 120.0;
  }
  return std::sin(u) / u;
}
double sinc_derivative(double u) {
  if (std::abs(u) < 1e-3) {
    const double u2 = u * u;
    return -u / 3.0 + u * u2 / 30.0;
  }
  return (u * std::cos(u) - std::sin(u)) / (u * u);
}

bool near_integer(double v) { return std::abs(v - std::round(v)) <= 1e-9; }

}  // namespace

SymbolForm parse_form(const std::string& name) {
  if (name == "directional") return SymbolForm::directional;
  if (name == "acoustic") return SymbolForm::acoustic;
  throw invalid_input("form", fmt::format("unknown '{}'; valid: directional, acoustic", name));
}

std::string to_string(SymbolForm f) { return f == SymbolForm::directional ? "directional" : "acoustic"; }

Vec3 direction_vector(double theta_deg, double elevation_deg) {
  if (!std::isfinite(theta_deg)) throw invalid_input("theta", "must be a finite angle in degrees");
  if (!std::isfinite(elevation_deg)) throw invalid_input("elevation", "must be a finite angle in degrees");
  // Reduced to one turn first (exactly: fmod is exact), so that a huge finite angle is that
  // direction, not an overflow to inf in the conversion to radians and a NaN vector.
  const double t = std::fmod(theta_deg, 360.0) * pi / 180.0, e = std::fmod(elevation_deg, 360.0) * pi / 180.0;
  Vec3 v{std::cos(e) * std::cos(t), std::cos(e) * std::sin(t), std::sin(e)};
  // Snap round-off so that axis directions give exact integer projections.
  for (double& c : v)
    if (std::abs(c) < 1e-15) c = 0.0;
  return v;
}

ModifiedWavenumber::ModifiedWavenumber(const GradientOperator& op, const Vec3& e, SymbolForm form,
                                       PhaseEvaluation evaluation)
    : form_(form), dim_(op.dim) {
  const double en = norm(e);
  if (!(en > 0.0)) throw invalid_input("", "direction: zero vector");
  const Vec3 u{e[0] / en, e[1] / en, e[2] / en};
  // Collect (s, C) for s > 0; the pair (-o, -w) contributes the same term, so double it.
  struct Term {
    double s;
    Vec3 c;
    Vec3 o;  ///< the offset (the first one of a merged term: all share s)
  };
  std::vector<Term> raw;
  raw.reserve(op.offsets.size());
  bool all_integer = true;
  for (std::size_t j = 0; j < op.offsets.size(); ++j) {
    const double s = dot(u, op.offsets[j]);
    if (s <= 1e-12) continue;  // s < 0 is the mirrored partner; s = 0 contributes sin(0) = 0
    raw.push_back({s, op.weights[j], op.offsets[j]});
    if (std::abs(s - std::round(s)) > 1e-12) all_integer = false;
  }
  integer_ = all_integer;
  if (integer_) {
    int smax = 0;
    for (const auto& t : raw) smax = std::max(smax, static_cast<int>(std::lround(t.s)));
    dense_cv_.assign(static_cast<std::size_t>(smax), Vec3{});
    for (const auto& t : raw) {
      auto& c = dense_cv_[static_cast<std::size_t>(std::lround(t.s)) - 1];
      for (int a = 0; a < 3; ++a) c[a] += 2.0 * t.c[a];
    }
    for (int m = 0; m < smax; ++m) {
      s_.push_back(m + 1);
      cv_.push_back(dense_cv_[static_cast<std::size_t>(m)]);
    }
  } else {
    std::sort(raw.begin(), raw.end(), [](const Term& a, const Term& b) { return a.s < b.s; });
    std::vector<Vec3> rep;  // an offset of each merged term
    for (const auto& t : raw) {
      if (!s_.empty() && std::abs(t.s - s_.back()) <= 1e-12 * std::max(1.0, t.s)) {
        for (int a = 0; a < 3; ++a) cv_.back()[a] += 2.0 * t.c[a];
      } else {
        s_.push_back(t.s);
        cv_.push_back({2.0 * t.c[0], 2.0 * t.c[1], 2.0 * t.c[2]});
        rep.push_back(t.o);
      }
    }
    if (evaluation == PhaseEvaluation::fast) plan_phasors(rep, u);
  }
  c_.resize(s_.size());
  for (std::size_t m = 0; m < s_.size(); ++m) c_[m] = dot(u, cv_[m]);
  for (std::size_t m = 0; m < s_.size(); ++m) {
    const double mag = form_ == SymbolForm::directional ? std::abs(c_[m]) : norm(cv_[m]);
    double p = 1.0;
    for (int n = 0; n < 4; ++n) {
      bounds_[n] += mag * p;
      p *= s_[m];
    }
  }
}

ModifiedWavenumber::ModifiedWavenumber(std::vector<double> frequencies, std::vector<double> coefficients)
    : form_(SymbolForm::directional), dim_(0), s_(std::move(frequencies)), c_(std::move(coefficients)) {
  if (s_.size() != c_.size())
    throw invalid_input("", fmt::format("coefficients: {} values for {} frequencies", c_.size(), s_.size()));
  integer_ = true;
  for (std::size_t m = 0; m < s_.size(); ++m) {
    if (!std::isfinite(s_[m]) || !(s_[m] > 0.0) || (m > 0 && !(s_[m] > s_[m - 1])))
      throw invalid_input("", fmt::format("frequencies: {} at index {} must be finite, > 0 and ascending", s_[m], m));
    // The recurrence paths need the harmonics 1, 2, ..., n in order.
    if (std::abs(s_[m] - static_cast<double>(m + 1)) > 1e-12) integer_ = false;
  }
  for (std::size_t m = 0; m < s_.size(); ++m) {
    double p = 1.0;
    for (int n = 0; n < 4; ++n) {
      bounds_[n] += std::abs(c_[m]) * p;
      p *= s_[m];
    }
  }
}

void ModifiedWavenumber::plan_phasors(const std::vector<Vec3>& offsets, const Vec3& u) {
  // The basis whose integer combinations the offsets are: the unit axes, else hex's.
  const double h = std::sqrt(3.0) / 2.0;
  const std::array<std::array<Vec3, 3>, 2> bases{
      {{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}, {Vec3{1, 0, 0}, Vec3{0.5, h, 0}, Vec3{0, 0, 1}}}};
  for (std::size_t b = 0; b < bases.size(); ++b) {
    std::vector<int> n;
    n.reserve(3 * offsets.size());
    bool fits = true;
    for (const Vec3& o : offsets) {
      // Coordinates in the basis (both bases are upper triangular in (x, y)).
      const double c1 = b == 0 ? o[1] : o[1] / h;
      const double c0 = b == 0 ? o[0] : o[0] - 0.5 * c1;
      const double c2 = o[2];
      if (!near_integer(c0) || !near_integer(c1) || !near_integer(c2)) {
        fits = false;
        break;
      }
      for (double c : {c0, c1, c2}) n.push_back(static_cast<int>(std::lround(c)));
    }
    if (!fits) continue;
    phasor_axes_ = 3;
    for (int a = 0; a < 3; ++a) {
      phasor_t_[a] = dot(u, bases[b][a]);
      int r = 0;
      for (std::size_t m = 0; m < offsets.size(); ++m) r = std::max(r, std::abs(n[3 * m + a]));
      phasor_r_[a] = r;
    }
    for (std::size_t m = 0; m < offsets.size(); ++m)
      for (int a = 0; a < 3; ++a) n[3 * m + a] += phasor_r_[a];
    phasor_n_ = std::move(n);
    return;
  }
}

ModifiedWavenumber::Phases ModifiedWavenumber::phases(double x) const {
  thread_local std::vector<double> sn, cs, tr, ti;
  const std::size_t m_count = s_.size();
  if (sn.size() < m_count) {
    sn.resize(m_count);
    cs.resize(m_count);
  }
  if (phasor_axes_ == 0) {
    for (std::size_t m = 0; m < m_count; ++m) {
      sn[m] = std::sin(s_[m] * x);
      cs[m] = std::cos(s_[m] * x);
    }
    return {sn.data(), cs.data()};
  }
  // Per axis a table of exp(i n t x), n = -r..r, at offset[a] + n + r.
  std::array<std::size_t, 3> offset{};
  std::size_t total = 0;
  for (int a = 0; a < 3; ++a) {
    offset[a] = total;
    total += 2 * static_cast<std::size_t>(phasor_r_[a]) + 1;
  }
  if (tr.size() < total) {
    tr.resize(total);
    ti.resize(total);
  }
  for (int a = 0; a < 3; ++a) {
    const int r = phasor_r_[a];
    double* pr = tr.data() + offset[a] + r;
    double* pi_ = ti.data() + offset[a] + r;
    const double t = phasor_t_[a] * x;
    const double c1 = std::cos(t), s1 = std::sin(t);
    pr[0] = 1.0;
    pi_[0] = 0.0;
    for (int n = 1; n <= r; ++n) {
      if (n % 16 == 0) {
        pr[n] = std::cos(n * t);
        pi_[n] = std::sin(n * t);
      } else {
        pr[n] = pr[n - 1] * c1 - pi_[n - 1] * s1;
        pi_[n] = pi_[n - 1] * c1 + pr[n - 1] * s1;
      }
      pr[-n] = pr[n];
      pi_[-n] = -pi_[n];
    }
  }
  const double* r0 = tr.data() + offset[0];
  const double* i0 = ti.data() + offset[0];
  const double* r1 = tr.data() + offset[1];
  const double* i1 = ti.data() + offset[1];
  const double* r2 = tr.data() + offset[2];
  const double* i2 = ti.data() + offset[2];
  const int* n = phasor_n_.data();
  for (std::size_t m = 0; m < m_count; ++m, n += 3) {
    const double ar = r0[n[0]], ai = i0[n[0]], br = r1[n[1]], bi = i1[n[1]], cr = r2[n[2]], ci = i2[n[2]];
    const double pr = ar * br - ai * bi, pi_ = ar * bi + ai * br;
    cs[m] = pr * cr - pi_ * ci;
    sn[m] = pr * ci + pi_ * cr;
  }
  return {sn.data(), cs.data()};
}

std::array<double, 3> ModifiedWavenumber::jet(double x) const {
  if (form_ == SymbolForm::directional) {
    // kbar = sum c_m sin(s_m x), kbar' = sum c_m s_m cos(s_m x), kbar'' = -sum c_m s_m^2 sin(s_m x).
    double k = 0.0, dk = 0.0, d2k = 0.0;
    if (integer_) {
      const double c1 = std::cos(x), s1 = std::sin(x);
      double cm = 1.0, sm = 0.0;
      for (std::size_t m = 0; m < c_.size(); ++m) {
        const double cn = cm * c1 - sm * s1;
        sm = sm * c1 + cm * s1;
        cm = cn;
        const double f = static_cast<double>(m + 1), cf = c_[m] * f;
        k += c_[m] * sm;
        dk += cf * cm;
        d2k -= cf * f * sm;
      }
    } else {
      const Phases p = phases(x);
      for (std::size_t m = 0; m < s_.size(); ++m) {
        const double sn = p.sn[m], cs = p.cs[m], cf = c_[m] * s_[m];
        k += c_[m] * sn;
        dk += cf * cs;
        d2k -= cf * s_[m] * sn;
      }
    }
    return {k, dk, d2k};
  }
  // Acoustic: |G|'' = (G.G'' + |G'|^2 - (G.G')^2 / |G|^2) / |G|.
  Vec3 g{}, dg{}, d2g{};
  const Phases p = phases(x);
  for (std::size_t m = 0; m < s_.size(); ++m) {
    const double sn = p.sn[m], cs = p.cs[m];
    for (int a = 0; a < 3; ++a) {
      g[a] += cv_[m][a] * sn;
      dg[a] += cv_[m][a] * s_[m] * cs;
      d2g[a] -= cv_[m][a] * s_[m] * s_[m] * sn;
    }
  }
  const double n = norm(g);
  if (n == 0.0) return {0.0, x == 0.0 ? small_k_slope() : 0.0, 0.0};
  const double gdg = dot(g, dg);
  return {n, gdg / n, (dot(g, d2g) + dot(dg, dg) - gdg * gdg / (n * n)) / n};
}

void ModifiedWavenumber::vector_at(double x, Vec3& g, Vec3& dg) const {
  g = {0, 0, 0};
  dg = {0, 0, 0};
  if (integer_) {
    const double c1 = std::cos(x), s1 = std::sin(x);
    double cm = 1.0, sm = 0.0;
    for (std::size_t m = 0; m < dense_cv_.size(); ++m) {
      const double cn = cm * c1 - sm * s1;
      sm = sm * c1 + cm * s1;
      cm = cn;
      const double fm = static_cast<double>(m + 1);
      for (int a = 0; a < 3; ++a) {
        g[a] += dense_cv_[m][a] * sm;
        dg[a] += dense_cv_[m][a] * fm * cm;
      }
    }
    return;
  }
  const Phases p = phases(x);
  for (std::size_t m = 0; m < s_.size(); ++m) {
    const double sn = p.sn[m], cs = p.cs[m];
    for (int a = 0; a < 3; ++a) {
      g[a] += cv_[m][a] * sn;
      dg[a] += cv_[m][a] * s_[m] * cs;
    }
  }
}

ComplexSymbolValue ModifiedWavenumber::at(std::complex<double> z) const {
  if (form_ != SymbolForm::directional)
    throw invalid_input("form", "the symbol continues to a complex k dx in the directional form only");
  ComplexSymbolValue v{0.0, 0.0};
  for (std::size_t m = 0; m < s_.size(); ++m) {
    v.kbar += c_[m] * std::sin(s_[m] * z);
    v.dkbar += c_[m] * s_[m] * std::cos(s_[m] * z);
  }
  return v;
}

SymbolValue ModifiedWavenumber::at(double x) const {
  if (form_ == SymbolForm::directional) {
    double k = 0.0, dk = 0.0;
    if (integer_) {
      const double c1 = std::cos(x), s1 = std::sin(x);
      double cm = 1.0, sm = 0.0;
      for (std::size_t m = 0; m < c_.size(); ++m) {
        const double cn = cm * c1 - sm * s1;
        sm = sm * c1 + cm * s1;
        cm = cn;
        k += c_[m] * sm;
        dk += c_[m] * static_cast<double>(m + 1) * cm;
      }
    } else {
      const Phases p = phases(x);
      for (std::size_t m = 0; m < s_.size(); ++m) {
        k += c_[m] * p.sn[m];
        dk += c_[m] * s_[m] * p.cs[m];
      }
    }
    return {k, dk};
  }
  Vec3 g, dg;
  vector_at(x, g, dg);
  const double n = norm(g);
  if (n == 0.0) return {0.0, x == 0.0 ? small_k_slope() : 0.0};
  return {n, dot(g, dg) / n};
}

double ModifiedWavenumber::small_k_slope() const {
  if (form_ == SymbolForm::directional) {
    double s = 0.0;
    for (std::size_t m = 0; m < s_.size(); ++m) s += c_[m] * s_[m];
    return s;
  }
  Vec3 g{};
  for (std::size_t m = 0; m < s_.size(); ++m)
    for (int a = 0; a < 3; ++a) g[a] += cv_[m][a] * s_[m];
  return norm(g);
}

double ModifiedWavenumber::phase_ratio(double x) const {
  if (x == 0.0) return small_k_slope();
  const Phases p = phases(x);
  // sinc(u) = sin(u)/u from the term's phase; below |u| = 0.25 (where the phasors' absolute
  // error would be amplified by 1/u) from its own sin or series.
  auto sinc_of = [&](std::size_t m) {
    const double u = s_[m] * x;
    return std::abs(u) < 0.25 ? sinc(u) : p.sn[m] / u;
  };
  if (form_ == SymbolForm::directional) {
    double r = 0.0;
    for (std::size_t m = 0; m < s_.size(); ++m) r += c_[m] * s_[m] * sinc_of(m);
    return r;
  }
  Vec3 g{};
  for (std::size_t m = 0; m < s_.size(); ++m) {
    const double f = s_[m] * sinc_of(m);
    for (int a = 0; a < 3; ++a) g[a] += cv_[m][a] * f;
  }
  return norm(g);
}

double ModifiedWavenumber::phase_ratio_derivative(double x) const {
  const Phases p = phases(x);
  // As phase_ratio: the phases where |u| >= 0.25, the term's own formula below.
  auto sinc_of = [&](std::size_t m) {
    const double u = s_[m] * x;
    return std::abs(u) < 0.25 ? sinc(u) : p.sn[m] / u;
  };
  auto sinc_derivative_of = [&](std::size_t m) {
    const double u = s_[m] * x;
    return std::abs(u) < 0.25 ? sinc_derivative(u) : (u * p.cs[m] - p.sn[m]) / (u * u);
  };
  if (form_ == SymbolForm::directional) {
    double r = 0.0;
    for (std::size_t m = 0; m < s_.size(); ++m) r += c_[m] * s_[m] * s_[m] * sinc_derivative_of(m);
    return r;
  }
  Vec3 g{}, dg{};
  for (std::size_t m = 0; m < s_.size(); ++m) {
    const double f = s_[m] * sinc_of(m), df = s_[m] * s_[m] * sinc_derivative_of(m);
    for (int a = 0; a < 3; ++a) {
      g[a] += cv_[m][a] * f;
      dg[a] += cv_[m][a] * df;
    }
  }
  const double n = norm(g);
  return n == 0.0 ? 0.0 : dot(g, dg) / n;
}

void ModifiedWavenumber::evaluate(std::span<const double> x, std::span<double> kbar, std::span<double> dkbar) const {
  if (kbar.size() != x.size() || dkbar.size() != x.size())
    throw invalid_input("", "evaluate: output spans must match the input size");
  const std::size_t n = x.size();
  // Uniform grid with integer harmonics in the directional form: rotate the phasors
  // exp(i m x) across samples by exp(i m dx) (re-seeded every 256 samples to bound drift).
  bool uniform = n > 8 && integer_ && form_ == SymbolForm::directional;
  const double step = n > 1 ? x[1] - x[0] : 0.0;
  if (uniform)
    for (std::size_t i = 1; i < n && uniform; ++i)
      uniform = std::abs((x[i] - x[i - 1]) - step) <= 1e-12 * std::max(1.0, std::abs(x[i]));
  if (!uniform) {
    for (std::size_t i = 0; i < n; ++i) {
      const SymbolValue v = at(x[i]);
      kbar[i] = v.kbar;
      dkbar[i] = v.dkbar;
    }
    return;
  }
  // Lanes: L consecutive samples advance together, each phasor rotated by exp(i m L step), so
  // the L accumulations per term are independent (and vectorise); per sample and term that is
  // two multiply-adds for kbar, dkbar and one complex multiply for the rotation.
  // Every `reseed` samples the phasors restart from exp(i x) and exp(i L step) computed
  // directly (harmonics by repeated multiplication, error ~ m ulp), which bounds the drift.
  // L = 4 lanes held as two pairs of a GNU vector type (GCC and Clang) that maps onto one SSE2
  // register, so the loop vectorises on any x86-64 without -march flags.
  constexpr std::size_t L = 4;
  using Pair = double __attribute__((vector_size(2 * sizeof(double))));
  constexpr std::size_t reseed = 256;      // a multiple of L
  const std::size_t M = c_.size();         // integer case: c_[m] belongs to harmonic m + 1
  std::vector<Pair> zr(2 * M), zi(2 * M);  // lanes 0,1 at 2m and lanes 2,3 at 2m + 1
  std::vector<double> rr(M), ri(M), cd(M);
  for (std::size_t m = 0; m < M; ++m) cd[m] = c_[m] * static_cast<double>(m + 1);
  for (std::size_t i0 = 0; i0 < n; i0 += L) {
    if (i0 % reseed == 0) {
      for (std::size_t j = 0; j < L; ++j) {
        const double xj = i0 + j < n ? x[i0 + j] : x[i0] + static_cast<double>(j) * step;
        const double c1 = std::cos(xj), s1 = std::sin(xj);
        double re = 1.0, im = 0.0;
        for (std::size_t m = 0; m < M; ++m) {
          const double nr = re * c1 - im * s1;
          im = im * c1 + re * s1;
          re = nr;
          zr[2 * m + j / 2][j % 2] = re;
          zi[2 * m + j / 2][j % 2] = im;
        }
      }
      const double cl = std::cos(static_cast<double>(L) * step), sl = std::sin(static_cast<double>(L) * step);
      double re = 1.0, im = 0.0;
      for (std::size_t m = 0; m < M; ++m) {
        const double nr = re * cl - im * sl;
        im = im * cl + re * sl;
        re = nr;
        rr[m] = re;
        ri[m] = im;
      }
    }
    Pair k0 = {0.0, 0.0}, k1 = {0.0, 0.0}, d0 = {0.0, 0.0}, d1 = {0.0, 0.0};
    for (std::size_t m = 0; m < M; ++m) {
      const Pair a0 = zr[2 * m], b0 = zi[2 * m], a1 = zr[2 * m + 1], b1 = zi[2 * m + 1];
      const double cm = c_[m], cdm = cd[m], wr = rr[m], wi = ri[m];
      k0 += cm * b0;
      k1 += cm * b1;
      d0 += cdm * a0;
      d1 += cdm * a1;
      zr[2 * m] = a0 * wr - b0 * wi;
      zi[2 * m] = b0 * wr + a0 * wi;
      zr[2 * m + 1] = a1 * wr - b1 * wi;
      zi[2 * m + 1] = b1 * wr + a1 * wi;
    }
    const double k[L] = {k0[0], k0[1], k1[0], k1[1]}, dk[L] = {d0[0], d0[1], d1[0], d1[1]};
    for (std::size_t j = 0; j < L && i0 + j < n; ++j) {
      kbar[i0 + j] = k[j];
      dkbar[i0 + j] = dk[j];
    }
  }
}

}  // namespace sphdrp
