#include "core/deformation.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/analytic_region.h"
#include "core/error.h"

#include "test_shapes.h"

namespace condor {
namespace {

Lattice box_lattice(double l0 = 100.0) {
  LatticeParams p;
  p.l0 = l0;
  return build_fcc_lattice(testing::small_box(l0, 6, 4, 3), p);
}

TEST(Deformation, CastCellsHaveTheVolumePerSite) {
  const Lattice L = box_lattice();
  const Eigen::VectorXd v = cell_volumes(L, L.reference_positions);
  for (Eigen::Index c = 0; c < v.size(); ++c) EXPECT_NEAR(v[c], L.volume_per_site(), 1e-9 * v[c]);
}

TEST(Deformation, AffineDeformationScalesVolumesByItsDeterminant) {
  const Lattice L = box_lattice();
  Eigen::Matrix3d F;
  F << 0.8, 0.1, 0.0, 0.0, 0.9, 0.05, 0.02, 0.0, 0.7;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  const Points x = (L.reference_positions * (R * F).transpose()).eval();
  const Eigen::VectorXd v = cell_volumes(L, x);
  // Exact for an affine map (least squares is exact), for all cells whose bonds span 3D.
  int exact = 0;
  for (Eigen::Index c = 0; c < v.size(); ++c) {
    if (L.neighbour_count[std::size_t(c)] >= 6) {
      exact += std::abs(v[c] - L.volume_per_site() * F.determinant()) < 1e-9 * v[c];
    }
  }
  EXPECT_GT(exact, int(0.9 * double(v.size())));
}

TEST(Deformation, CrossSectionOfABoxIsItsWidthTimesHeight) {
  const double l0 = 100.0;
  const auto region = testing::small_box(l0, 10, 4, 3);
  LatticeParams p;
  p.l0 = l0;
  const Lattice L = build_fcc_lattice(region, p);
  const double bin = 2.0 * L.cube_edge();
  const CrossSectionProfile prof =
      cross_section_profile(L, L.reference_positions, Vec3::UnitX(), bin);
  ASSERT_GE(prof.area.size(), 3u);
  // Interior bins: cells there carry volume a^3/4 each, N per bin ~ (bin * W * H) / v0, so the
  // area is the cross-section of the lattice's own extent (site volumes tile space).
  double sum = 0.0;
  for (double a : prof.area) sum += a * bin;
  EXPECT_NEAR(sum, double(L.cells()) * L.volume_per_site(), 1e-9 * sum);
  // Sites tile space: each x-plane of sites covers (rows_y h) x (rows_z h), h = a / 2 the site
  // spacing along an axis. Planes move whole between neighbouring bins at bin edges, so compare
  // the mean over interior bins (one plane in the 4 per bin of each: 25% / bins).
  const double h = 0.5 * L.cube_edge();
  const Vec3 lo = L.reference_positions.colwise().minCoeff().transpose();
  const Vec3 hi = L.reference_positions.colwise().maxCoeff().transpose();
  const double expected = (hi.y() - lo.y() + h) * (hi.z() - lo.z() + h);
  double interior = 0.0;
  for (std::size_t b = 1; b + 1 < prof.area.size(); ++b) interior += prof.area[b];
  const double bins = double(prof.area.size() - 2);
  EXPECT_NEAR(interior / bins, expected, (0.25 / bins + 0.01) * expected);
  EXPECT_THROW(cross_section_profile(L, L.reference_positions, Vec3::Zero(), bin), InvalidInput);
  EXPECT_THROW(cross_section_profile(L, L.reference_positions, Vec3::UnitX(), 0.0), InvalidInput);
}

}  // namespace
}  // namespace condor
