#pragma once
// The target-PPW radius search (internal to sphdrp::design; design.hpp is the public face).

#include "sphdrp/design/design.hpp"

namespace sphdrp::design::detail {

/// The design of a validated request at its own radius (design_kernel without its notes).
[[nodiscard]] DesignResult design_at_radius(const DesignRequest& request);

/// The radius search of a validated request with `target_ppw` (design_kernel's contract).
[[nodiscard]] DesignResult design_for_target(const DesignRequest& request);

}  // namespace sphdrp::design::detail
