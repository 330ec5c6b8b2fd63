#pragma once
// Nematic order of headless cell orientations (liquid-crystal order parameters).
//
//   Q = < 3/2 s s^T - 1/2 I >  over a set of cells
//
// Its largest eigenvalue S is the order (1: all parallel; 0: isotropic), its eigenvector the
// director. The order about a given axis n is n^T Q n = < P2(s . n) > = < 3/2 (s.n)^2 - 1/2 >.

#include <Eigen/Core>

#include <span>

#include "core/types.h"

namespace condor {

struct NematicOrder {
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  double order = 0.0;             ///< largest eigenvalue of Q
  Vec3 director = Vec3::UnitX();  ///< its unit eigenvector (sign arbitrary)
};

/// Q, order and director over `cells` (empty span: all rows of orientations, #cells by 3, unit).
/// Throws InvalidInput if there are no cells.
NematicOrder nematic_order(const Points& orientations, std::span<const Index> cells = {});

/// < P2(s . n) > over `cells` (empty: all), n = axis normalised. 1: all along the axis,
/// 0: isotropic, -1/2: all perpendicular. Throws InvalidInput for a zero or non-finite axis.
double axial_order(const Points& orientations, std::span<const Index> cells, const Vec3& axis);

/// Fraction of `cells` (empty: all) whose orientation is within angle_rad of the axis (headless:
/// s and -s count the same).
double fraction_within_angle(const Points& orientations, std::span<const Index> cells,
                             const Vec3& axis, double angle_rad);

/// Unit vector along axis; throws InvalidInput naming `what` if the axis is zero or not finite.
Vec3 unit_axis(const Vec3& axis, const char* what = "axis");

}  // namespace condor
