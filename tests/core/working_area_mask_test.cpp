#include "core/working_area_mask.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/analytic_region.h"
#include "core/error.h"
#include "core/lattice.h"

namespace condor {
namespace {

TEST(WorkingAreaMask, VolumeOfASampledCylinderConvergesWithTheVoxel) {
  const CylinderRegion well(1000.0, 200.0);
  const double exact = std::numbers::pi * 1000.0 * 1000.0 * 200.0;
  // Voxel-centre sampling: the error is a surface term, O(voxel / radius) at worst.
  const WorkingAreaMask m = WorkingAreaMask::sample(well, 10.0);
  EXPECT_NEAR(m.inside_volume(), exact, 0.02 * exact);
  EXPECT_TRUE(m.inside(Vec3(0, 0, 100)));
  EXPECT_FALSE(m.inside(Vec3(990, 990, 100)));
  EXPECT_FALSE(m.inside(Vec3(0, 0, -50)));
  EXPECT_FALSE(m.inside(Vec3(1e12, 0, 0)));
  EXPECT_FALSE(m.inside(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 100)));
}

TEST(WorkingAreaMask, CastLatticeSitesAreAlwaysInside) {
  const CylinderRegion well(1000.0, 200.0);
  LatticeParams p;
  p.l0 = 100.0;
  const Lattice L = build_fcc_lattice(well, p);
  // A coarse voxel misclassifies sites near the wall, until they are marked.
  WorkingAreaMask m = WorkingAreaMask::sample(well, 150.0);
  m.mark_inside(L.reference_positions);
  for (Eigen::Index c = 0; c < L.reference_positions.rows(); ++c)
    EXPECT_TRUE(m.inside(L.reference_positions.row(c).transpose())) << "cell " << c;
}

TEST(WorkingAreaMask, EverywhereIsInsideEverywhere) {
  const WorkingAreaMask m = WorkingAreaMask::everywhere();
  EXPECT_TRUE(m.inside(Vec3(1e30, -1e30, 0)));
}

TEST(WorkingAreaMask, BadVoxelIsRefused) {
  const CylinderRegion well(1000.0, 200.0);
  EXPECT_THROW(WorkingAreaMask::sample(well, 0.0), InvalidInput);
  EXPECT_THROW(WorkingAreaMask::sample(well, std::numeric_limits<double>::quiet_NaN()),
               InvalidInput);
  EXPECT_THROW(WorkingAreaMask::sample(well, 1e-4), InvalidInput);  // > 2^34 voxels
}

TEST(WorkingAreaMask, StepAlongWallsSlidesAlongTheWallsItMeets) {
  // The box [0, 100]^3 µm in 1 µm voxels. A step that crosses one wall keeps its components
  // along that wall; one that leaves through an edge keeps the component along the edge; one
  // through a corner keeps nothing.
  const BoxRegion box(Aabb{Vec3(0, 0, 0), Vec3(100, 100, 100)});
  const WorkingAreaMask m = WorkingAreaMask::sample(box, 1.0);
  const Vec3 from(99.0, 50.0, 99.0);
  EXPECT_EQ(step_along_walls(m, from, Vec3(103.0, 52.0, 98.0)), Vec3(99.0, 52.0, 98.0));
  EXPECT_EQ(step_along_walls(m, from, Vec3(103.0, 52.0, 104.0)), Vec3(99.0, 52.0, 99.0));
  EXPECT_EQ(step_along_walls(m, Vec3(99.0, 99.0, 99.0), Vec3(103.0, 104.0, 105.0)),
            Vec3(99.0, 99.0, 99.0));
  EXPECT_EQ(step_along_walls(m, Vec3(1.0, 50.0, 50.0), Vec3(-2.0, 60.0, 40.0)),
            Vec3(1.0, 60.0, 40.0));
  // A NaN step stays where it was.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(step_along_walls(m, from, Vec3(nan, nan, nan)), from);
}

}  // namespace
}  // namespace condor
