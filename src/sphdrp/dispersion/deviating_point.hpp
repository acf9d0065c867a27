#pragma once
// The deviating point k*dx: the smallest k dx > 0 at which a criterion fails (docs/conventions.md).
//   abs    |kbar dx - k dx| <= tol        (Tam & Webb 1993; tol 0.005)
//   phase  |kbar/k - 1| <= tol            (phase velocity ratio)
//   group  |d kbar/dk - 1| <= tol         (group velocity ratio)
// The scan advances by steps that provably keep the criterion satisfied (bounds on the
// symbol's derivatives from its sine-series coefficients), so no failure window is stepped
// over; the crossing is bracketed to 1e-7 and refined with GSL's Brent solver to 1e-10.
// (For abs in the directional form the scan also takes steps over which c' provably keeps
// its sign, and refines such a bracket by safeguarded Newton: same k*dx, fewer evaluations.)
// (For the acoustic form's group criterion the step bound is local, not global: see the .cpp.)

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sphdrp/common/constants.hpp"
#include "sphdrp/common/progress.hpp"
#include "sphdrp/dispersion/modified_wavenumber.hpp"

namespace sphdrp {

enum class Criterion { abs, phase, group };

[[nodiscard]] Criterion parse_criterion(const std::string& name);
[[nodiscard]] std::string to_string(Criterion c);

enum class DeviationStatus {
  found,            ///< the criterion fails at kstar_dx
  fails_at_origin,  ///< the criterion already fails as k dx -> 0: kstar_dx = 0
  holds_to_limit,   ///< the criterion holds up to kdx_max: kstar_dx = kdx_max
};

struct DeviatingPoint {
  double kstar_dx = 0.0;
  double ppw = 0.0;  ///< points_per_wavelength(kstar_dx) (resolution.hpp): infinity when kstar_dx = 0
  DeviationStatus status = DeviationStatus::found;
  double error_at_origin = 0.0;  ///< criterion value as k dx -> 0 (kbar/k - 1 for phase, group)
  std::string note;              ///< a sentence for the status other than `found`
};

struct DeviationSettings {
  Criterion criterion = Criterion::abs;
  double tol = 0.005;
  double kdx_max = pi;  ///< Nyquist
};

/// Validates settings (tol > 0 finite, 0 < kdx_max <= pi). Throws sphdrp::invalid_input on "tol" or "kdx_max".
void validate(const DeviationSettings& s);

/// The criterion's signed value at x (kbar - x, kbar/k - 1 or dkbar/dk - 1).
[[nodiscard]] double criterion_value(const ModifiedWavenumber& mw, Criterion c, double x);

[[nodiscard]] DeviatingPoint deviating_point(const ModifiedWavenumber& mw, const DeviationSettings& s);

/// Deviating point of an operator along one direction.
[[nodiscard]] DeviatingPoint deviating_point(const GradientOperator& op, const Vec3& direction, SymbolForm form,
                                             const DeviationSettings& s);

struct DirectionalMinimum {
  DeviatingPoint point;
  double theta_deg = 0.0;
  double elevation_deg = 0.0;
};

/// The directions sampled in 3D: (azimuth, elevation) in degrees, the 1-degree grid of the
/// cubic lattice's fundamental domain x >= y >= z >= 0 (1/48 of the sphere; 972 directions).
[[nodiscard]] std::vector<std::array<double, 2>> cubic_direction_grid();

/// Minimum of k*dx over all directions: sampled over the lattice's symmetry sector
/// (every 0.5 degrees in 2D, then refined by golden-section search around the smallest
/// sample; in 3D the grid of cubic_direction_grid()). Each sample's scan stops at the smallest
/// k*dx found so far (a direction that cannot beat it need not find its own crossing), which
/// leaves the minimum unchanged; among directions whose k*dx agree to the scan's 1e-10 the
/// reported one may be any. `progress` (may be
/// empty) counts the directions of the 3D grid ("kstar", progress.hpp); 1D and 2D take
/// milliseconds and report nothing.
[[nodiscard]] DirectionalMinimum deviating_point_all_directions(const GradientOperator& op, const Lattice& lattice,
                                                                SymbolForm form, const DeviationSettings& s,
                                                                const ProgressCallback& progress = {});

}  // namespace sphdrp
