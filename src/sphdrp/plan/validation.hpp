#pragma once
// Validation of the planner's predictions on the duct solver (issue 6, item 4).
//
// A planned setting is run on the 2D duct (sphdrp::acoustics, one thread) with two probes on
// the axis a distance d = the problem's distance apart, the first `lead` metres downstream of
// the inflow zone, and the source bandwidth B = pi f_max (1/s), so that the pulse's spectrum
// exp(-omega^2 / 4 B^2) is still e^-1 of its peak at f_max and the phases there are measurable.
// Measured phase error at angular frequency omega (direct DFT of the two probe records):
//   phi(omega) = arg( P2(omega) conj(P1(omega)) exp(-i omega d / c0) ),  P(omega) = sum_n p(t_n) e^{i omega t_n}
// over each probe's window [t_c - 3 t0, t_c + 3 t0], t_c = t0 + x/c0 the exact arrival,
// i.e. omega (tau - d/c0) for an arrival delay tau (> 0: the numerical wave is slow). The
// prediction at the same omega is -d k (c_num(k dx)/c0 - 1) (fully_discrete.hpp) with k = omega/c0,
// which equals phi to first order in the speed error. Both are compared as the maximum of |.|
// over 48 frequencies up to f_max (the planner's E) and at f_max itself.
// Wall time: the duct's measured stepping time against CostModel::wall_time for the run's
// particle count (inflow zone and PML included) and step count.
// The duct solver has no first-moment correction, so corrected settings cannot be validated
// there (validate_on_duct throws std::invalid_argument for them).

#include <string>

#include "sphdrp/plan/planner.hpp"

namespace sphdrp::plan {

struct ValidationRun {
  Setting setting;
  double probe_distance = 0.0;       ///< d between the two probe particles (m)
  double predicted_error = 0.0;      ///< max |phi_pred| over f <= f_max (rad)
  double measured_error = 0.0;       ///< max |phi| over f <= f_max (rad)
  double predicted_error_fmax = 0.0; ///< |phi_pred(f_max)|
  double measured_error_fmax = 0.0;  ///< |phi(f_max)|
  double predicted_wall_s = 0.0;     ///< cost model for this run
  double measured_wall_s = 0.0;      ///< time stepping only
  double particles = 0.0;
  double steps = 0.0;
  [[nodiscard]] double error_ratio() const { return measured_error / predicted_error; }
  [[nodiscard]] double wall_ratio() const { return measured_wall_s / predicted_wall_s; }
};

/// Runs `setting` on the duct (see above). lead: distance from the inflow zone's edge to the
/// first probe (m); margin: duct length beyond the second probe before the PML (m).
[[nodiscard]] ValidationRun validate_on_duct(const Problem& problem, const Setting& setting, const CostModel& cost,
                                             double lead = 2.0, double margin = 2.0);

} // namespace sphdrp::plan
