#pragma once
// The small design problem several design tests share: the 1D line, support radius 3.1 dx.

#include "sphdrp/design/design.hpp"
#include "sphdrp/lattice/lattice.hpp"

namespace sphdrp::test {

inline design::DesignRequest line_request() {
  design::DesignRequest r;
  r.lattice = LatticeKind::line;
  r.radius = 3.1;
  return r;
}

}  // namespace sphdrp::test
