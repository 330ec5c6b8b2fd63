#include "core/nematic_order.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/error.h"
#include "core/rng.h"

namespace condor {
namespace {

Points repeated(const Vec3& s, int n) {
  Points p(n, 3);
  p.rowwise() = s.normalized().transpose();
  return p;
}

TEST(NematicOrder, PerfectlyAlignedCellsHaveOrderOneAlongTheirAxis) {
  Points s = repeated(Vec3(1, 1, 0), 50);
  for (Eigen::Index c = 0; c < s.rows(); c += 2) s.row(c) *= -1.0;  // headless
  const NematicOrder q = nematic_order(s);
  EXPECT_NEAR(q.order, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(q.director.dot(Vec3(1, 1, 0).normalized())), 1.0, 1e-12);
  EXPECT_NEAR(axial_order(s, {}, Vec3(1, 1, 0)), 1.0, 1e-12);
  EXPECT_NEAR(axial_order(s, {}, Vec3(0, 0, 3)), -0.5, 1e-12);
  EXPECT_NEAR(q.Q.trace(), 0.0, 1e-12);
}

TEST(NematicOrder, IsotropicCellsHaveOrderNearZero) {
  Rng rng(11, 0);
  const int n = 20000;
  Points s(n, 3);
  for (int c = 0; c < n; ++c) s.row(c) = uniform_on_sphere(rng).transpose();
  // The largest eigenvalue of Q of n random directions is O(1/sqrt(n)) = 0.007; allow 4x.
  EXPECT_LT(nematic_order(s).order, 0.03);
  EXPECT_NEAR(axial_order(s, {}, Vec3::UnitX()), 0.0, 0.03);
  // Fraction within 20 degrees of an axis, both ends: 1 - cos(20 deg) = 0.0603.
  EXPECT_NEAR(fraction_within_angle(s, {}, Vec3::UnitZ(), 20.0 * std::numbers::pi / 180.0),
              1.0 - std::cos(20.0 * std::numbers::pi / 180.0), 0.006);
}

TEST(NematicOrder, SubsetsSelectCells) {
  Points s(4, 3);
  s << 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  const std::vector<Index> first_two{0, 1};
  EXPECT_NEAR(axial_order(s, first_two, Vec3::UnitX()), 1.0, 1e-15);
  EXPECT_NEAR(fraction_within_angle(s, {}, Vec3::UnitX(), 0.1), 0.5, 1e-15);
  const std::vector<Index> last_two{2, 3};
  // Two perpendicular cells in the yz plane: Q has eigenvalues 1/4, 1/4, -1/2.
  EXPECT_NEAR(nematic_order(s, last_two).order, 0.25, 1e-12);
}

TEST(NematicOrder, BadAxisOrEmptySetIsRefused) {
  const Points s = repeated(Vec3::UnitX(), 3);
  EXPECT_THROW(axial_order(s, {}, Vec3::Zero()), InvalidInput);
  EXPECT_THROW(axial_order(s, {}, Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0)),
               InvalidInput);
  EXPECT_THROW(nematic_order(Points(0, 3)), InvalidInput);
}

}  // namespace
}  // namespace condor
