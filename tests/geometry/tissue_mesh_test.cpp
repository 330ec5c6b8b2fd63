#include "geometry/tissue_mesh.h"

#include <gtest/gtest.h>

#include "core/analytic_region.h"
#include "core/deformation.h"
#include "core/error.h"
#include "core/lattice.h"
#include "geometry/check_mesh.h"

namespace condor {
namespace {

// Issue 5: the tissue surface is closed, manifold, outward (passes the CGAL checks) and encloses
// within 5% of the cells' volume, sum_i v0 det F_i (core's cell_volumes), deformed or not.
void expect_surface_matches_cells(const Lattice& lattice, const Points& positions) {
  const TriangleMesh surface = tissue_surface(positions, lattice.l0);
  const MeshCheck c = check_mesh(surface);
  EXPECT_TRUE(c.sound()) << c.problems();
  const double cells = cell_volumes(lattice, positions).sum();
  EXPECT_NEAR(c.volume, cells, 0.05 * cells) << "ratio " << c.volume / cells;
}

TEST(TissueSurface, BoxOfCellsUndeformedAndDeformed) {
  const BoxRegion box(Aabb{Vec3(0, 0, 0), Vec3(1500, 1000, 600)});
  const Lattice lattice = build_fcc_lattice(box, LatticeParams{});
  ASSERT_GT(lattice.cells(), 1000u);
  expect_surface_matches_cells(lattice, lattice.reference_positions);
  // Uniform contraction by 30% in every direction.
  expect_surface_matches_cells(lattice, Points(0.7 * lattice.reference_positions));
  // Anisotropic: 40% narrower in x, 10% taller in z, sheared in y.
  Points sheared = lattice.reference_positions;
  sheared.col(0) *= 0.6;
  sheared.col(2) *= 1.1;
  sheared.col(1) += 0.2 * sheared.col(2);
  expect_surface_matches_cells(lattice, sheared);
}

TEST(TissueSurface, CylinderOfCells) {
  const CylinderRegion well(1000.0, 300.0);
  const Lattice lattice = build_fcc_lattice(well, LatticeParams{});
  expect_surface_matches_cells(lattice, lattice.reference_positions);
}

TEST(TissueSurface, BadInput) {
  EXPECT_THROW(tissue_surface(Points(0, 3), 100.0), InvalidInput);
  Points p = Points::Zero(4, 3);
  EXPECT_THROW(tissue_surface(p, 0.0), InvalidInput);
  p(2, 1) = std::nan("");
  EXPECT_THROW(tissue_surface(p, 100.0), InvalidInput);
}

}  // namespace
}  // namespace condor
