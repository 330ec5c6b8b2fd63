#include "core/energy.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rng.h"
#include "core/spring_energy.h"

#include "test_shapes.h"

namespace condor {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// One spring of cast length l0 = 100 µm, kappa = 1, Delta = 0.5, along x.
struct OneSpring {
  double k = 1.0, l0 = 100.0, d = 0.5;
  Vec3 xi{0, 0, 0}, xj{100, 0, 0};
  double energy(const Vec3& si, const Vec3& sj) const {
    return spring_energy(k, l0, d, xi, xj, si, sj);
  }
};

TEST(SpringEnergy, BothCellsParallelToTheSpringLeaveItsRestLength) {
  // c_i = c_j = 1: l_u = l0 (1 - d/2 (2 - 1 - 1)) = l0, so a spring of length l0 has E = 0.
  OneSpring s;
  EXPECT_EQ(s.energy(Vec3::UnitX(), Vec3::UnitX()), 0.0);
  EXPECT_EQ(s.energy(-Vec3::UnitX(), Vec3::UnitX()), 0.0);
}

TEST(SpringEnergy, BothCellsPerpendicular) {
  // c = 0: l_u = l0 (1 - d) = 50, r = 50, E = 1/2 * 50^2 = 1250.
  OneSpring s;
  EXPECT_NEAR(s.energy(Vec3::UnitY(), Vec3::UnitZ()), 1250.0, 1e-12 * 1250.0);
}

TEST(SpringEnergy, BothCellsAt45Degrees) {
  // c^2 = 1/2: l_u = l0 (1 - d/2) = 75, r = 25, E = 312.5.
  OneSpring s;
  const Vec3 diag = Vec3(1, 1, 0).normalized();
  EXPECT_NEAR(s.energy(diag, Vec3(1, 0, -1).normalized()), 312.5, 1e-12 * 312.5);
}

TEST(SpringEnergy, OneParallelOnePerpendicularAndStretched) {
  // c_i = 1, c_j = 0: l_u = l0 (1 - d/2) = 75; at |l| = 120: r = 45, E = 1012.5.
  OneSpring s;
  s.xj = Vec3(0, 120, 0);
  EXPECT_NEAR(s.energy(Vec3::UnitY(), Vec3::UnitX()), 1012.5, 1e-12 * 1012.5);
  EXPECT_NEAR(spring_tension(s.k, s.l0, s.d, s.xi, s.xj, Vec3::UnitY(), Vec3::UnitX()), 45.0,
              1e-12);
}

TEST(Energy, ZeroForZeroDeltaOnTheCastLattice) {
  const auto region = testing::small_box(100.0, 4, 3, 2);
  const Model m = make_model(region, testing::params(100.0, 0.0));
  const State s = cast_state(m.lattice, 7);
  const EnergyParts e = energy_parts(m, s);
  // Springs at exactly their rest length, up to rounding of the site coordinates.
  EXPECT_LT(e.elastic, 1e-20 * double(m.lattice.springs()));
  EXPECT_EQ(e.cells_outside, 0u);
}

TEST(Energy, TotalIsTheSumOfSpringEnergiesPlusPenalty) {
  const auto region = testing::small_box(100.0, 3, 3, 2);
  Model m = make_model(region, testing::params(100.0, 0.6));
  State s = cast_state(m.lattice, 3);
  s.positions(0, 0) -= 1.0e4;  // far outside the working area
  double sum = 0.0;
  for (std::size_t sp = 0; sp < m.lattice.springs(); ++sp) {
    const Index i = m.lattice.spring_i[sp], j = m.lattice.spring_j[sp];
    const auto k = m.lattice.kind[sp];
    sum += spring_energy(m.lattice.stiffness(k), m.lattice.rest_length(k), m.lattice.delta[sp],
                         s.positions.row(i).transpose(), s.positions.row(j).transpose(),
                         s.orientations.row(i).transpose(), s.orientations.row(j).transpose());
  }
  const EnergyParts e = energy_parts(m, s);
  EXPECT_NEAR(e.elastic, sum, 1e-12 * sum);
  EXPECT_EQ(e.cells_outside, 1u);
  EXPECT_DOUBLE_EQ(e.penalty, m.penalty);
  EXPECT_DOUBLE_EQ(total_energy(m, s), e.elastic + e.penalty);
}

// Perturb every cell of the cast state: positions by up to `jitter` µm, orientations random.
State jittered_state(const Lattice& L, double jitter, std::uint64_t seed) {
  State s = cast_state(L, seed);
  Rng rng(seed, 99);
  for (Eigen::Index c = 0; c < s.positions.rows(); ++c)
    for (int a = 0; a < 3; ++a) s.positions(c, a) += jitter * (2.0 * rng.uniform() - 1.0);
  return s;
}

TEST(Energy, LocalMoveChangeEqualsDifferenceOfTotals) {
  const auto region = testing::small_box(100.0, 3, 3, 3);
  const Model m = make_model(region, testing::params(100.0, 0.7));
  State s = jittered_state(m.lattice, 10.0, 11);
  Rng rng(5, 0);
  const auto n = static_cast<Index>(m.lattice.cells());
  int moved_outside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const auto c = static_cast<Index>(rng.next_u64() % std::uint64_t(n));
    Vec3 x = s.positions.row(c).transpose();
    for (int a = 0; a < 3; ++a) x[a] += 60.0 * (2.0 * rng.uniform() - 1.0);
    const Vec3 o =
        (trial % 3 == 0) ? Vec3(s.orientations.row(c).transpose()) : uniform_on_sphere(rng);
    const double before = total_energy(m, s);
    const double local = move_energy_change(m, s, c, x, o);
    State after = s;
    after.positions.row(c) = x.transpose();
    after.orientations.row(c) = o.transpose();
    const double total = total_energy(m, after) - before;
    moved_outside += m.working_area.inside(x) ? 0 : 1;
    // Relative 1e-12, plus the rounding of the two totals themselves (a few ulps of E).
    EXPECT_NEAR(local, total, 1e-12 * std::abs(total) + 8.0 * kEps * before) << "trial " << trial;
    if (trial % 2 == 0) s = after;  // walk on so later moves start from new states
  }
  EXPECT_GT(moved_outside, 0) << "the moves should also exercise the penalty";
}

TEST(Energy, GradientMatchesCentralFiniteDifferences) {
  const auto region = testing::small_box(100.0, 2, 2, 2);
  const Model m = make_model(region, testing::params(100.0, 0.8));
  const State s = jittered_state(m.lattice, 15.0, 21);
  Points gx, gs;
  energy_gradient(m, s, gx, gs);
  const double h = 1e-4;  // µm and radians; truncation O(h^2 E''') is far below the tolerance
  Rng rng(1, 2);
  for (int t = 0; t < 40; ++t) {
    const auto c = static_cast<Index>(rng.next_u64() % m.lattice.cells());
    const int a = int(rng.next_u64() % 3);
    State p = s, q = s;
    p.positions(c, a) += h;
    q.positions(c, a) -= h;
    const double fd = (energy_parts(m, p).elastic - energy_parts(m, q).elastic) / (2 * h);
    EXPECT_NEAR(gx(c, a), fd, 1e-6 * (std::abs(fd) + 1.0))
        << "position cell " << c << " axis " << a;

    // Orientation: along a random tangent t, s(e) = normalise(s + e t) has ds/de = t at e = 0.
    const Vec3 si = s.orientations.row(c).transpose();
    Vec3 tangent = uniform_on_sphere(rng);
    tangent = (tangent - tangent.dot(si) * si).normalized();
    p = s;
    q = s;
    p.orientations.row(c) = (si + h * tangent).normalized().transpose();
    q.orientations.row(c) = (si - h * tangent).normalized().transpose();
    const double fds = (energy_parts(m, p).elastic - energy_parts(m, q).elastic) / (2 * h);
    const double analytic = gs.row(c).dot(tangent.transpose());
    EXPECT_NEAR(analytic, fds, 1e-6 * (std::abs(fds) + 1.0)) << "orientation cell " << c;
    EXPECT_NEAR(gs.row(c).dot(si.transpose()), 0.0, 1e-9 * (gs.row(c).norm() + 1.0))
        << "orientation gradient must be tangent to the sphere";
  }
}

TEST(Energy, InvariantUnderHeadlessFlipRotationAndTranslation) {
  const auto region = testing::small_box(100.0, 3, 2, 2);
  Model m = make_model(region, testing::params(100.0, 0.5));
  m.working_area = WorkingAreaMask::everywhere();  // rigid motions move cells out of the mold
  const State s = jittered_state(m.lattice, 20.0, 4);
  const double e0 = total_energy(m, s);
  ASSERT_GT(e0, 0.0);

  State flipped = s;
  for (Eigen::Index c = 0; c < s.orientations.rows(); c += 2) flipped.orientations.row(c) *= -1.0;
  EXPECT_NEAR(total_energy(m, flipped), e0, 1e-12 * e0);

  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  State rotated = s;
  rotated.positions = (s.positions * R.transpose()).eval();
  rotated.orientations = (s.orientations * R.transpose()).eval();
  EXPECT_NEAR(total_energy(m, rotated), e0, 1e-11 * e0);

  State moved = s;
  moved.positions.rowwise() += Eigen::RowVector3d(1234.5, -77.0, 5.0e3);
  EXPECT_NEAR(total_energy(m, moved), e0, 1e-11 * e0);
}

TEST(Energy, SameResultAtVerySmallAndVeryLargeScales) {
  // E scales as l0^2 for the same dimensionless configuration.
  for (double l0 : {1e-3, 1.0, 1e4}) {
    const auto region = testing::small_box(l0, 2, 2, 2);
    Model m = make_model(region, testing::params(l0, 0.4));
    State s = jittered_state(m.lattice, 0.1 * l0, 9);
    const double e = energy_parts(m, s).elastic / (l0 * l0);
    const auto ref_region = testing::small_box(1.0, 2, 2, 2);
    Model ref = make_model(ref_region, testing::params(1.0, 0.4));
    State r = jittered_state(ref.lattice, 0.1, 9);
    EXPECT_NEAR(e, energy_parts(ref, r).elastic, 1e-10 * e) << "l0 = " << l0;
  }
}

}  // namespace
}  // namespace condor
