// The local energy change of one trial move on a ~60,000-cell lattice: the quantity every
// Metropolis step evaluates (issue 3). The annealer's packed sweep kernel is measured in
// sweep_benchmark.cpp; this is the reference path through core/energy.h.

#include <benchmark/benchmark.h>

#include <vector>

#include "core/analytic_region.h"
#include "core/energy.h"
#include "core/rng.h"

namespace condor {
namespace {

// A pillar mold at l0 = 100 µm sized for about 60,000 cells (the paper's 59,891).
const Model& pillar_model() {
  static const Model model = [] {
    PillarBox box;
    box.length = 10000.0;
    box.width = 5000.0;
    box.height = 850.0;
    ModelParams p;
    p.lattice.l0 = 100.0;
    p.lattice.delta = 0.8;
    return make_model(PillarBoxRegion(box), p);
  }();
  return model;
}

void BM_MoveEnergyChange(benchmark::State& bstate) {
  const Model& m = pillar_model();
  const State s = cast_state(m.lattice, 1);
  const auto n = static_cast<std::uint64_t>(m.lattice.cells());
  // Pre-drawn proposals so that the loop measures the energy, not the generator.
  Rng rng(2, 0);
  std::vector<Index> cell(4096);
  std::vector<Vec3> x(4096), o(4096);
  for (std::size_t t = 0; t < cell.size(); ++t) {
    cell[t] = static_cast<Index>(rng.next_u64() % n);
    x[t] = s.positions.row(cell[t]).transpose() + 10.0 * uniform_on_sphere(rng);
    o[t] = uniform_on_sphere(rng);
  }
  std::size_t t = 0;
  for (auto _ : bstate) {
    benchmark::DoNotOptimize(move_energy_change(m, s, cell[t], x[t], o[t]));
    t = (t + 1) & 4095;
  }
  bstate.SetItemsProcessed(bstate.iterations());
  bstate.counters["cells"] = double(n);
  bstate.counters["bytes_per_cell"] = double(m.lattice.bytes()) / double(n);
}
BENCHMARK(BM_MoveEnergyChange);

void BM_TotalEnergy(benchmark::State& bstate) {
  const Model& m = pillar_model();
  const State s = cast_state(m.lattice, 1);
  for (auto _ : bstate) benchmark::DoNotOptimize(total_energy(m, s));
  bstate.SetItemsProcessed(bstate.iterations() * std::int64_t(m.lattice.springs()));
}
BENCHMARK(BM_TotalEnergy)->Unit(benchmark::kMillisecond);

void BM_Gradient(benchmark::State& bstate) {
  const Model& m = pillar_model();
  const State s = cast_state(m.lattice, 1);
  Points gx, gs;
  for (auto _ : bstate) {
    energy_gradient(m, s, gx, gs);
    benchmark::DoNotOptimize(gx.data());
  }
  bstate.SetItemsProcessed(bstate.iterations() * std::int64_t(m.lattice.cells()));
}
BENCHMARK(BM_Gradient)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace condor
