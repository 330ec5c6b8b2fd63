#include "core/contraction.h"

#include <gtest/gtest.h>

#include <numbers>

#include "core/analytic_region.h"
#include "core/error.h"
#include "core/lattice.h"

namespace condor {
namespace {

Points scaled_about(const Points& x, const Vec3& centre, const Vec3& factors) {
  Points y = x;
  for (Eigen::Index c = 0; c < x.rows(); ++c)
    for (int a = 0; a < 3; ++a) y(c, a) = centre[a] + factors[a] * (x(c, a) - centre[a]);
  return y;
}

Lattice lattice_of(const Region& r, double l0) {
  LatticeParams p;
  p.l0 = l0;
  return build_fcc_lattice(r, p);
}

TEST(Contraction, FootprintOfACastWellIsTheWellArea) {
  // The footprint's discs overhang the outermost sites by about half a bond, and the sites stand
  // up to half a projected spacing inside the wall: within 3% of pi R^2 for R = 30 l0.
  const double l0 = 100.0, R = 3000.0;
  const CylinderRegion well(R, 300.0);
  const Lattice L = lattice_of(well, l0);
  EXPECT_NEAR(footprint_area(L, L.reference_positions), std::numbers::pi * R * R,
              0.03 * std::numbers::pi * R * R);
  EXPECT_NEAR(equivalent_radius(std::numbers::pi * 4.0), 2.0, 1e-12);
}

TEST(Contraction, UniformInPlaneScalingGivesItsRadialContraction) {
  const double l0 = 100.0;
  const CylinderRegion well(2500.0, 300.0);
  const Lattice L = lattice_of(well, l0);
  for (double lambda : {0.9, 0.7, 0.5}) {
    const Points x =
        scaled_about(L.reference_positions, Vec3::Zero(), Vec3(lambda, lambda, lambda));
    // Disc radii scale with the bonds, so the area scales by lambda^2 up to rasterisation
    // (pixels of l0/8 against a radius of 25 l0: < 1% of the contraction).
    EXPECT_NEAR(radial_contraction(L, x), 1.0 - lambda, 0.01) << "lambda = " << lambda;
  }
  EXPECT_NEAR(radial_contraction(L, L.reference_positions), 0.0, 1e-12);
}

TEST(Contraction, WidthAtCentreOfAnIShape) {
  const IShapeRegion ishape(IShape{});
  const Lattice L = lattice_of(ishape, 200.0);
  const double w0 = width_at_centre(L, L.reference_positions, Vec3::UnitX(), Vec3::UnitY());
  // The cast slab spans the centre strip (3000 µm) less up to one site spacing h = l0/sqrt(2) at
  // each side.
  EXPECT_LE(w0, IShape{}.centre_width);
  EXPECT_GE(w0, IShape{}.centre_width - 2.0 * 200.0 / std::sqrt(2.0));
  const Points x = scaled_about(L.reference_positions, Vec3::Zero(), Vec3(1.0, 0.6, 1.0));
  EXPECT_NEAR(width_contraction(L, x, Vec3::UnitX(), Vec3::UnitY()), 0.4, 1e-9);
  EXPECT_THROW(width_at_centre(L, x, Vec3::Zero(), Vec3::UnitY()), InvalidInput);
}

}  // namespace
}  // namespace condor
