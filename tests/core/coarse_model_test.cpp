#include "core/coarse_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/analytic_region.h"
#include "core/energy.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/sweep.h"

#include "test_shapes.h"

namespace condor {
namespace {

constexpr double kL0 = 100.0;

Model box_model(double delta) {
  return make_model(testing::small_box(kL0, 6, 5, 4), testing::params(kL0, delta));
}

TEST(CoarseModel, IsTheFccLatticeOfTwiceTheSpacingOnFineSites) {
  const Model fine = box_model(0.5);
  const CoarseModel coarse = coarsen_model(fine);
  const Lattice& C = coarse.model.lattice;
  const Lattice& L = fine.lattice;
  ASSERT_EQ(C.cells(), coarse.fine_of.size());
  // One coset of 2 FCC (index 8): about an eighth of the cells, the largest coset.
  EXPECT_GE(8 * C.cells(), L.cells());
  EXPECT_LT(double(C.cells()), 0.2 * double(L.cells()));
  EXPECT_EQ(C.l0, 2.0 * kL0);
  for (std::size_t c = 0; c < C.cells(); ++c) {
    EXPECT_EQ(C.reference_positions.row(Index(c)), L.reference_positions.row(coarse.fine_of[c]));
  }
  // Every coarse spring has its rest length in the cast state (2 l0 or 2 sqrt2 l0): the sites
  // form an FCC lattice, and the colouring is valid (make_anneal_plan checks it).
  std::size_t bulk = 0;
  for (std::size_t s = 0; s < C.springs(); ++s) {
    const double len =
        (C.reference_positions.row(C.spring_j[s]) - C.reference_positions.row(C.spring_i[s]))
            .norm();
    EXPECT_NEAR(len, C.rest_length(C.kind[s]), 1e-9 * len);
    EXPECT_EQ(C.delta[s], 0.5);  // a uniform Delta stays exact
  }
  for (std::size_t c = 0; c < C.cells(); ++c) bulk += C.neighbour_count[c] == kMaxNeighbours;
  EXPECT_GT(bulk, 0u);
  EXPECT_NO_THROW(make_anneal_plan(coarse.model));
  EXPECT_EQ(coarse.model.penalty, fine.penalty);
  EXPECT_EQ(C.kappa_nn, L.kappa_nn);
  EXPECT_EQ(C.kappa_ratio, L.kappa_ratio);
}

TEST(CoarseModel, TetheredCellsStayTetheredAndDeltaFieldsAreAveraged) {
  PillarBox shape;
  shape.length = 3000;
  shape.width = 2000;
  shape.height = 400;
  shape.pillar_radius = 250;
  shape.pillar_x = 1000;
  shape.pillar_y = 600;
  const PillarBoxRegion region(shape);
  Model fine = make_model(region, testing::params(kL0, 0.3));
  Eigen::VectorXd d(Index(fine.lattice.cells()));
  for (Index c = 0; c < d.size(); ++c) d[c] = c % 2 == 0 ? 0.2 : 0.6;
  set_cell_delta(fine.lattice, d);
  const CoarseModel coarse = coarsen_model(fine);
  const Lattice& C = coarse.model.lattice;
  std::size_t fixed = 0;
  for (std::size_t c = 0; c < C.cells(); ++c) {
    EXPECT_EQ(C.fixed[c], fine.lattice.fixed[std::size_t(coarse.fine_of[c])]);
    fixed += C.fixed[c];
  }
  EXPECT_GT(fixed, 0u);
  // Fine springs join an even and an odd cell (index parity is not site parity, so they mix):
  // every coarse Delta lies between the field's extremes.
  for (double v : C.delta) {
    EXPECT_GE(v, 0.2);
    EXPECT_LE(v, 0.6);
  }
}

TEST(CoarseModel, ProlongationReproducesAnAffineDeformationExactly) {
  // Each fine site is a coarse site, the midpoint of a coarse spring or the centre of a coarse
  // octahedron; averaging the corners' displacements is exact for x -> A x + b.
  const Model fine = box_model(0.5);
  const CoarseModel coarse = coarsen_model(fine);
  Eigen::Matrix3d A;
  A << 0.7, 0.1, 0.0, -0.05, 0.8, 0.02, 0.0, 0.03, 0.8;
  // About the box centre, so that every cell stays >= 40 µm inside the box (a contraction, as a
  // gel's): prolongation pulls cells that would land outside the working area back in.
  const Vec3 centre = 0.5 * (fine.lattice.reference_positions.colwise().minCoeff() +
                             fine.lattice.reference_positions.colwise().maxCoeff())
                                .transpose();
  const Vec3 b = centre - A * centre + Vec3(12.0, -7.0, 0.0);
  State cs = cast_state(coarse.model.lattice, 3);
  Rng rng(7, 0);
  for (Index c = 0; c < cs.positions.rows(); ++c) {
    cs.positions.row(c) = (A * cs.positions.row(c).transpose() + b).transpose();
    cs.orientations.row(c) = Vec3(rng.uniform() < 0.5 ? -1.0 : 1.0, 0.0, 0.0).transpose();
  }
  const State fs = prolongate_state(fine, coarse, cs);
  const Lattice& L = fine.lattice;
  for (Index c = 0; c < Index(L.cells()); ++c) {
    const Vec3 want = A * L.reference_positions.row(c).transpose() + b;
    EXPECT_NEAR((fs.positions.row(c).transpose() - want).norm(), 0.0, 1e-9) << "cell " << c;
    // Headless orientations: +x and -x are the same cell and average to +-x, never to 0.
    EXPECT_NEAR(std::abs(fs.orientations(c, 0)), 1.0, 1e-12) << "cell " << c;
  }
  EXPECT_NO_THROW(validate_state(L, fs));
  const State back = restrict_state(coarse, fs);
  EXPECT_TRUE(back.positions == cs.positions);
  EXPECT_TRUE(back.orientations == cs.orientations);
}

TEST(CoarseModel, ProlongatedCellsStayInTheWorkingArea) {
  // A coarse state stretched by 30% beyond the box: fine cells interpolated or extrapolated
  // outside the working area are moved back along their displacement; coarse cells are not
  // touched (they are the coarse solution).
  const Model fine = box_model(0.5);
  const CoarseModel coarse = coarsen_model(fine);
  State cs = cast_state(coarse.model.lattice, 3);
  cs.positions *= 1.3;
  const State fs = prolongate_state(fine, coarse, cs);
  std::vector<std::uint8_t> is_coarse(fine.lattice.cells(), 0);
  for (Index f : coarse.fine_of) is_coarse[std::size_t(f)] = 1;
  std::size_t moved_back = 0;
  for (Index c = 0; c < Index(fine.lattice.cells()); ++c) {
    if (is_coarse[std::size_t(c)]) continue;
    const Vec3 x = fs.positions.row(c).transpose();
    EXPECT_TRUE(fine.working_area.inside(x)) << "cell " << c;
    moved_back += (x - 1.3 * fine.lattice.reference_positions.row(c).transpose()).norm() > 1e-6;
  }
  EXPECT_GT(moved_back, 0u);
}

TEST(CoarseModel, ProlongationKeepsTheDisplacementOfCellsItMovesBackInside) {
  // A thin slab contracted to 60% in its plane (cells at the ends move by 5 l0) and thickened by
  // 20%, so that the extrapolated top and bottom layers land beyond the walls. A cell moved back
  // inside must stay near its contracted place: pulling it back towards its cast site, as the
  // first multilevel version did, left cells up to several l0 behind their neighbours, and at
  // 1M cells cost 7x the ground-state energy in stretched springs (docs/annealing.md).
  const Model fine = make_model(testing::small_box(kL0, 24, 6, 3), testing::params(kL0, 0.5));
  const CoarseModel coarse = coarsen_model(fine);
  const Vec3 centre = 0.5 * (fine.lattice.reference_positions.colwise().minCoeff() +
                             fine.lattice.reference_positions.colwise().maxCoeff())
                                .transpose();
  const Eigen::Vector3d scale(0.6, 0.6, 1.2);
  auto contracted = [&](const Vec3& x) { return Vec3(centre + scale.cwiseProduct(x - centre)); };
  // The coarse cells stay inside the box (as a coarse solution's do): thickened up to 1 µm from
  // the walls.
  const double top = 3 * std::sqrt(2.0) * kL0;
  State cs = cast_state(coarse.model.lattice, 3);
  for (Index c = 0; c < cs.positions.rows(); ++c) {
    Vec3 x = contracted(cs.positions.row(c).transpose());
    x.z() = std::clamp(x.z(), 1.0, top - 1.0);
    cs.positions.row(c) = x.transpose();
    ASSERT_TRUE(fine.working_area.inside(x));
  }
  const State fs = prolongate_state(fine, coarse, cs);
  std::vector<std::uint8_t> is_coarse(fine.lattice.cells(), 0);
  for (Index f : coarse.fine_of) is_coarse[std::size_t(f)] = 1;
  std::size_t moved_back = 0;
  double largest_shift = 0.0, worst_in_plane = 0.0;
  for (Index c = 0; c < Index(fine.lattice.cells()); ++c) {
    if (is_coarse[std::size_t(c)]) continue;
    const Vec3 cast = fine.lattice.reference_positions.row(c).transpose();
    const Vec3 want = contracted(cast);
    const Vec3 x = fs.positions.row(c).transpose();
    EXPECT_TRUE(fine.working_area.inside(x)) << "cell " << c;
    largest_shift = std::max(largest_shift, (want - cast).head<2>().norm());
    if ((x - want).norm() < 1e-6 || std::abs(x.z() - want.z()) < 1e-6) continue;
    ++moved_back;
    worst_in_plane = std::max(worst_in_plane, (x - want).head<2>().norm());
  }
  EXPECT_GT(largest_shift, 4.0 * kL0);
  EXPECT_GT(moved_back, 10u);
  EXPECT_LT(worst_in_plane, 0.75 * kL0);
}

TEST(CoarseModel, RestrictionOfTheCastStateIsACastStateOfTheCoarseLattice) {
  const Model fine = box_model(0.2);
  const CoarseModel coarse = coarsen_model(fine);
  const State fs = cast_state(fine.lattice, 11);
  const State cs = restrict_state(coarse, fs);
  EXPECT_TRUE(cs.positions == coarse.model.lattice.reference_positions);
  EXPECT_NO_THROW(validate_state(coarse.model.lattice, cs));
  // At the cast positions the coarse springs are at rest length; only the orientation terms
  // contribute: E = sum k/2 (l0 Delta/2 (2 - c_i^2 - c_j^2))^2 >= 0, finite.
  const double e = total_energy(coarse.model, cs);
  EXPECT_TRUE(std::isfinite(e));
  EXPECT_GT(e, 0.0);
}

}  // namespace
}  // namespace condor
