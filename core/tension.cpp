#include "core/tension.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/spring_energy.h"

namespace condor {

Eigen::VectorXd spring_tension(const Lattice& L, const State& st) {
  const auto ns = static_cast<Eigen::Index>(L.springs());
  Eigen::VectorXd t(ns);
  tbb::parallel_for(Eigen::Index{0}, ns, [&](Eigen::Index s) {
    const Index i = L.spring_i[std::size_t(s)], j = L.spring_j[std::size_t(s)];
    const SpringKind k = L.kind[std::size_t(s)];
    t[s] = spring_tension(L.stiffness(k), L.rest_length(k), L.delta[std::size_t(s)],
                          st.positions.row(i).transpose(), st.positions.row(j).transpose(),
                          st.orientations.row(i).transpose(), st.orientations.row(j).transpose());
  });
  return t;
}

Eigen::VectorXd cell_tension(const Lattice& L, const State& st) {
  const Eigen::VectorXd t = spring_tension(L, st);
  const auto nc = static_cast<Eigen::Index>(L.cells());
  Eigen::VectorXd tbar(nc);
  const double scale = 1.0 / (L.kappa_nn * L.l0);
  tbb::parallel_for(Eigen::Index{0}, nc, [&](Eigen::Index c) {
    const std::size_t base = std::size_t(c) * kMaxNeighbours;
    double sum = 0.0;
    for (int n = 0; n < L.neighbour_count[std::size_t(c)]; ++n) {
      sum += t[L.neighbour_spring[base + std::size_t(n)]];
    }
    tbar[c] = sum * scale;
  });
  return tbar;
}

}  // namespace condor
