#pragma once
// Small analytic lattices shared by the core tests.

#include "core/analytic_region.h"
#include "core/model.h"

namespace condor::testing {

/// A free box of about nx * ny * nz cubic cells of edge a = sqrt(2) l0.
inline BoxRegion small_box(double l0, double nx, double ny, double nz) {
  const double a = std::sqrt(2.0) * l0;
  return BoxRegion(Aabb{Vec3(0, 0, 0), Vec3(nx * a, ny * a, nz * a)});
}

inline ModelParams params(double l0, double delta) {
  ModelParams p;
  p.lattice.l0 = l0;
  p.lattice.delta = delta;
  return p;
}

}  // namespace condor::testing
