#include "core/lattice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "core/analytic_region.h"
#include "core/error.h"

#include "test_shapes.h"

namespace condor {
namespace {

LatticeParams lp(double l0 = 100.0) {
  LatticeParams p;
  p.l0 = l0;
  return p;
}

TEST(Lattice, BulkCellsHaveTwelveNearestAndSixNextNearestSprings) {
  const auto region = testing::small_box(100.0, 4, 4, 4);
  const Lattice L = build_fcc_lattice(region, lp());
  const Vec3 centre = region.bounds().centre();
  int bulk = 0;
  for (std::size_t c = 0; c < L.cells(); ++c) {
    const Vec3 p = L.reference_positions.row(Index(c)).transpose();
    // The box is 4a wide; a next-nearest neighbour is a away: keep cells a clear of every face.
    if ((p - centre).cwiseAbs().maxCoeff() > 0.99 * L.cube_edge()) continue;
    ++bulk;
    ASSERT_EQ(L.neighbour_count[c], kMaxNeighbours);
    int nn = 0, nnn = 0;
    for (int k = 0; k < L.neighbour_count[c]; ++k) {
      const Index j = L.neighbour[c * kMaxNeighbours + std::size_t(k)];
      const Index s = L.neighbour_spring[c * kMaxNeighbours + std::size_t(k)];
      const double d = (L.reference_positions.row(j) - L.reference_positions.row(Index(c))).norm();
      EXPECT_NEAR(d, L.rest_length(L.kind[std::size_t(s)]), 1e-9);
      (L.kind[std::size_t(s)] == SpringKind::nearest ? nn : nnn)++;
    }
    EXPECT_EQ(nn, 12);
    EXPECT_EQ(nnn, 6);
  }
  EXPECT_GT(bulk, 10);
}

TEST(Lattice, RestLengthsAndStiffnessesFollowTheSpringKind) {
  const auto region = testing::small_box(50.0, 2, 2, 2);
  LatticeParams p = lp(50.0);
  p.kappa_nn = 2.0;
  p.kappa_ratio = 0.4;
  const Lattice L = build_fcc_lattice(region, p);
  EXPECT_DOUBLE_EQ(L.rest_length(SpringKind::nearest), 50.0);
  EXPECT_DOUBLE_EQ(L.rest_length(SpringKind::next_nearest), std::sqrt(2.0) * 50.0);
  EXPECT_DOUBLE_EQ(L.stiffness(SpringKind::nearest), 2.0);
  EXPECT_DOUBLE_EQ(L.stiffness(SpringKind::next_nearest), 0.8);
}

TEST(Lattice, CellCountMatchesVolumeOverSiteVolume) {
  // 4 sites per cubic cell of edge a: N ~ V / (a^3 / 4), up to surface terms O(N^(2/3)): the
  // box is 24.6 x 20.6 x 16.6 site spacings, each face adds at most half a layer (~3% each).
  const auto region = testing::small_box(100.0, 12.3, 10.3, 8.3);
  const Lattice L = build_fcc_lattice(region, lp());
  const double V = region.bounds().extent().prod();
  const double expected = V / L.volume_per_site();
  EXPECT_NEAR(double(L.cells()), expected, 0.15 * expected);
  EXPECT_GT(L.springs(), 8 * L.cells());  // about 9 per cell in the bulk
}

TEST(Lattice, SpringsAreUniqueAndOrdered) {
  const auto region = testing::small_box(100.0, 3, 3, 3);
  const Lattice L = build_fcc_lattice(region, lp());
  std::set<std::pair<Index, Index>> seen;
  for (std::size_t s = 0; s < L.springs(); ++s) {
    EXPECT_LT(L.spring_i[s], L.spring_j[s]);
    EXPECT_TRUE(seen.insert({L.spring_i[s], L.spring_j[s]}).second);
  }
  std::size_t slots = 0;
  for (auto n : L.neighbour_count) slots += n;
  EXPECT_EQ(slots, 2 * L.springs());
}

TEST(Lattice, NoSpringJoinsTwoCellsOfOneColour) {
  const auto region = testing::small_box(100.0, 5, 4, 3);
  const Lattice L = build_fcc_lattice(region, lp());
  std::set<int> colours;
  for (std::size_t s = 0; s < L.springs(); ++s) {
    EXPECT_NE(L.colour[std::size_t(L.spring_i[s])], L.colour[std::size_t(L.spring_j[s])]);
  }
  for (auto c : L.colour) colours.insert(c);
  EXPECT_EQ(colours.size(), std::size_t(kColours));
}

TEST(Lattice, ColourIsTheCosetOfTwiceTheFccLattice) {
  // Translating a site by a vector of 2 * FCC keeps its colour; by (1,1,0) or (2,0,0) it does not.
  const std::array<std::int32_t, 3> s{3, -1, 4};
  EXPECT_EQ(fcc_colour(s), fcc_colour({s[0] + 2, s[1] + 2, s[2]}));
  EXPECT_EQ(fcc_colour(s), fcc_colour({s[0] - 4, s[1], s[2]}));
  EXPECT_NE(fcc_colour(s), fcc_colour({s[0] + 1, s[1] + 1, s[2]}));
  EXPECT_NE(fcc_colour(s), fcc_colour({s[0], s[1], s[2] + 2}));
}

TEST(Lattice, TetheredCellsAreFlaggedFixed) {
  const PillarBoxRegion region(PillarBox{});
  LatticeParams p = lp(200.0);
  const Lattice L = build_fcc_lattice(region, p);
  std::size_t fixed = 0;
  for (std::size_t c = 0; c < L.cells(); ++c) {
    const Vec3 x = L.reference_positions.row(Index(c)).transpose();
    EXPECT_EQ(L.fixed[c] != 0, region.in_tether(x));
    EXPECT_TRUE(region.in_working_area(x));
    fixed += L.fixed[c];
  }
  EXPECT_GT(fixed, 0u);
  EXPECT_LT(fixed, L.cells() / 4);
}

TEST(Lattice, CellDeltaFieldGivesEachSpringTheMeanOfItsEnds) {
  const auto region = testing::small_box(100.0, 2, 2, 2);
  Lattice L = build_fcc_lattice(region, lp());
  Eigen::VectorXd d(Eigen::Index(L.cells()));
  for (Eigen::Index c = 0; c < d.size(); ++c) d[c] = 0.1 + 0.8 * double(c) / double(d.size());
  set_cell_delta(L, d);
  for (std::size_t s = 0; s < L.springs(); ++s)
    EXPECT_DOUBLE_EQ(L.delta[s], 0.5 * (d[L.spring_i[s]] + d[L.spring_j[s]]));
  d[0] = 1.0;
  EXPECT_THROW(set_cell_delta(L, d), InvalidInput);
  EXPECT_THROW(set_cell_delta(L, Eigen::VectorXd::Zero(3)), InvalidInput);
}

void expect_invalid(const Region& region, const LatticeParams& p, const std::string& needle) {
  try {
    build_fcc_lattice(region, p);
    FAIL() << "expected InvalidInput mentioning '" << needle << "'";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Lattice, BadParametersNameTheParameterAndValue) {
  const auto region = testing::small_box(100.0, 2, 2, 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LatticeParams p = lp();
  p.delta = 1.0;
  expect_invalid(region, p, "delta = 1");
  p.delta = -0.1;
  expect_invalid(region, p, "delta = -0.1");
  p.delta = nan;
  expect_invalid(region, p, "delta = nan");
  p = lp(0.0);
  expect_invalid(region, p, "l0 = 0");
  p = lp(nan);
  expect_invalid(region, p, "l0 = nan");
  p = lp();
  p.kappa_nn = -1.0;
  expect_invalid(region, p, "kappa_nn = -1");
  p = lp();
  p.kappa_ratio = 0.0;
  expect_invalid(region, p, "kappa_ratio = 0");
}

// A ball of radius 1 µm off every lattice site inside a box of 1 mm: no site falls in it.
class TinyBallRegion final : public Region {
 public:
  Aabb bounds() const override { return {Vec3(0, 0, 0), Vec3(1000, 1000, 1000)}; }
  bool in_working_area(const Vec3& p) const override {
    const double h = 100.0 / std::sqrt(2.0);
    return (p - Vec3(500.0 + 0.3 * h, 500.0 + 0.2 * h, 500.0 + 0.1 * h)).norm() < 1.0;
  }
  bool in_tether(const Vec3&) const override { return false; }
};

TEST(Lattice, RegionWithoutLatticePointIsRefused) {
  expect_invalid(TinyBallRegion(), lp(), "no lattice site");
}

TEST(Lattice, MoreCellsThanTheLimitAreRefused) {
  const auto region = testing::small_box(100.0, 4, 4, 4);
  LatticeParams p = lp();
  p.max_cells = 10;
  expect_invalid(region, p, "more than the limit of 10 cells");
}

TEST(Lattice, AstronomicalCoordinatesAreRefusedNotScanned) {
  const BoxRegion huge(Aabb{Vec3(0, 0, 0), Vec3(1e9, 1e9, 1e9)});
  expect_invalid(huge, lp(), "check the units");
}

TEST(Lattice, ReportsItsMemory) {
  const auto region = testing::small_box(100.0, 4, 4, 4);
  const Lattice L = build_fcc_lattice(region, lp());
  const double per_cell = double(L.bytes()) / double(L.cells());
  EXPECT_GT(per_cell, 150.0);
  EXPECT_LT(per_cell, double(estimated_bytes_per_cell()));
}

}  // namespace
}  // namespace condor
