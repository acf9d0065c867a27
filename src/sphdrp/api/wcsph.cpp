#include "sphdrp/api/wcsph.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/errors.hpp"
#include "sphdrp/common/limits.hpp"
#include "sphdrp/dispersion/modified_wavenumber.hpp"
#include "sphdrp/wcsph/linear_wcsph.hpp"

namespace sphdrp::api {

namespace {

// The most pair sums (k dx values x directions x neighbours) of one run: about 10 s.
constexpr double max_pair_sums = 2e8;
constexpr int max_kdx_values = 100000;

void in_range(const char* name, double v, double lo, double hi, bool open_lo = false) {
  if (!std::isfinite(v) || v < lo || v > hi || (open_lo && v == lo))
    throw invalid_input(name, fmt::format("{} must be finite and in {}{}, {}]", v, open_lo ? "(" : "[", lo, hi));
}

struct Direction {
  double theta = 0.0;
  double elevation = 0.0;
};

// The directions of all_directions: the lattice's symmetry sector every degree (2D); the cubic
// lattice's fundamental domain x >= y >= z >= 0 every 5 degrees in azimuth and elevation (3D).
std::vector<Direction> directions_of(const Lattice& lattice, const WcsphRequest& req) {
  if (!req.all_directions) return {{req.op.theta_deg, req.op.elevation_deg}};
  std::vector<Direction> out;
  if (lattice.dim() == 1) return {{0.0, 0.0}};
  if (lattice.dim() == 2) {
    const int n = static_cast<int>(std::lround(lattice.symmetry_sector_deg()));
    for (int i = 0; i <= n; ++i) out.push_back({static_cast<double>(i), 0.0});
    return out;
  }
  for (int az = 0; az <= 45; az += 5) {
    const double elmax = std::atan(std::sin(az * pi / 180.0)) * 180.0 / pi;
    for (int el = 0; el <= elmax + 1e-9; el += 5) out.push_back({static_cast<double>(az), static_cast<double>(el)});
    if (std::fmod(elmax, 5.0) > 1e-9) out.push_back({static_cast<double>(az), elmax});
  }
  return out;
}

std::vector<double> grid_of(const WcsphRequest& req) {
  if (!req.kdx.empty()) return req.kdx;
  const int n = req.n.value_or(100);
  std::vector<double> g;
  for (int i = 1; i <= n; ++i) g.push_back(pi * i / n);
  return g;
}

wcsph::Model model_of(const WcsphRequest& req, double q) {
  wcsph::Model m;
  m.q = q;
  m.background_pressure = req.background_pressure;
  m.density = wcsph::parse_density(req.density);
  m.momentum = wcsph::parse_momentum(req.momentum);
  m.alpha = req.alpha;
  m.viscosity = req.viscosity;
  m.diffusion = req.diffusion ? wcsph::parse_diffusion(*req.diffusion) : wcsph::Diffusion::none;
  m.delta = req.diffusion ? req.delta.value_or(0.1) : 0.0;
  m.correction = parse_correction(req.op.correction);
  m.scheme = req.integrator ? wcsph::parse_scheme(*req.integrator) : wcsph::Scheme::semi_discrete;
  m.cfl = req.cfl.value_or(0.0);
  return m;
}

const char* definitions() {
  return "plane waves exp(i(k.x - omega t)), units dx = c0 = rho0 = 1; c_phase = Re(omega)/(c0 k) of the forward "
         "root (Re omega >= 0), growth_rate = Im(omega) dx/c0 (negative: damping); a mode that does not propagate "
         "(overdamped, static or unstable) reports c_phase 0 and its root of largest Im omega; fully discrete: lambda "
         "per step at C = c0 dt/dx, c_phase = |arg lambda|/(C k dx), growth_rate = ln|lambda|/C; c_group = d(c_phase "
         "k)/dk by a central difference; unstable: growth_rate > 1e-7";
}

}  // namespace

void validate(const WcsphRequest& req) {
  check_values(req.op);
  in_range("background_pressure", req.background_pressure, -10.0, 10.0);
  (void)wcsph::parse_density(req.density);
  (void)wcsph::parse_momentum(req.momentum);
  in_range("alpha", req.alpha, 0.0, 10.0);
  in_range("viscosity", req.viscosity, 0.0, 100.0);
  if (req.delta) in_range("delta", *req.delta, 0.0, 10.0);
  if (req.diffusion && *req.diffusion != "molteni" && *req.diffusion != "antuono")
    throw invalid_input("diffusion", fmt::format("unknown '{}'; valid: molteni, antuono", *req.diffusion));
  if (req.integrator && *req.integrator != "leapfrog" && *req.integrator != "rk4" && *req.integrator != "verlet")
    throw invalid_input("integrator", fmt::format("unknown '{}'; valid: leapfrog, rk4, verlet", *req.integrator));
  if (req.cfl) in_range("cfl", *req.cfl, 0.0, 10.0, true);
  if (req.kdx.size() > static_cast<std::size_t>(max_kdx_values))
    throw invalid_input("kdx", fmt::format("{} values; at most {}", req.kdx.size(), max_kdx_values));
  for (double x : req.kdx)
    if (!(x > 0.0) || !(x <= pi + 1e-12)) throw invalid_input("kdx", fmt::format("{} must be in (0, pi]", x));
  if (req.n && (*req.n < 1 || *req.n > max_kdx_values))
    throw invalid_input("n", fmt::format("{} is outside 1..{}", *req.n, max_kdx_values));
  // Relations (CLI11's wording).
  if (!req.kdx.empty() && req.n) throw invalid_input("", "`kdx` excludes `n`");
  if (req.all_directions && req.op.theta_deg != 0.0) throw invalid_input("", "`theta` excludes `all_directions`");
  if (req.all_directions && req.op.elevation_deg != 0.0)
    throw invalid_input("", "`elevation` excludes `all_directions`");
  if (req.delta && !req.diffusion) throw invalid_input("", "`delta` requires `diffusion`");
  if (req.cfl && !req.integrator) throw invalid_input("", "`cfl` requires `integrator`");
  if (req.integrator && !req.cfl) throw invalid_input("", "`integrator` requires `cfl`");
  if (req.diffusion && req.density != "continuity")
    throw invalid_input("diffusion",
                        "needs `density` continuity (density diffusion is a term of the continuity equation)");
}

Document wcsph(const WcsphRequest& req, const std::string& command_line) {
  validate(req);
  const ResolvedOperator r = resolve(req.op);
  const Kernel kernel = resolve_kernel(req.op.kernel.empty() ? std::string("cubic") : req.op.kernel);
  const wcsph::Model model = model_of(req, *r.q);
  const wcsph::LinearWcsph analysis(kernel, r.lattice, model);
  const std::vector<double> grid = grid_of(req);
  const std::vector<Direction> dirs = directions_of(r.lattice, req);
  const double work = static_cast<double>(grid.size()) * static_cast<double>(dirs.size()) * analysis.neighbours();
  if (work > max_pair_sums)
    throw invalid_input(req.kdx.empty() ? "n" : "kdx",
                        fmt::format("{} k dx values x {} directions x {} neighbours = {:.3g} pair sums; at most {:.0e} "
                                    "(fewer k dx values, a smaller q, or one direction)",
                                    grid.size(), dirs.size(), analysis.neighbours(), work, max_pair_sums));

  Document doc;
  Json settings{
      {"definitions", definitions()},
      {"artificial_viscosity",
       "Monaghan's Pi_ij = -alpha h c0 mu_ij / rho0, mu_ij = v_ij.x_ij / (r_ij^2 + 0.01 h^2), applied to "
       "every pair: the approaching-only switch (v_ij.x_ij < 0) is not linear, so this is the upper bound "
       "of its damping"},
      {"density_reference", "rho0 = m / V (V the lattice's volume per particle), as ndspmhd"},
      {"scheme", model.scheme == wcsph::Scheme::leapfrog
                     ? "leapfrog: kick v^{n+1/2} = v^{n-1/2} + dt a(xi^n, s^n, v^{n-1/2}), drift xi^{n+1} = xi^n + "
                       "dt v^{n+1/2}, s^{n+1} = s^n + dt ds/dt(v^{n+1/2}, s^n) (the duct's staggered form)"
                 : model.scheme == wcsph::Scheme::verlet
                     ? "verlet: kick dt/2 (a at the start of the half kick), drift dt, kick dt/2 (velocity Verlet)"
                 : model.scheme == wcsph::Scheme::rk4 ? "rk4: classical four-stage Runge-Kutta on (xi, v, s)"
                                                      : "semi-discrete"}};
  doc.metadata = metadata_json(command_line, settings);
  add_design(doc, r.design, r.warnings());
  doc.fields = r.fields();
  doc.fields.erase("form");
  if (req.all_directions) {
    doc.fields.erase("theta_deg");
    doc.fields["all_directions"] = true;
  }
  doc.fields["background_pressure"] = model.background_pressure;
  doc.fields["density"] = wcsph::to_string(model.density);
  doc.fields["momentum"] = wcsph::to_string(model.momentum);
  doc.fields["alpha"] = model.alpha;
  doc.fields["viscosity"] = model.viscosity;
  doc.fields["diffusion"] = wcsph::to_string(model.diffusion);
  doc.fields["delta"] = model.delta;
  doc.fields["integrator"] = req.integrator ? Json(*req.integrator) : Json(nullptr);
  doc.fields["cfl"] = req.cfl ? Json(*req.cfl) : Json(nullptr);

  doc.table_name = "modes";
  doc.table.columns = {"kdx", "mode", "c_phase", "c_group", "growth_rate", "unstable"};
  if (req.all_directions)
    for (const char* c : {"theta_deg", "elevation_deg", "growth_theta_deg", "growth_elevation_deg"})
      doc.table.columns.emplace_back(c);
  double max_growth = -std::numeric_limits<double>::infinity();
  Json max_kdx = nullptr, max_mode = nullptr;
  bool any_unstable = false;
  for (double kdx : grid) {
    struct Extreme {
      wcsph::ModeRow phase, growth;
      Direction at_phase, at_growth;
      bool unstable = false;
      bool set = false;
    };
    std::vector<std::pair<wcsph::ModeKind, Extreme>> per_mode;
    for (const Direction& d : dirs) {
      const Vec3 e = direction_vector(d.theta, d.elevation);
      for (const wcsph::ModeRow& row : wcsph::mode_rows(analysis, kdx, e)) {
        Extreme* x = nullptr;
        for (auto& p : per_mode)
          if (p.first == row.kind) x = &p.second;
        if (x == nullptr) {
          per_mode.push_back({row.kind, Extreme{}});
          x = &per_mode.back().second;
        }
        if (!x->set || row.c_phase < x->phase.c_phase) x->phase = row, x->at_phase = d;
        if (!x->set || row.growth_rate > x->growth.growth_rate) x->growth = row, x->at_growth = d;
        x->unstable = x->unstable || row.unstable;
        x->set = true;
      }
    }
    for (const auto& [kind, x] : per_mode) {
      std::vector<Json> cells{kdx,       wcsph::to_string(kind), x.phase.c_phase, x.phase.c_group, x.growth.growth_rate,
                              x.unstable};
      if (req.all_directions) {
        cells.emplace_back(x.at_phase.theta);
        cells.emplace_back(x.at_phase.elevation);
        cells.emplace_back(x.at_growth.theta);
        cells.emplace_back(x.at_growth.elevation);
      }
      doc.table.rows.push_back(std::move(cells));
      if (x.growth.growth_rate > max_growth) {
        max_growth = x.growth.growth_rate;
        max_kdx = kdx;
        max_mode = wcsph::to_string(kind);
      }
      any_unstable = any_unstable || x.unstable;
    }
  }
  doc.fields["max_growth_rate"] = number_or_null(max_growth);
  doc.fields["max_growth_kdx"] = max_kdx;
  doc.fields["max_growth_mode"] = max_mode;
  doc.fields["unstable"] = any_unstable;
  return doc;
}

const FieldTable<WcsphRequest>& wcsph_fields() {
  using R = WcsphRequest;
  static const FieldTable<R> tbl = [] {
    FieldTable<R> t{"wcsph",
                    "linear (von Neumann) dispersion and damping of weakly-compressible SPH with moving particles "
                    "(displacement, velocity and density of a plane wave on the lattice): one row per k dx and "
                    "physical mode (longitudinal, transverse, transverse2 in 3D, density with continuity density), "
                    "columns kdx, mode, c_phase, c_group, growth_rate, unstable; semi-discrete, or one step of "
                    "`integrator` at `cfl`. Derivation: src/sphdrp/wcsph/README.md",
                    {}};
    auto add = [&](FieldInfo info, auto member) { t.fields.push_back(bind<R>(std::move(info), member)); };
    add(
        kernel_option(), [](auto& r) -> auto& { return r.op.kernel; });
    add(
        {.name = "q",
         .help = "q = h/dx; required for built-in kernels, default for a kernel file: its design q",
         .range = q_range,
         .default_note = "a kernel file's design q"},
        [](auto& r) -> auto& { return r.op.q; });
    add(
        dim_option("2, or the dimension of `lattice` (a kernel file: its design lattice)"),
        [](auto& r) -> auto& { return r.op.dim; });
    add(
        lattice_option("line|square|cubic by `dim` (a kernel file: its design lattice)"),
        [](auto& r) -> auto& { return r.op.lattice; });
    add(
        theta_option(), [](auto& r) -> auto& { return r.op.theta_deg; });
    add(
        elevation_option(), [](auto& r) -> auto& { return r.op.elevation_deg; });
    add(
        all_directions_option("per k dx and mode the minimum c_phase and the maximum growth_rate over the lattice's "
                              "symmetry sector (2D every degree; 3D every 5 degrees of the cubic fundamental domain), "
                              "with the directions where they occur"),
        [](auto& r) -> auto& { return r.all_directions; });
    add(
        {.name = "background_pressure",
         .help = "R = P0 / (rho0 c0^2) (ndspmhd's isothermal P0 = rho0 c_s^2 is R = 1; R < 0: negative stress)",
         .range = "finite, in [-10, 10]"},
        [](auto& r) -> auto& { return r.background_pressure; });
    add(
        {.name = "density",
         .help = "summation: rho_i = sum_j m W_ij; continuity: d rho_i/dt = rho0 sum_j V (v_i - v_j).grad W_ij",
         .range = "summation, continuity",
         .choices = {"summation", "continuity"}},
        [](auto& r) -> auto& { return r.density; });
    add(
        {.name = "momentum",
         .help = "symmetric: -sum_j m (P_i/rho_i^2 + P_j/rho_j^2) grad W_ij; eq12: -(1/rho0) sum_j V (P_i + P_j) "
                 "grad W_ij with the lattice volume V (they differ once R is not 0)",
         .range = "symmetric, eq12",
         .choices = {"symmetric", "eq12"}},
        [](auto& r) -> auto& { return r.momentum; });
    add(
        {.name = "alpha",
         .help = "Monaghan's artificial viscosity alpha (applied to every pair: the upper bound of its damping)",
         .range = "finite, in [0, 10]"},
        [](auto& r) -> auto& { return r.alpha; });
    add(
        {.name = "viscosity",
         .help = "Morris's laminar viscosity nu in units of c0 dx",
         .range = "finite, in [0, 100]"},
        [](auto& r) -> auto& { return r.viscosity; });
    FieldInfo delta{.name = "delta",
                    .help = "density diffusion coefficient delta (needs `diffusion`)",
                    .range = "finite, in [0, 10]",
                    .default_note = "0.1 with `diffusion`"};
    add(
        delta, [](auto& r) -> auto& { return r.delta; });
    add(
        {.name = "diffusion",
         .help = "density diffusion D_i = delta h c0 sum_j V 2 (rho_j - rho_i) (-dW/dr)/r_ij (molteni), or Antuono's "
                 "delta-SPH with the renormalised density gradient (antuono); continuity density only",
         .range = "molteni, antuono",
         .choices = {"molteni", "antuono"},
         .default_note = "none"},
        [](auto& r) -> auto& { return r.diffusion; });
    add(
        correction_option(), [](auto& r) -> auto& { return r.op.correction; });
    add(
        {.name = "integrator",
         .help = "fully discrete: leapfrog (kick-drift, v at half steps), rk4, verlet (kick-drift-kick); needs `cfl`",
         .range = "leapfrog, rk4, verlet",
         .choices = {"leapfrog", "rk4", "verlet"},
         .default_note = "semi-discrete"},
        [](auto& r) -> auto& { return r.integrator; });
    add(
        {.name = "cfl",
         .help = "CFL number C = c0 dt/dx of `integrator`",
         .range = "finite, in (0, 10]",
         .default_note = "none (needs `integrator`)"},
        [](auto& r) -> auto& { return r.cfl; });
    add(
        {.name = "kdx",
         .help = "k dx values, comma-separated",
         .range = "each in (0, pi], at most 100000",
         .excludes = {"n"},
         .default_note = "the grid i pi / n"},
        [](auto& r) -> auto& { return r.kdx; });
    add(
        {.name = "n",
         .help = "number of k dx samples i pi / n, i = 1..n",
         .range = "an integer in 1..100000",
         .default_note = "100"},
        [](auto& r) -> auto& { return r.n; });
    return t;
  }();
  return tbl;
}

}  // namespace sphdrp::api
