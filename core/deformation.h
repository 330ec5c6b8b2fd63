#pragma once
// Local deformation of the tissue measured from the spring network: per-cell volumes and the
// cross-sectional area profile along an axis.

#include <Eigen/Core>

#include <span>
#include <vector>

#include "core/lattice.h"
#include "core/types.h"

namespace condor {

/// Volume of the gel around each cell, µm^3: v0 |det F_i|, with v0 = l0^3/sqrt(2) the volume per
/// FCC site and F_i the least-squares deformation gradient of the cell's springs,
///   F_i = (sum_j dx_ij dX_ij^T) (sum_j dX_ij dX_ij^T)^-1,  dX reference, dx current bond vectors.
/// Cells whose bonds do not span 3D (too few neighbours) use (mean bond stretch)^3 instead.
/// #cells.
Eigen::VectorXd cell_volumes(const Lattice& lattice, const Points& positions);

struct CrossSectionProfile {
  std::vector<double> position;  ///< bin centres along the axis, µm
  std::vector<double> area;      ///< cross-sectional area of the tissue in each bin, µm^2
};

/// Cross-sectional area along a unit axis: cells (empty span: all) are binned by the projection of
/// their current position on the axis in bins of bin_width µm; area = sum of cell volumes in the
/// bin / bin_width. Throws InvalidInput for a zero axis, a bin width <= 0, or no cells.
CrossSectionProfile cross_section_profile(const Lattice& lattice, const Points& positions,
                                          const Vec3& axis, double bin_width,
                                          std::span<const Index> cells = {});

}  // namespace condor
