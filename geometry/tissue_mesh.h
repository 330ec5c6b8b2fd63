#pragma once
// The predicted tissue as a surface: cell positions -> OpenVDB particles-to-level-set -> a
// morphological closing (dilate to fill the lattice's holes, erode back to the tissue boundary)
// -> volume-to-mesh. The result is closed and manifold and encloses about the cells' volume.

#include "core/types.h"
#include "geometry/triangle_mesh.h"

namespace condor {

/// Lengths in units of h, the median nearest-neighbour distance of the cells (l0 when the tissue
/// is undeformed), so that contracted tissue gets the same surface as uncontracted tissue.
struct TissueSurfaceOptions {
  double particle_radius = 1.0;  ///< spheres of radius R = this * h fill every FCC hole (> 0.71)
  /// The erosion stops this * h short of the dilation. Calibrated so that an undeformed box of
  /// cells encloses cells * l0^3/sqrt(2); the tests then find cylinders and deformed lattices
  /// within 2% of core's cell volumes. (Half the FCC (100) spacing, 0.354, would be the answer
  /// for a flat surface; eroding the bumpy union of spheres moves further in.)
  double boundary_offset = 0.48;
  double voxel = 0.2;  ///< voxel edge of the level set, * h
};

/// Closed, outward-oriented surface of the tissue formed by cells at `positions_um` (#cells by 3,
/// µm) cast at spacing l0_um. Throws InvalidInput for no cells, a non-finite position, l0 not
/// positive, or a tissue too large for the level set at this resolution.
TriangleMesh tissue_surface(const Points& positions_um, double l0_um);
TriangleMesh tissue_surface(const Points& positions_um, double l0_um,
                            const TissueSurfaceOptions& options);

}  // namespace condor
