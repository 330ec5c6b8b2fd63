// The annealer's sweep kernel (core/sweep.h) and whole ground-state searches (core/ground_state.h)
// on the pillar mold (core/analytic_region.h PillarBoxRegion) at the paper's size, ~60,000 cells,
// Delta = 0.8. Rates are "trial moves": one proposed update of one cell, evaluated and accepted or
// rejected. scripts/bench_anneal.sh runs these and records the medians.

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <map>
#include <memory>

#include "core/analytic_region.h"
#include "core/energy.h"
#include "core/ground_state.h"
#include "core/sweep.h"

namespace condor {
namespace {

// The pillar mold, its box scaled in x and y by `scale` (cells grow as scale^2); at scale 1
// (10000 x 5000 x 850 µm) it holds 60,991 cells, the paper's run had 59,891.
PillarBox pillar_mold(double scale) {
  PillarBox s;
  s.height = 850.0;
  s.length *= scale;
  s.width *= scale;
  s.pillar_x *= scale;
  s.pillar_y *= scale;
  return s;
}

struct Fixture {
  std::unique_ptr<PillarBoxRegion> region;
  Model model;
  AnnealPlan plan;
  State state;
};

const Fixture& fixture(double scale) {
  static std::map<double, std::unique_ptr<Fixture>> cache;
  auto& f = cache[scale];
  if (!f) {
    f = std::make_unique<Fixture>();
    f->region = std::make_unique<PillarBoxRegion>(pillar_mold(scale));
    ModelParams p;
    p.lattice.delta = 0.8;
    f->model = make_model(*f->region, p);
    f->plan = make_anneal_plan(f->model);
    f->state = cast_state(f->model.lattice, 1);
  }
  return *f;
}

// Sweeps at a mid-anneal temperature and ranges (acceptance ~0.4), threads = range(0).
void BM_Sweep(benchmark::State& bench, double scale) {
  const Fixture& f = fixture(scale);
  State s = f.state;
  SweepParams p;
  p.eta = 50.0;
  p.position_range = 5.0;
  p.orientation_range = 0.3;
  tbb::task_arena arena(int(bench.range(0)));
  std::uint64_t trials = 0, accepted = 0;
  for (auto _ : bench) {
    arena.execute([&] {
      const SweepStats st = sweep(f.plan, s, p);
      trials += st.total_trials();
      accepted += st.total_accepted();
    });
    ++p.sweep;
  }
  bench.counters["cells"] = double(f.model.lattice.cells());
  bench.counters["trial_moves_per_s"] =
      benchmark::Counter(double(trials), benchmark::Counter::kIsRate);
  bench.counters["acceptance"] = double(accepted) / double(trials);
  bench.counters["ns_per_cell_sweep"] =
      benchmark::Counter(double(f.model.lattice.cells()) * double(bench.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_Sweep, pillar60k, 1.0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Cost growth: ~10k, ~100k, ~1M cells (scale^2 * 59.6k), 2 threads.
BENCHMARK_CAPTURE(BM_Sweep, cells10k, 0.41)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Sweep, cells100k, 1.295)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Sweep, cells1M, 4.1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

// A whole search with a preset on the pillar mold at `scale`, once; reports the energy reached.
// range(0) is the seed.
void BM_GroundState(benchmark::State& bench, const char* preset, double scale) {
  const Fixture& f = fixture(scale);
  GroundStateOptions o;
  o.preset = preset;
  o.seed = std::uint64_t(bench.range(0));
  GroundStateResult r;
  for (auto _ : bench) r = find_ground_state(f.model, f.state, o);
  bench.counters["cells"] = double(f.model.lattice.cells());
  bench.counters["energy"] = r.energy.total();
  bench.counters["cells_outside"] = double(r.energy.cells_outside);
  bench.counters["trial_moves"] = double(r.trial_moves);
}
BENCHMARK_CAPTURE(BM_GroundState, fast_pillar60k, "fast", 1.0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_GroundState, paper_pillar60k, "paper", 1.0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_GroundState, thorough_pillar60k, "thorough", 1.0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_GroundState, fast_cells1M, "fast", 4.1)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
// A quarter-size mold (~15k cells) where `thorough` finishes in minutes.
BENCHMARK_CAPTURE(BM_GroundState, fast_pillar15k, "fast", 0.5)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_GroundState, thorough_pillar15k, "thorough", 0.5)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace condor
