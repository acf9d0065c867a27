#include "sphdrp/dispersion/spectral_radius.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"

namespace sphdrp {
namespace {

using Key = std::tuple<long, long, long>;
using Mat = std::array<Vec3, 3>;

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
      throw invalid_input("", fmt::format("operator: offset ({}, {}, {}) is not a vector of the {} lattice", o[0], o[1],
                                          o[2], Lattice(kind).name()));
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
  Vec3 c;  // 2 w: the pair (o, w), (-o, -w) merged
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
  const double area2 = norm(cr);  // twice the area
  return la * lb * lc / (2.0 * area2);
}

// Covering radius of a 2D grid whose cells are the parallelograms spanned by a and b.
double covering_radius_2d(const Vec3& a, const Vec3& b) {
  return std::max(circumradius(a, add(a, b)), circumradius(b, add(a, b)));
}

// Grid samples k = i a + j b + l c of the scanned domain, with their integer indices.
struct Domain {
  Vec3 basis[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  std::vector<std::array<int, 3>> index;
  std::vector<Vec3> points;
  double spacing = 0.0;   // the largest step between neighbouring samples
  double covering = 0.0;  // every point of the domain lies this close to a sample
  void push(int i, int j, int l) {
    index.push_back({i, j, l});
    points.push_back(add(add(scale(basis[0], i), scale(basis[1], j)), scale(basis[2], l)));
  }
};

// Samples of the scanned domain with k-spacing at most `h`.
Domain sample_domain(LatticeKind kind, bool wedge, double h) {
  Domain d;
  auto count = [](double length, double step) { return std::max(4, static_cast<int>(std::ceil(length / step))); };
  switch (kind) {
    case LatticeKind::line: {
      const int n = count(pi, h);
      const double s = pi / n;
      d.basis[0] = {s, 0, 0};
      for (int i = 0; i <= n; ++i) d.push(i, 0, 0);
      d.spacing = s;
      d.covering = s / 2.0;
      return d;
    }
    case LatticeKind::square: {
      const int n = count(pi, h);
      const double s = pi / n;
      d.basis[0] = {s, 0, 0};
      d.basis[1] = {0, s, 0};
      if (wedge) {  // 0 <= ky <= kx <= pi
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= i; ++j) d.push(i, j, 0);
      } else {  // kx in [0, pi], ky in [-pi, pi)
        for (int i = 0; i <= n; ++i)
          for (int j = -n; j < n; ++j) d.push(i, j, 0);
      }
      d.spacing = s;
      d.covering = s * std::sqrt(2.0) / 2.0;
      return d;
    }
    case LatticeKind::cubic: {
      const int n = count(pi, h);
      const double s = pi / n;
      d.basis[0] = {s, 0, 0};
      d.basis[1] = {0, s, 0};
      d.basis[2] = {0, 0, s};
      if (wedge) {  // 0 <= kz <= ky <= kx <= pi
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= i; ++j)
            for (int l = 0; l <= j; ++l) d.push(i, j, l);
      } else {
        for (int i = 0; i <= n; ++i)
          for (int j = -n; j < n; ++j)
            for (int l = -n; l < n; ++l) d.push(i, j, l);
      }
      d.spacing = s;
      d.covering = s * std::sqrt(3.0) / 2.0;
      return d;
    }
    case LatticeKind::hex: {
      if (wedge) {  // triangle Gamma (0,0), K (4 pi/3, 0), M (pi, pi/sqrt 3)
        const Vec3 kp{4.0 * pi / 3.0, 0, 0}, mp{pi, pi / std::sqrt(3.0), 0};
        const int n = count(norm(kp), h);
        d.basis[0] = scale(kp, 1.0 / n);
        d.basis[1] = scale(sub(mp, kp), 1.0 / n);
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= i; ++j) d.push(i, j, 0);
      } else {  // k = (u1 b1 + u2 b2) / (2 pi), u1 in [0, pi], u2 in [-pi, pi)
        const std::vector<Vec3> b = Lattice(LatticeKind::hex).reciprocal_basis();
        const Vec3 &b1 = b[0], &b2 = b[1];
        const int n = count(norm(b1) / 2.0, h);
        d.basis[0] = scale(b1, 0.5 / n);
        d.basis[1] = scale(b2, 0.5 / n);
        for (int i = 0; i <= n; ++i)
          for (int j = -n; j < n; ++j) d.push(i, j, 0);
      }
      d.spacing = std::max(norm(d.basis[0]), norm(d.basis[1]));
      d.covering = covering_radius_2d(d.basis[0], d.basis[1]);
      return d;
    }
  }
  return d;
}

// |Ghat| at every grid sample. exp(i k.o) = exp(i i a.o) exp(i j b.o) exp(i l c.o): per-axis
// tables of the factors make a sample cost a complex multiply per term instead of a sine.
std::vector<double> grid_values(const Symbol& sym, const Domain& dom) {
  const std::size_t nt = sym.terms.size();
  int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (const auto& ix : dom.index)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], ix[a]);
      hi[a] = std::max(hi[a], ix[a]);
    }
  std::vector<std::complex<double>> table[3];
  for (int a = 0; a < 3; ++a) {
    table[a].resize(static_cast<std::size_t>(hi[a] - lo[a] + 1) * nt);
    for (int i = lo[a]; i <= hi[a]; ++i)
      for (std::size_t t = 0; t < nt; ++t)
        table[a][static_cast<std::size_t>(i - lo[a]) * nt + t] = std::polar(1.0, i * dot(dom.basis[a], sym.terms[t].o));
  }
  std::vector<double> values(dom.index.size());
  for (std::size_t p = 0; p < dom.index.size(); ++p) {
    const auto& ix = dom.index[p];
    const std::complex<double>* e0 = &table[0][static_cast<std::size_t>(ix[0] - lo[0]) * nt];
    const std::complex<double>* e1 = &table[1][static_cast<std::size_t>(ix[1] - lo[1]) * nt];
    const std::complex<double>* e2 = &table[2][static_cast<std::size_t>(ix[2] - lo[2]) * nt];
    double g[3] = {0, 0, 0};
    for (std::size_t t = 0; t < nt; ++t) {
      const double sn = (e0[t] * e1[t] * e2[t]).imag();
      const Vec3& c = sym.terms[t].c;
      g[0] += c[0] * sn;
      g[1] += c[1] * sn;
      g[2] += c[2] * sn;
    }
    values[p] = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  }
  return values;
}

// f = |Ghat|^2 with its gradient and Hessian in k.
struct Local {
  double f = 0.0;
  double grad[3] = {0, 0, 0};
  double hess[3][3] = {};
};

Local local(const Symbol& sym, const Vec3& k) {
  double g[3] = {0, 0, 0}, jac[3][3] = {}, h2[3][3][3] = {};
  for (const Term& t : sym.terms) {
    const double ph = dot(k, t.o), sn = std::sin(ph), cs = std::cos(ph);
    for (int c = 0; c < 3; ++c) {
      if (t.c[c] == 0.0) continue;
      g[c] += t.c[c] * sn;
      for (int a = 0; a < sym.dim; ++a) {
        jac[c][a] += t.c[c] * t.o[a] * cs;
        for (int b = 0; b < sym.dim; ++b) h2[c][a][b] -= t.c[c] * t.o[a] * t.o[b] * sn;
      }
    }
  }
  Local l;
  for (int c = 0; c < 3; ++c) {
    l.f += g[c] * g[c];
    for (int a = 0; a < sym.dim; ++a) {
      l.grad[a] += 2.0 * g[c] * jac[c][a];
      for (int b = 0; b < sym.dim; ++b) l.hess[a][b] += 2.0 * (jac[c][a] * jac[c][b] + g[c] * h2[c][a][b]);
    }
  }
  return l;
}

// Solves H x = r (d <= 3) by Gaussian elimination with partial pivoting; false if singular.
bool solve(int d, double h[3][3], double r[3], double x[3]) {
  double a[3][4];
  for (int i = 0; i < d; ++i) {
    for (int j = 0; j < d; ++j) a[i][j] = h[i][j];
    a[i][d] = r[i];
  }
  for (int c = 0; c < d; ++c) {
    int piv = c;
    for (int i = c + 1; i < d; ++i)
      if (std::abs(a[i][c]) > std::abs(a[piv][c])) piv = i;
    if (!(std::abs(a[piv][c]) > 1e-300)) return false;
    for (int j = 0; j <= d; ++j) std::swap(a[c][j], a[piv][j]);
    for (int i = c + 1; i < d; ++i) {
      const double m = a[i][c] / a[c][c];
      for (int j = c; j <= d; ++j) a[i][j] -= m * a[c][j];
    }
  }
  for (int i = d - 1; i >= 0; --i) {
    double s = a[i][d];
    for (int j = i + 1; j < d; ++j) s -= a[i][j] * x[j];
    x[i] = s / a[i][i];
  }
  return true;
}

// Derivative-free pattern search for a local maximum of |Ghat|^2 from k with initial step h:
// the 3^d - 1 neighbours at the current step; the step doubles (up to h) after a move and
// halves when no neighbour is better; at most 300 rounds (on a nearly flat ridge, e.g. a
// nearly isotropic symbol at large q, the remaining gain is far below the grid bracket).
Vec3 pattern_search(const Symbol& sym, Vec3 k, double h) {
  double best = sym.norm2(k);
  std::vector<Vec3> dirs;
  const int d = sym.dim;
  for (int a = -1; a <= 1; ++a)
    for (int b = (d >= 2 ? -1 : 0); b <= (d >= 2 ? 1 : 0); ++b)
      for (int c = (d >= 3 ? -1 : 0); c <= (d >= 3 ? 1 : 0); ++c)
        if (a != 0 || b != 0 || c != 0) dirs.push_back({double(a), double(b), double(c)});
  double step = h;
  for (int it = 0; it < 300 && step > 1e-13; ++it) {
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
    // A move must beat round-off: otherwise noise in the last bits of f near the maximum
    // would keep the search wandering at a fixed step.
    if (val > best * (1.0 + 1e-14)) {
      best = val;
      k = arg;
      step = std::min(2.0 * step, h);  // a successful move: try a longer one next
    } else {
      step *= 0.5;
    }
  }
  return k;
}

// Local maximum of |Ghat|^2 near the grid sample k (grid spacing h): damped Newton
// (Levenberg-Marquardt) steps (H - mu I) dk = -grad, mu raised from 0 until the step increases
// f and stays within 2h of the start, which copes with indefinite Hessians and flat ridges;
// then a pattern search polishes.
Vec3 refine(const Symbol& sym, Vec3 k, double h) {
  const Vec3 start = k;
  for (int it = 0; it < 40; ++it) {
    const Local l = local(sym, k);
    double hscale = 0.0;
    for (int a = 0; a < sym.dim; ++a) hscale = std::max(hscale, std::abs(l.hess[a][a]));
    if (!(hscale > 0.0)) break;
    bool moved = false;
    double stepn = 0.0;
    for (double mu : {0.0, 1e-6, 1e-4, 1e-2, 1e-1, 1.0, 10.0, 100.0}) {
      double m[3][3], r[3] = {-l.grad[0], -l.grad[1], -l.grad[2]}, dx[3] = {0, 0, 0};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m[a][b] = l.hess[a][b] - (a == b ? mu * hscale : 0.0);
      if (!solve(sym.dim, m, r, dx)) continue;
      const Vec3 step{dx[0], dx[1], dx[2]};
      const Vec3 trial = add(k, step);
      if (norm(sub(trial, start)) > 2.0 * h) continue;
      if (!(sym.norm2(trial) > l.f)) continue;
      k = trial;
      moved = true;
      stepn = norm(step);
      break;
    }
    if (!moved || stepn < 1e-13) break;
  }
  return pattern_search(sym, k, std::min(h, 1e-5));
}

}  // namespace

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
    throw invalid_input(
        "", fmt::format("operator: {}D operator on the {}D {} lattice", op.dim, lattice.dim(), lattice.name()));
  if (op.offsets.size() != op.weights.size() || op.offsets.empty())
    throw invalid_input("", "operator: needs as many weights as offsets, and at least one");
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
    throw invalid_input("", "operator: weights are not antisymmetric (w(-o) = -w(o)); Ghat would not be real");

  // Point-group generators of the lattice.
  std::vector<Mat> generators;
  const double c = 0.5, s = std::sqrt(3.0) / 2.0;
  switch (kind) {
    case LatticeKind::line:
      break;  // inversion is the whole group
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
  if (sym.terms.empty()) return out;  // the zero operator

  const Domain dom = sample_domain(kind, wedge, pi / (6.0 * std::max(rmax, 1.0)));
  out.samples = dom.points.size();
  const std::vector<double> values = grid_values(sym, dom);
  out.grid_maximum = *std::max_element(values.begin(), values.end());
  out.upper_bound = out.grid_maximum + lipschitz * dom.covering;

  // Candidates the Lipschitz bound cannot exclude, best first, spaced 2h apart.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] >= out.grid_maximum - lipschitz * dom.covering) order.push_back(i);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return values[a] != values[b] ? values[a] > values[b] : a < b; });
  std::vector<Vec3> starts;
  for (std::size_t i : order) {
    if (starts.size() >= 16) break;
    const Vec3& p = dom.points[i];
    bool near = false;
    for (const Vec3& q : starts)
      if (norm(sub(p, q)) < 2.0 * dom.spacing) near = true;
    if (!near) starts.push_back(p);
  }
  out.value = out.grid_maximum;
  out.kdx = dom.points[order.front()];
  // Newton converges from within a grid cell of a maximum; pattern search with a full-cell step
  // guards the best sample against a saddle-shaped start.
  for (const Vec3& p : starts) {
    for (const Vec3& k : {refine(sym, p, dom.spacing), p == starts.front() ? pattern_search(sym, p, dom.spacing) : p}) {
      const double v = std::sqrt(sym.norm2(k));
      if (v > out.value) {
        out.value = v;
        out.kdx = k;
      }
    }
  }
  return out;
}

double max_symbol_norm(const GradientOperator& op, const Lattice& lattice) {
  return symbol_norm_maximum(op, lattice).value;
}

}  // namespace sphdrp
