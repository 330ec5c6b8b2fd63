#pragma once
// Contraction of the gel, measured as the experiments measure it (paper, Sec. III): from the top
// view (xy plane).

#include "core/lattice.h"
#include "core/types.h"

namespace condor {

/// Area of the top-view footprint of the tissue, µm^2: the union of discs around the cells
/// projected on the xy plane, each of radius half its mean bond length (the radius at which discs
/// around the cast lattice's projected square grid just cover the plane), rasterised at l0 / 8 or
/// finer. Because the disc radius scales with the local bond length, a uniform contraction scales
/// the area exactly.
double footprint_area(const Lattice& lattice, const Points& positions);

/// Radius of the circle of the same area as the footprint, µm (how the paper converts assay
/// areas to radii).
double equivalent_radius(double area);

/// Delta r / r0 of a free-floating gel: 1 - r / r0 with r, r0 the equivalent radii of the current
/// and cast footprints (0.3 = 30% smaller than cast).
double radial_contraction(const Lattice& lattice, const Points& positions);

/// Width of the tissue across width_axis, in the slab of cells whose cast position lies within
/// l0 of the centre of the cast lattice along long_axis, µm (extent of those cells' current
/// positions along width_axis). Axes need not be unit; throws InvalidInput if zero.
double width_at_centre(const Lattice& lattice, const Points& positions, const Vec3& long_axis,
                       const Vec3& width_axis);

/// 1 - w / w0, with w the width at the centre now and w0 the cast one.
double width_contraction(const Lattice& lattice, const Points& positions, const Vec3& long_axis,
                         const Vec3& width_axis);

}  // namespace condor
