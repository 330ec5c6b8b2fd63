#pragma once
// Common value types of condor's core: Eigen matrices are the currency between modules.

#include <Eigen/Core>

#include <cstdint>

namespace condor {

using Vec3 = Eigen::Vector3d;

/// #points by 3, one row per cell, x y z contiguous (row-major) so that a cell's coordinates
/// share a cache line in the solvers' neighbour gathers.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Index of a cell or spring. 32 bits: a lattice of 2^31 cells would not fit in memory anyway.
using Index = std::int32_t;

}  // namespace condor
