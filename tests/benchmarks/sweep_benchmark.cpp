// The annealer's sweep kernel (core/sweep.h) and whole ground-state searches (core/ground_state.h)
// on the pillar mold (core/analytic_region.h PillarBoxRegion) at the paper's size, ~60,000 cells,
// Delta = 0.8. Rates are "trial moves": one proposed update of one cell, evaluated and accepted or
// rejected. scripts/bench_anneal.sh runs these and records the medians.

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <time.h>
#include <utility>

#include "core/analytic_region.h"
#include "core/energy.h"
#include "core/ground_state.h"
#include "core/rng.h"
#include "core/spring_evaluator.h"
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

// The model and cast state. The sweep benchmarks' AnnealPlan is made on first use (plan_of):
// the whole-search benchmarks make their own, and a second one in the fixture would add ~100
// bytes per cell to the peak memory they report.
struct Fixture {
  std::unique_ptr<PillarBoxRegion> region;
  Model model;
  mutable std::unique_ptr<AnnealPlan> plan;
  State state;
};

// `excluded_volume`: with the excluded-volume term at its default parameters (docs/model.md).
const Fixture& fixture(double scale, bool excluded_volume = false) {
  static std::map<std::pair<double, bool>, std::unique_ptr<Fixture>> cache;
  auto& f = cache[{scale, excluded_volume}];
  if (!f) {
    f = std::make_unique<Fixture>();
    f->region = std::make_unique<PillarBoxRegion>(pillar_mold(scale));
    ModelParams p;
    p.lattice.delta = 0.8;
    p.excluded_volume.enabled = excluded_volume;
    f->model = make_model(*f->region, p);
    f->state = cast_state(f->model.lattice, 1);
  }
  return *f;
}

const AnnealPlan& plan_of(const Fixture& f) {
  if (!f.plan) f.plan = std::make_unique<AnnealPlan>(make_anneal_plan(f.model));
  return *f.plan;
}

// The sweep benchmarks' parameters: a mid-anneal temperature and ranges, Cauchy proposals with
// three scales, no cap. With trials_per_visit per cell visit (position, orientation, both).
SweepParams sweep_params(std::array<int, 3> trials_per_visit) {
  SweepParams p;
  p.eta = 50.0;
  p.position_range = 5.0;
  p.orientation_range = 0.3;
  p.trials = trials_per_visit;
  return p;
}
constexpr std::array<int, 3> kDefaultTrials = {1, 2, 1};
constexpr std::array<int, 3> kFastTrials = {1, 3, 0};

// Every iteration of a sweep benchmark starts from the same state and draws the same random
// numbers, so that it does the same work: the cast state after kWarmSweeps sweeps at the
// benchmark's parameters (kernel sweeps, which are bit-identical on every instruction set and
// thread count, so every run and ISA starts from the same bits). Continuing one state over
// however many iterations Google Benchmark picks would measure a different stretch of the anneal
// in each run (the acceptance drifts from 0.66 to 0.61 over the first 25 sweeps from the cast
// state), and the first sweep of a fresh workspace pays its page faults (2x a later one).
constexpr int kWarmSweeps = 20;
const State& warm_state(const Fixture& f) {
  static std::map<const Fixture*, std::unique_ptr<State>> cache;
  auto& w = cache[&f];
  if (!w) {
    w = std::make_unique<State>(f.state);
    SweepParams p = sweep_params(kDefaultTrials);
    SweepWorkspace workspace;
    for (int i = 0; i < kWarmSweeps; ++i, ++p.sweep) sweep(plan_of(f), *w, p, workspace);
  }
  return *w;
}

// The CPU time of the calling thread, s: a one-thread sweep runs entirely on it (a task_arena of
// one slot has no worker), so it counts what the sweep computed and not the time another
// process held the core.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// One kernel sweep (core/sweep.h) of `state` with sweep counter kWarmSweeps: the sweep that
// would follow the warm-up.
SweepStats kernel_sweep(const Fixture& f, State& state, SweepParams p, SweepWorkspace& workspace) {
  p.sweep = kWarmSweeps;
  return sweep(plan_of(f), state, p, workspace);
}

// Sweeps of the warm state, threads = range(0), with the given trials per cell visit: the
// kernel's default 1/2/1 or the `fast` preset's 1/3/0. Every iteration restores the warm state
// (not timed) and runs the same sweep.
void BM_Sweep(benchmark::State& bench, double scale, std::array<int, 3> trials_per_visit,
              bool excluded_volume = false) {
  const Fixture& f = fixture(scale, excluded_volume);
  const State& warm = warm_state(f);
  State s = warm;
  const SweepParams p = sweep_params(trials_per_visit);
  tbb::task_arena arena(int(bench.range(0)));
  SweepWorkspace workspace;          // kept across sweeps, as the annealer keeps it
  kernel_sweep(f, s, p, workspace);  // the workspace's first use, untimed
  std::uint64_t trials = 0, accepted = 0;
  for (auto _ : bench) {
    bench.PauseTiming();
    s = warm;
    bench.ResumeTiming();
    arena.execute([&] {
      const SweepStats st = kernel_sweep(f, s, p, workspace);
      trials += st.total_trials();
      accepted += st.total_accepted();
    });
  }
  bench.counters["cells"] = double(f.model.lattice.cells());
  bench.counters["trial_moves_per_s"] =
      benchmark::Counter(double(trials), benchmark::Counter::kIsRate);
  bench.counters["acceptance"] = double(accepted) / double(trials);
  bench.counters["ns_per_cell_sweep"] =
      benchmark::Counter(double(f.model.lattice.cells()) * double(bench.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_Sweep, pillar60k, 1.0, kDefaultTrials)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(30)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Sweep, pillar60k_excluded_volume, 1.0, kDefaultTrials, true)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Sweep, pillar60k_fast_trials, 1.0, kFastTrials)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(30)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Cost growth: ~10k, ~100k, ~1M cells (scale^2 * 59.6k), 2 threads.
BENCHMARK_CAPTURE(BM_Sweep, cells10k, 0.41, kDefaultTrials)
    ->Arg(2)
    ->Iterations(100)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Sweep, cells100k, 1.295, kDefaultTrials)
    ->Arg(2)
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Sweep, cells1M, 4.1, kDefaultTrials)
    ->Arg(2)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The plain scalar implementation of the paper's move that the lane kernel is measured against:
// one cell at a time in lattice order, each trial's local energy recomputed from all of the cell's
// springs (up to 18) in double precision with the paper's spring (spring::Spring, the formula the
// model's cell_energy_at evaluates) plus the working-area penalty, the cell's current energy kept
// between trials, Metropolis acceptance. The same proposals as the kernel (Cauchy, one of the
// scales {r, r/10, r/100} per trial, an orientation turned towards a direction uniform on the
// sphere), the same trial order (orientation, position, both; a tethered cell's position and
// both trials become orientation trials), the same temperature and ranges, with libm's tan, sin,
// cos and exp. No tables or caches beyond the model's neighbour table: what a competent plain
// implementation computes, and nothing slowed down.
Vec3 row(const Points& p, Index i) {
  return p.row(i).transpose();
}

class ScalarReference {
 public:
  ScalarReference(const Model& m, const SweepParams& p) : m_(m), p_(p) {
    for (int kind = 0; kind < 2; ++kind) {
      stiffness_[kind] = m.lattice.stiffness(SpringKind(kind));
      rest_length_[kind] = m.lattice.rest_length(SpringKind(kind));
    }
    for (int i = 0; i < 3; ++i) scale_[i] = std::pow(0.1, double(i));
  }

  // The local energy of `cell` at position x and orientation s: its springs and its penalty.
  double local_energy(const State& st, Index cell, const Vec3& x, const Vec3& s) const {
    const Lattice& L = m_.lattice;
    const std::size_t base = std::size_t(cell) * kMaxNeighbours;
    double e = m_.working_area.inside(x) ? 0.0 : m_.penalty;
    const spring::Vector<double> xi{x.x(), x.y(), x.z()}, si{s.x(), s.y(), s.z()};
    for (int n = 0; n < L.neighbour_count[std::size_t(cell)]; ++n) {
      const auto j = std::size_t(L.neighbour[base + std::size_t(n)]);
      const auto sp = std::size_t(L.neighbour_spring[base + std::size_t(n)]);
      const auto kind = std::size_t(L.kind[sp]);
      const double* xj = st.positions.data() + 3 * j;
      const double* sj = st.orientations.data() + 3 * j;
      e += spring::Spring<double>{stiffness_[kind], rest_length_[kind], L.delta[sp]}.energy(
          xi, {xj[0], xj[1], xj[2]}, si, {sj[0], sj[1], sj[2]});
    }
    return e;
  }

  // One sweep of `st` with the stream `rng`; adds to trials and accepted.
  void sweep(State& st, Rng& rng, std::uint64_t& trials, std::uint64_t& accepted) const {
    const Lattice& L = m_.lattice;
    const auto n = static_cast<Index>(L.cells());
    const auto scale = [&] { return scale_[rng.next_u64() % 3]; };
    const auto cauchy = [&](double r) {
      return r * std::tan(std::numbers::pi * (rng.uniform() - 0.5));
    };
    for (Index c = 0; c < n; ++c) {
      Vec3 x = row(st.positions, c), s = row(st.orientations, c);
      double current = local_energy(st, c, x, s);
      const auto try_move = [&](const Vec3& x_new, const Vec3& s_new) {
        const double proposed = local_energy(st, c, x_new, s_new);
        ++trials;
        if (metropolis_accept(proposed - current, p_.eta, rng.uniform())) {
          x = x_new;
          s = s_new;
          current = proposed;
          ++accepted;
        }
      };
      const auto turned = [&](double k) {
        const Vec3 t = s + cauchy(p_.orientation_range * k) * uniform_on_sphere(rng);
        return t.norm() > 0.0 ? Vec3(t.normalized()) : s;
      };
      const bool tethered = L.fixed[std::size_t(c)] != 0;
      const int orientation_trials = p_.trials[1] + (tethered ? p_.trials[2] : 0);
      for (int t = 0; t < orientation_trials; ++t) try_move(x, turned(scale()));
      if (!tethered) {
        for (int t = 0; t < p_.trials[0] + p_.trials[2]; ++t) {
          const double k = scale(), r = p_.position_range * k;
          const Vec3 x_new = x + Vec3(cauchy(r), cauchy(r), cauchy(r));
          try_move(x_new, t < p_.trials[0] ? s : turned(k));
        }
      }
      st.positions.row(c) = x.transpose();
      st.orientations.row(c) = s.transpose();
    }
  }

 private:
  const Model& m_;
  SweepParams p_;
  double stiffness_[2], rest_length_[2], scale_[3];
};

// The seed of the reference's stream: fixed, so that every iteration repeats the same sweep.
constexpr std::uint64_t kReferenceSeed = 7;

// The scalar reference alone, one thread, from the warm state, same trial mix as BM_Sweep.
void BM_SweepScalarReference(benchmark::State& bench, double scale,
                             std::array<int, 3> trials_per_visit) {
  const Fixture& f = fixture(scale);
  const State& warm = warm_state(f);
  const ScalarReference reference(f.model, sweep_params(trials_per_visit));
  // The reference's local energy is the model's (core/energy.h, cell_energy), bit for bit.
  for (Index c = 0; c < Index(f.model.lattice.cells()); c += 97) {
    if (reference.local_energy(warm, c, row(warm.positions, c), row(warm.orientations, c)) !=
        cell_energy(f.model, warm, c)) {
      bench.SkipWithError("the reference's local energy differs from cell_energy");
      return;
    }
  }
  State s = warm;
  std::uint64_t trials = 0, accepted = 0;
  for (auto _ : bench) {
    bench.PauseTiming();
    s = warm;
    Rng rng(kReferenceSeed, 0);
    bench.ResumeTiming();
    reference.sweep(s, rng, trials, accepted);
  }
  bench.counters["cells"] = double(f.model.lattice.cells());
  bench.counters["trial_moves_per_s"] =
      benchmark::Counter(double(trials), benchmark::Counter::kIsRate);
  bench.counters["acceptance"] = double(accepted) / double(trials);
}
BENCHMARK_CAPTURE(BM_SweepScalarReference, pillar60k, 1.0, kDefaultTrials)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_SweepScalarReference, pillar60k_fast_trials, 1.0, kFastTrials)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The kernel's speed-up over the scalar reference, both on one thread and measured in the same
// iterations: each iteration runs one kernel sweep and one reference sweep of the warm state,
// alternating, each timed by the thread's CPU time, so that a load that comes and goes weighs on
// both alike. Counters: kernel_ms and reference_ms per sweep and speedup, their ratio (trial
// moves per second of the kernel over those of the reference; the two make the same number of
// trials up to the tethered cells' share). The kernel is the one in use (CONDOR_SWEEP_ISA).
void BM_SweepSpeedup(benchmark::State& bench, double scale, std::array<int, 3> trials_per_visit) {
  const Fixture& f = fixture(scale);
  const State& warm = warm_state(f);
  const SweepParams p = sweep_params(trials_per_visit);
  const ScalarReference reference(f.model, p);
  State s = warm;
  tbb::task_arena arena(1);
  SweepWorkspace workspace;
  kernel_sweep(f, s, p, workspace);  // the workspace's first use, untimed
  double kernel_s = 0.0, reference_s = 0.0;
  std::uint64_t kernel_trials = 0, reference_trials = 0, unused = 0;
  for (auto _ : bench) {
    s = warm;
    arena.execute([&] {
      const double t0 = thread_cpu_seconds();
      kernel_trials += kernel_sweep(f, s, p, workspace).total_trials();
      kernel_s += thread_cpu_seconds() - t0;
    });
    s = warm;
    Rng rng(kReferenceSeed, 0);
    const double t0 = thread_cpu_seconds();
    reference.sweep(s, rng, reference_trials, unused);
    reference_s += thread_cpu_seconds() - t0;
  }
  const double sweeps = double(bench.iterations());
  bench.counters["kernel_ms"] = 1e3 * kernel_s / sweeps;
  bench.counters["reference_ms"] = 1e3 * reference_s / sweeps;
  bench.counters["kernel_moves_per_s"] = double(kernel_trials) / kernel_s;
  bench.counters["reference_moves_per_s"] = double(reference_trials) / reference_s;
  bench.counters["speedup"] =
      (double(kernel_trials) / kernel_s) / (double(reference_trials) / reference_s);
}
BENCHMARK_CAPTURE(BM_SweepSpeedup, pillar60k, 1.0, kDefaultTrials)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SweepSpeedup, pillar60k_fast_trials, 1.0, kFastTrials)
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond);

// With CONDOR_BENCH_STAGES set, prints every change of stage with the wall time since the start
// and the energy, to stderr: where a whole search spends its time. CONDOR_BENCH_STAGES=all
// prints every report (the energy against time).
class StageTimer : public Progress {
 public:
  explicit StageTimer(bool all) : all_(all) {}
  void report(const ProgressReport& r) override {
    if (r.stage == stage_ && !all_) return;
    stage_ = std::string(r.stage);
    const double t = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(stderr, "%8.1f s  %-34s %6.1f%%  eta %-10.4g acceptance %-5.3f E %.6e\n", t,
                 stage_.c_str(), 100.0 * r.fraction, r.eta, r.acceptance, r.energy);
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool all_;
  Clock::time_point start_ = Clock::now();
  std::string stage_;
};

// A whole search with a preset on the pillar mold at `scale`, once; reports the energy reached.
// range(0) is the seed.
void BM_GroundState(benchmark::State& bench, const char* preset, double scale) {
  const Fixture& f = fixture(scale);
  GroundStateOptions o;
  o.preset = preset;
  o.seed = std::uint64_t(bench.range(0));
  GroundStateResult r;
  const char* stages_env = std::getenv("CONDOR_BENCH_STAGES");
  StageTimer stages(stages_env != nullptr && std::string(stages_env) == "all");
  Progress& progress = stages_env != nullptr ? stages : null_progress();
  for (auto _ : bench) r = find_ground_state(f.model, f.state, o, progress);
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
