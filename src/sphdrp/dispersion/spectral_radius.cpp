#include "sphdrp/dispersion/spectral_radius.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <fmt/format.h>

namespace sphdrp {
namespace {

constexpr double pi = 3.14159265358979323846;

using Key = std::tuple<long, long, long>;
using Mat = std::array<Vec3, 3>;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& v) { return std::sqrt(dot(v, v)); }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3 apply(const Mat& m, const Vec3& v) { return {dot(m[0], v), dot(m[1], v), dot(m[2], v)}; }

// Integer coordinates of an offset in the lattice basis (square, cubic: the axes; hexagonal:
// a1 = (1, 0), a2 = (1/2, sqrt(3)/2)). Throws if the offset is not a lattice vector.
Key lattice_key(const Vec3& o, LatticeKind kind) {
  double n[3] = {o[0], o[1], o[2]};
  if (kind == LatticeKind::hex) {
    n[1] = o[1] / (std::sqrt(3.0) / 2.0);
    n[0] = o[0] - 0.5 * n[1];
  }
  long r[3];
  for (int a = 0; a < 3; ++a) {
    r[a] = std::lround(n[a]);
    if (std::abs(n[a] - static_cast<double>(r[a])) > 1e-8)
      throw std::invalid_argument(fmt::format("operator: offset ({}, {}, {}) is not a vector of the {} lattice", o[0],
                                              o[1], o[2], Lattice(kind).name()));
  }
  return {r[0], r[1], r[2]};
}

bool positive_key(const Key& k) {
  const auto [a, b, c] = k;
  if (a != 0) return a > 0;
  if (b != 0) return b > 0;
  return c > 0;
}

struct Term {
  Vec3 o;
  Vec3 c; // 2 w: the pair (o, w), (-o, -w) merged
};

struct Symbol {
  std::vector<Term> terms;
  int dim = 0;
  [[nodiscard]] Vec3 at(const Vec3& k) const {
    Vec3 g{};
    for (const Term& t : terms) {
      const double s = std::sin(dot(k, t.o));
      for (int a = 0; a < 3; ++a) g[a] += t.c[a] * s;
    }
    return g;
  }
  [[nodiscard]] double norm2(const Vec3& k) const {
    const Vec3 g = at(k);
    return dot(g, g);
  }
};

// Whether w(P o) = P w(o) for every offset, P a generator of the lattice's point group.
bool invariant_under(const std::map<Key, Vec3>& weights, const GradientOperator& op, LatticeKind kind,
                     const std::vector<Mat>& generators, double tol) {
  for (const Mat& p : generators)
    for (std::size_t j = 0; j < op.offsets.size(); ++j) {
      const Vec3 target = apply(p, op.weights[j]);
      Key key;
      try {
        key = lattice_key(apply(p, op.offsets[j]), kind);
      } catch (const std::invalid_argument&) {
        return false;
      }
      const auto it = weights.find(key);
      const Vec3 have = it == weights.end() ? Vec3{} : it->second;
      if (norm(sub(have, target)) > tol) return false;
    }
  return true;
}

// Circumradius of the triangle (0, a, b): every point of the triangle lies within it of a vertex.
double circumradius(const Vec3& a, const Vec3& b) {
  const double la = norm(a), lb = norm(b), lc = norm(sub(a, b));
  const Vec3 cr{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  const double area2 = norm(cr); // twice the area
  return la * lb * lc / (2.0 * area2);
}

// Covering radius of a 2D grid whose cells are the parallelograms spanned by a and b.
double covering_radius_2d(const Vec3& a, const Vec3& b) {
  return std::max(circumradius(a, add(a, b)), circumradius(b, add(a, b)));
}

struct Domain {
  std::vector<Vec3> points;
  double spacing = 0.0;  // the largest step between neighbouring samples
  double covering = 0.0; // every point of the domain lies this close to a sample
};

// Samples of the scanned domain with k-spacing at most `h`.
Domain sample_domain(LatticeKind kind, bool wedge, double h) {
  Domain d;
  auto count = [](double length, double step) { return std::max(4, static_cast<int>(std::ceil(length / step))); };
  switch (kind) {
    case LatticeKind::line: {
      const int n = count(pi, h);
      const double s = pi / n;
      for (int i = 0; i <= n; ++i) d.points.push_back({i * s, 0, 0});
      d.spacing = s;
      d.covering = s / 2.0;
      return d;
    }
    case LatticeKind::square: {
      const int n = count(pi, h);
      const double s = pi / n;
      if (wedge) { // 0 <= ky <= kx <= pi
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= i; ++j) d.points.push_back({i * s, j * s, 0});
      } else { // kx in [0, pi], ky in [-pi, pi)
        for (int i = 0; i <= n; ++i)
          for (int j = -n; j < n; ++j) d.points.push_back({i * s, j * s, 0});
      }
      d.spacing = s;
      d.covering = s * std::sqrt(2.0) / 2.0;
      return d;
    }
    case LatticeKind::cubic: {
      const int n = count(pi, h);
      const double s = pi / n;
      if (wedge) { // 0 <= kz <= ky <= kx <= pi
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= i; ++j)
            for (int l = 0; l <= j; ++l) d.points.push_back({i * s, j * s, l * s});
      } else {
        for (int i = 0; i <= n; ++i)
          for (int j = -n; j < n; ++j)
            for (int l = -n; l < n; ++l) d.points.push_back({i * s, j * s, l * s});
      }
      d.spacing = s;
      d.covering = s * std::sqrt(3.0) / 2.0;
      return d;
    }
    case LatticeKind::hex: {
      if (wedge) { // triangle Gamma (0,0), K (4 pi/3, 0), M (pi, pi/sqrt 3)
        const Vec3 kp{4.0 * pi / 3.0, 0, 0}, mp{pi, pi / std::sqrt(3.0), 0};
        const int n = count(norm(kp), h);
        const Vec3 a = scale(kp, 1.0 / n), b = scale(sub(mp, kp), 1.0 / n);
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= i; ++j) d.points.push_back(add(scale(a, i), scale(b, j)));
        d.spacing = std::max(norm(a), norm(b));
        d.covering = covering_radius_2d(a, b);
      } else { // k = (u1 b1 + u2 b2) / (2 pi), u1 in [0, pi], u2 in [-pi, pi)
        const Vec3 b1{2.0 * pi, -2.0 * pi / std::sqrt(3.0), 0}, b2{0, 4.0 * pi / std::sqrt(3.0), 0};
        const int n = count(norm(b1) / 2.0, h);
        const Vec3 a = scale(b1, 0.5 / n), b = scale(b2, 0.5 / n);
        for (int i = 0; i <= n; ++i)
          for (int j = -n; j < n; ++j) d.points.push_back(add(scale(a, i), scale(b, j)));
        d.spacing = std::max(norm(a), norm(b));
        d.covering = covering_radius_2d(a, b);
      }
      return d;
    }
  }
  return d;
}

// Derivative-free pattern search for a local maximum of |Ghat|^2 from k0 with initial step h.
Vec3 refine(const Symbol& sym, Vec3 k, double h) {
  double best = sym.norm2(k);
  std::vector<Vec3> dirs;
  const int d = sym.dim;
  for (int a = -1; a <= 1; ++a)
    for (int b = (d >= 2 ? -1 : 0); b <= (d >= 2 ? 1 : 0); ++b)
      for (int c = (d >= 3 ? -1 : 0); c <= (d >= 3 ? 1 : 0); ++c)
        if (a != 0 || b != 0 || c != 0) dirs.push_back({double(a), double(b), double(c)});
  double step = h;
  for (int it = 0; it < 4000 && step > 1e-13; ++it) {
    Vec3 arg = k;
    double val = best;
    for (const Vec3& e : dirs) {
      const Vec3 trial = add(k, scale(e, step));
      const double v = sym.norm2(trial);
      if (v > val) {
        val = v;
        arg = trial;
      }
    }
    if (val > best) {
      best = val;
      k = arg;
    } else {
      step *= 0.5;
    }
  }
  return k;
}

} // namespace

double symbol_norm(const GradientOperator& op, const Vec3& kdx) {
  Vec3 g{};
  for (std::size_t j = 0; j < op.offsets.size(); ++j) {
    const double s = std::sin(dot(kdx, op.offsets[j]));
    for (int a = 0; a < 3; ++a) g[a] += op.weights[j][a] * s;
  }
  return norm(g);
}

SymbolNormMaximum symbol_norm_maximum(const GradientOperator& op, const Lattice& lattice) {
  if (op.dim != lattice.dim())
    throw std::invalid_argument(
        fmt::format("operator: {}D operator on the {}D {} lattice", op.dim, lattice.dim(), lattice.name()));
  if (op.offsets.size() != op.weights.size() || op.offsets.empty())
    throw std::invalid_argument("operator: needs as many weights as offsets, and at least one");
  const LatticeKind kind = lattice.kind();

  std::map<Key, Vec3> weights;
  double wmax = 0.0, rmax = 0.0;
  for (std::size_t j = 0; j < op.offsets.size(); ++j) {
    auto [it, fresh] = weights.emplace(lattice_key(op.offsets[j], kind), Vec3{});
    it->second = add(it->second, op.weights[j]);
    (void)fresh;
    wmax = std::max(wmax, norm(op.weights[j]));
    rmax = std::max(rmax, norm(op.offsets[j]));
  }
  const double tol = 1e-10 * std::max(wmax, 1e-300);
  const Mat inversion{{{-1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
  if (!invariant_under(weights, op, kind, {inversion}, tol))
    throw std::invalid_argument("operator: weights are not antisymmetric (w(-o) = -w(o)); Ghat would not be real");

  // Point-group generators of the lattice.
  std::vector<Mat> generators;
  const double c = 0.5, s = std::sqrt(3.0) / 2.0;
  switch (kind) {
    case LatticeKind::line: break; // inversion is the whole group
    case LatticeKind::square:
      generators = {Mat{{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, Mat{{{0, 1, 0}, {1, 0, 0}, {0, 0, 1}}}};
      break;
    case LatticeKind::cubic:
      generators = {Mat{{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}, Mat{{{0, 1, 0}, {1, 0, 0}, {0, 0, 1}}},
                    Mat{{{1, 0, 0}, {0, 0, 1}, {0, 1, 0}}}};
      break;
    case LatticeKind::hex:
      generators = {Mat{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}}, Mat{{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}}};
      break;
  }
  const bool wedge = kind == LatticeKind::line || invariant_under(weights, op, kind, generators, tol);

  Symbol sym;
  sym.dim = op.dim;
  double lipschitz = 0.0;
  for (const auto& [key, w] : weights) {
    if (!positive_key(key) || norm(w) == 0.0) continue;
    const auto [n1, n2, n3] = key;
    Vec3 o{double(n1), double(n2), double(n3)};
    if (kind == LatticeKind::hex) o = {double(n1) + 0.5 * double(n2), s * double(n2), 0.0};
    sym.terms.push_back({o, scale(w, 2.0)});
    lipschitz += 2.0 * norm(w) * norm(o);
  }

  SymbolNormMaximum out;
  out.used_point_group = wedge && kind != LatticeKind::line;
  if (sym.terms.empty()) return out; // the zero operator

  const Domain dom = sample_domain(kind, wedge, pi / (6.0 * std::max(rmax, 1.0)));
  out.samples = dom.points.size();
  std::vector<double> values(dom.points.size());
  for (std::size_t i = 0; i < dom.points.size(); ++i) values[i] = std::sqrt(sym.norm2(dom.points[i]));
  out.grid_maximum = *std::max_element(values.begin(), values.end());
  out.upper_bound = out.grid_maximum + lipschitz * dom.covering;

  // Candidates the Lipschitz bound cannot exclude, best first, spaced 2h apart.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] >= out.grid_maximum - lipschitz * dom.covering) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return values[a] != values[b] ? values[a] > values[b] : a < b;
  });
  std::vector<Vec3> starts;
  for (std::size_t i : order) {
    if (starts.size() >= 64) break;
    const Vec3& p = dom.points[i];
    bool near = false;
    for (const Vec3& q : starts)
      if (norm(sub(p, q)) < 2.0 * dom.spacing) near = true;
    if (!near) starts.push_back(p);
  }
  out.value = out.grid_maximum;
  out.kdx = dom.points[order.front()];
  for (const Vec3& p : starts) {
    const Vec3 k = refine(sym, p, dom.spacing);
    const double v = std::sqrt(sym.norm2(k));
    if (v > out.value) {
      out.value = v;
      out.kdx = k;
    }
  }
  return out;
}

double max_symbol_norm(const GradientOperator& op, const Lattice& lattice) {
  return symbol_norm_maximum(op, lattice).value;
}

} // namespace sphdrp
