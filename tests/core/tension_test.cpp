#include "core/tension.h"

#include <gtest/gtest.h>

#include "core/energy.h"

#include "test_shapes.h"

namespace condor {
namespace {

TEST(Tension, CastLatticeWithPerpendicularCellsIsUnderTensionDeltaKappaL0) {
  // All cells along z; an in-plane nearest-neighbour spring has c = 0, l_u = l0 (1 - Delta), so
  // at its cast length l0 its tension is kappa_NN l0 Delta; a spring along... none is along z in
  // FCC, but (1,0,1)-type bonds have c^2 = 1/2 and T = kappa l0 Delta / 2.
  const double l0 = 100.0, d = 0.3;
  const auto region = testing::small_box(l0, 3, 3, 3);
  const Model m = make_model(region, testing::params(l0, d));
  State s = cast_state(m.lattice, 1);
  s.orientations.rowwise() = Eigen::RowVector3d(0, 0, 1);
  const Eigen::VectorXd t = spring_tension(m.lattice, s);
  for (std::size_t sp = 0; sp < m.lattice.springs(); ++sp) {
    const Vec3 l =
        (s.positions.row(m.lattice.spring_j[sp]) - s.positions.row(m.lattice.spring_i[sp]))
            .transpose();
    const double c2 = std::pow(l.normalized().z(), 2);
    const double k = m.lattice.stiffness(m.lattice.kind[sp]);
    const double rest = m.lattice.rest_length(m.lattice.kind[sp]);
    EXPECT_NEAR(t[Eigen::Index(sp)], k * rest * d * (1.0 - c2), 1e-9 * rest);
  }
}

TEST(Tension, CellTensionSumsItsSpringsOverKappaL0) {
  const double l0 = 80.0;
  const auto region = testing::small_box(l0, 2, 3, 2);
  const Model m = make_model(region, testing::params(l0, 0.6));
  const State s = cast_state(m.lattice, 5);
  const Eigen::VectorXd t = spring_tension(m.lattice, s);
  const Eigen::VectorXd tbar = cell_tension(m.lattice, s);
  // Every spring has two ends: sum_i T_bar_i = 2 sum_s T_s / (kappa_NN l0).
  EXPECT_NEAR(tbar.sum(), 2.0 * t.sum() / (m.lattice.kappa_nn * l0), 1e-10 * std::abs(tbar.sum()));
  double by_hand = 0.0;
  for (int k = 0; k < m.lattice.neighbour_count[0]; ++k)
    by_hand += t[m.lattice.neighbour_spring[std::size_t(k)]];
  EXPECT_NEAR(tbar[0], by_hand / l0, 1e-12 * std::abs(by_hand));
}

}  // namespace
}  // namespace condor
