#include "sphdrp/plan/diagnosis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sphdrp/dispersion/resolution.hpp"

namespace sphdrp::plan::detail {

std::vector<Infeasible> diagnose_infeasible(const Enumeration& en) {
  const Problem& pr = en.problem;
  std::vector<Infeasible> out;
  for (std::size_t c = 0; c < en.choices.size(); ++c) {
    const KernelChoice& ch = en.choices[c];
    bool feasible = false, usable = false;
    double floor = std::numeric_limits<double>::infinity(), floor_q = 0.0;
    for (std::size_t i = 0; i < en.ops.size(); ++i) {
      if (en.ops[i].choice != c || !en.ops[i].ok) continue;
      usable = true;
      const double f = en.dk * std::abs(en.ops[i].slope - 1.0);
      if (f < floor) {
        floor = f;
        floor_q = en.ops[i].q;
      }
      for (const Combo& cb : en.combos[i])
        if (largest_meeting(en.x, cb.error, en.options.kdx_min, pr.max_phase_error)) feasible = true;
    }
    if (feasible) continue;
    if (!usable) {
      std::string dims;
      for (int d = 1; d <= 3; ++d)
        if (ch.kernel.supports_dim(d)) dims += (dims.empty() ? "" : ", ") + std::to_string(d) + "D";
      out.push_back({ch.label(), ch.q_values.empty() ? 0.0 : ch.q_values.front(),
                     std::numeric_limits<double>::quiet_NaN(),
                     fmt::format("not defined on the {} lattice (the kernel is valid in {})", en.lattice.name(),
                                 dims.empty() ? "no dimension" : dims)});
      continue;
    }
    Infeasible inf{ch.label(), floor_q, floor, ""};
    if (floor > pr.max_phase_error)
      inf.reason = fmt::format(
          "small-k speed error |s - 1| = {:.3g} at best (q = {}): the phase error tends to D k_max |s - 1| = {:.3g} "
          "rad "
          "> E = {} as dx -> 0, so refining dx at fixed q cannot meet E",
          floor / en.dk, floor_q, floor, pr.max_phase_error);
    else
      inf.reason = fmt::format("would need k_max dx below {} (more than {:.0f} points per wavelength)",
                               en.options.kdx_min, points_per_wavelength(en.options.kdx_min));
    out.push_back(inf);
  }
  return out;
}

invalid_input no_feasible_setting(const Enumeration& en, const std::vector<Infeasible>& infeasible) {
  // The smallest predicted error over every combination and enumerated X (the first reached).
  double best_err = std::numeric_limits<double>::infinity();
  const Combo* best_err_cb = nullptr;
  for (const auto& list : en.combos)
    for (const Combo& cb : list)
      for (std::size_t j = 0; j < en.x.size(); ++j)
        if (en.enumerated(j) && cb.error[j] < best_err) {
          best_err = cb.error[j];
          best_err_cb = &cb;
        }
  std::string why;
  for (const auto& inf : infeasible) why += fmt::format("; {}: {}", inf.kernel, inf.reason);
  std::string where = "no setting";
  if (best_err_cb) {
    const Operator& o = en.ops[best_err_cb->op];
    where = fmt::format("{} q {} {}", en.choices[o.choice].label(), o.q, to_string(best_err_cb->integrator));
  }
  return invalid_input("max_phase_error",
                       fmt::format("{} rad is below what any enumerated setting reaches (k_max dx >= {}): the smallest "
                                   "predicted error is {:.3g} rad ({}){}",
                                   en.problem.max_phase_error, en.options.kdx_min, best_err, where, why));
}

std::string no_builtin_reason(const Enumeration& en, const std::vector<Infeasible>& infeasible) {
  const auto& choices = en.choices;
  if (std::none_of(choices.begin(), choices.end(), [](const KernelChoice& ch) { return ch.builtin; }))
    return "no built-in kernel was enumerated (the kernels option)";
  std::string reason = "no built-in kernel setting meets E";
  for (const auto& inf : infeasible)
    if (std::none_of(choices.begin(), choices.end(),
                     [&](const KernelChoice& ch) { return ch.label() == inf.kernel && !ch.builtin; }))
      reason += fmt::format("; {}: {}", inf.kernel, inf.reason);
  return reason;
}

}  // namespace sphdrp::plan::detail
