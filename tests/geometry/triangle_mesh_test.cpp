#include "geometry/triangle_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tests/geometry/test_meshes.h"

namespace condor {
namespace {

TEST(EnclosedVolume, ExactForPolyhedraWhereverTheyAre) {
  // A box 10 mm from the origin (coordinates in µm): the volume must not lose digits to the
  // large coordinates. 1e-12 relative: rounding of a few hundred products only.
  const Vec3 lo(1e4, -2e4, 3e4), hi(1e4 + 120.0, -2e4 + 70.0, 3e4 + 45.0);
  const TriangleMesh box = testing::box_mesh(lo, hi);
  const double v_box = (hi - lo).prod();
  EXPECT_NEAR(enclosed_volume(box), v_box, 1e-12 * v_box);
  // A prism (cylinder with n sides): n/2 r^2 sin(2 pi/n) h.
  const int n = 24;
  const double r = 300.0, h = 850.0;
  const TriangleMesh prism = testing::cylinder_mesh(Vec3(5e3, 5e3, 0.0), r, 0.0, h, n);
  const double v_prism = 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n) * h;
  EXPECT_NEAR(enclosed_volume(prism), v_prism, 1e-12 * v_prism);
  // Two bodies add up.
  const std::vector<TriangleMesh> both = {box, prism};
  EXPECT_NEAR(enclosed_volume(merge_meshes(both)), v_box + v_prism, 1e-12 * (v_box + v_prism));
}

TEST(EnclosedVolume, NegativeInsideOutAndZeroWhenEmpty) {
  TriangleMesh box = testing::box_mesh(Vec3(0, 0, 0), Vec3(2, 3, 4));
  box.faces.col(1).swap(box.faces.col(2));  // every face turned: the normals point inwards
  EXPECT_NEAR(enclosed_volume(box), -24.0, 1e-12 * 24.0);
  EXPECT_EQ(enclosed_volume(TriangleMesh{}), 0.0);
}

}  // namespace
}  // namespace condor
