#include "core/ground_state.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/anneal_presets.h"
#include "core/checkpoint.h"
#include "core/coarse_model.h"
#include "core/error.h"
#include "core/relaxer.h"
#include "core/rng.h"
#include "core/sweep.h"

namespace condor {
namespace {

using Clock = std::chrono::steady_clock;

// Cells sampled to choose eta_0: enough for a stable mean acceptance, cheap on any lattice.
constexpr std::size_t kEtaSamples = 4096;

std::uint64_t run_seed(std::uint64_t seed, std::uint32_t run) {
  return mix64(seed ^ mix64(0x72756e2d73656564ULL + run));
}

// Salt of the seeds of the coarse levels, so that they do not replay the fine level's streams.
constexpr std::uint64_t kCoarseSalt = 0x636f617273652d6cULL;

// Relabels a coarse level's reports ("anneal" -> "anneal, coarse level 1 (2 l0)"). It does not
// pass cancellation through: a coarse level has no checkpoint of its own, and costs a fraction of
// the fine level (an eighth of the cells per level), so it finishes and the fine level stops at
// its first sweep with a checkpoint that holds the coarse result. It always wraps the caller's
// progress, never another level's wrapper, so a report carries only its own level's label.
class LevelProgress final : public Progress {
 public:
  LevelProgress(Progress& outer, int level) : outer_(root_of(outer)), level_(level) {}
  void report(const ProgressReport& r) override {
    label_ = std::string(r.stage) + ", coarse level " + std::to_string(level_) + " (" +
             std::to_string(1 << level_) + " l0)";
    ProgressReport copy = r;
    copy.stage = label_;
    outer_.report(copy);
  }

 private:
  static Progress& root_of(Progress& p) {
    auto* level = dynamic_cast<LevelProgress*>(&p);
    return level != nullptr ? level->outer_ : p;
  }
  Progress& outer_;
  int level_;
  std::string label_;
};

// Passes the reports of runs that run at once to `outer` one at a time (LevelProgress keeps its
// label in a member, and a caller's Progress need not be thread-safe).
class SerialProgress final : public Progress {
 public:
  explicit SerialProgress(Progress& outer) : outer_(outer) {}
  void report(const ProgressReport& r) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    outer_.report(r);
  }
  bool cancelled() const override { return outer_.cancelled(); }

 private:
  Progress& outer_;
  std::mutex mutex_;
};

void verify_checkpoint(const AnnealCheckpoint& c, const Model& model, const AnnealPreset& preset,
                       std::size_t runs, const GroundStateOptions& options) {
  if (c.cells != model.lattice.cells()) {
    throw InvalidInput("checkpoint does not match: it holds " + std::to_string(c.cells) +
                       " cells, the model has " + std::to_string(model.lattice.cells()) +
                       " (different design or lattice)");
  }
  if (c.model_fingerprint != model_fingerprint(model)) {
    throw InvalidInput(
        "checkpoint does not match: it was made for a different model (lattice sites, springs, "
        "Delta, stiffness, penalty or working area differ)");
  }
  if (c.preset != preset.name) {
    throw InvalidInput("checkpoint does not match: it was made with preset \"" + c.preset +
                       "\", not \"" + preset.name + "\"");
  }
  if (c.seed != options.seed) {
    throw InvalidInput("checkpoint does not match: it was made with seed " +
                       std::to_string(c.seed) + ", not " + std::to_string(options.seed));
  }
  if (c.run >= runs) {
    throw InvalidInput("checkpoint is corrupt: run " + std::to_string(c.run + 1) + " of preset " +
                       preset.name + ", which has " + std::to_string(runs));
  }
}

GroundStateResult search(const Model& model, const State& start, const GroundStateOptions& options,
                         const AnnealPreset& preset, Progress& progress, CheckpointSink* sink,
                         const std::string* resume_from, int level);

bool uses_multilevel(const AnnealPreset& preset, const Model& model) {
  return preset.multilevel_min_cells > 0 && model.lattice.cells() >= preset.multilevel_min_cells;
}

struct Driver {
  const Model& model;
  const State& start;
  const GroundStateOptions& options;
  const AnnealPreset& preset;
  Progress& progress;
  CheckpointSink* sink;
  int level;  // 0 = the model asked for; 1, 2, ... = coarse models of twice the spacing each
  const AnnealPlan& plan;
  SweepWorkspace sweep_workspace{};  // the packed rows, reused by every sweep of this level
  bool multilevel = uses_multilevel(preset, model);
  // A coarse level that is not coarsened again is the coarsest level.
  const std::vector<AnnealRun>& runs =
      multilevel
          ? preset.refine_runs
          : (level > 0 && !preset.coarsest_runs.empty() ? preset.coarsest_runs : preset.runs);
  std::optional<State> coarse_start =
      std::nullopt;  // the interpolated coarse solution, once computed
  std::uint64_t coarse_trial_moves = 0;
  Clock::time_point t0 = Clock::now();
  Clock::time_point last_save = Clock::now();
  double seconds_before = 0.0;
  std::uint64_t total_sweeps = 0;  // of the whole preset, for the progress fraction
  std::uint64_t sweeps_before_run = 0;
  // When the runs of this level run at once: the sweeps all of them have made, for the fraction.
  std::atomic<std::uint64_t>* level_sweeps = nullptr;

  double elapsed() const {
    return seconds_before + std::chrono::duration<double>(Clock::now() - t0).count();
  }

  void save(AnnealCheckpoint& ck) {
    if (sink == nullptr) return;
    ck.seconds = elapsed();
    sink->save(encode_checkpoint(ck));
    last_save = Clock::now();
  }

  SweepParams params_for(const AnnealRun& r, const AnnealCheckpoint& ck) const {
    SweepParams p;
    p.eta = ck.eta0 > 0.0 ? schedule_eta(r.schedule, ck.eta0, std::int64_t(ck.sweep)) : 1.0;
    p.position_range = ck.position_range;
    p.orientation_range = ck.orientation_range;
    p.proposal = r.proposal;
    p.max_position_step = r.max_position_step * model.lattice.l0;
    p.three_scales = r.three_scales;
    p.trials = r.trials;
    p.seed = run_seed(options.seed, ck.run);
    p.sweep = ck.sweep;
    return p;
  }

  // The start of every run: `start`, or with the multilevel start the coarse model's ground
  // state (from `start` restricted to it) interpolated back to this lattice.
  const State& run_start() {
    if (!multilevel) return start;
    if (!coarse_start) {
      const CoarseModel coarse = coarsen_model(model);
      GroundStateOptions o = options;
      o.seed = mix64(options.seed ^ (kCoarseSalt + std::uint64_t(level)));
      LevelProgress lp(progress, level + 1);
      const GroundStateResult r = search(coarse.model, restrict_state(coarse, start), o, preset, lp,
                                         nullptr, nullptr, level + 1);
      coarse_trial_moves = r.trial_moves;
      coarse_start = prolongate_state(model, coarse, r.state);
    }
    return *coarse_start;
  }

  void start_run(const AnnealRun& r, AnnealCheckpoint& ck) {
    const bool first = ck.run == 0 && !coarse_start;
    if (multilevel && ck.run + 1 == runs.size()) {
      run_start();
      ck.state = std::move(*coarse_start);  // the last run: no later run needs it
      coarse_start.reset();
    } else {
      ck.state = run_start();
    }
    if (first) ck.trial_moves += coarse_trial_moves;
    begin_run(r, ck);
  }

  // The run's annealing parameters at its start, ck.state holding the start.
  void begin_run(const AnnealRun& r, AnnealCheckpoint& ck) {
    ck.stage = 0;
    ck.sweep = 0;
    ck.position_range = r.initial_position_range * model.lattice.l0;
    ck.orientation_range = r.initial_orientation_range;
    ck.eta0 = 0.0;
    const SweepParams p = params_for(r, ck);
    ck.eta0 = find_initial_eta(sample_energy_changes(plan, ck.state, p, kEtaSamples),
                               r.initial_acceptance);
  }

  void anneal(const AnnealRun& r, AnnealCheckpoint& ck) {
    const std::size_t groups =
        static_cast<std::size_t>(r.group_moves_per_cell * double(model.lattice.cells()));
    const double l0 = model.lattice.l0;
    const std::uint64_t report_every =
        std::max<std::uint64_t>(1, std::uint64_t(r.schedule.sweeps) / 50);
    while (ck.stage == 0) {
      const SweepParams p = params_for(r, ck);
      SweepStats stats = sweep(plan, ck.state, p, sweep_workspace);
      if (groups > 0) stats += group_sweep(plan, ck.state, p, groups);
      ck.trial_moves += stats.total_trials();
      ++ck.sweep;
      if (r.range_mode == RangeMode::variable) {
        // Scale the ranges with eta so the acceptance stays near the target (paper: "scaling of
        // Delta theta with eta so that updates are accepted with roughly equal rate").
        auto adapt = [&](double range, double acc, double hi) {
          return std::clamp(range * std::exp(2.0 * (acc - r.target_acceptance)), 1e-12, hi);
        };
        ck.position_range = adapt(ck.position_range, stats.position_acceptance(), l0);
        ck.orientation_range =
            adapt(ck.orientation_range, stats.orientation_acceptance(), std::numbers::pi);
      }
      bool stop = ck.sweep >= std::uint64_t(r.schedule.sweeps);
      if (r.range_mode == RangeMode::variable) {
        stop = stop || (ck.position_range < r.stop_position_range * l0 &&
                        ck.orientation_range < r.stop_orientation_range);
      } else {
        stop = stop || stats.acceptance() < r.stop_acceptance;
      }
      if (stop) ck.stage = 1;
      const std::uint64_t swept =
          level_sweeps != nullptr ? level_sweeps->fetch_add(1) + 1 : sweeps_before_run + ck.sweep;
      if (ck.sweep % report_every == 0 || stop) {
        ProgressReport rep;
        rep.stage = "anneal";
        const double done = double(swept) / double(total_sweeps);
        rep.fraction = std::min(1.0, done);
        rep.eta = p.eta;
        rep.acceptance = stats.acceptance();
        rep.energy = total_energy(model, ck.state);
        const double t = elapsed();
        rep.seconds_left = done > 0.0 ? t * (1.0 - rep.fraction) / rep.fraction : -1.0;
        progress.report(rep);
      }
      if (progress.cancelled()) {
        save(ck);
        throw Cancelled("ground-state search cancelled after sweep " + std::to_string(ck.sweep) +
                        " of run " + std::to_string(ck.run + 1));
      }
      if (std::chrono::duration<double>(Clock::now() - last_save).count() >=
          options.checkpoint_interval_seconds) {
        save(ck);
      }
    }
  }

  void finish_run(AnnealCheckpoint& ck) {
    if (preset.relax) {
      // The relaxer keeps packed rows of its own: free the sweep's (64 bytes per cell) meanwhile.
      sweep_workspace = SweepWorkspace{};
      // A resume repeats the whole (deterministic) relaxation, so the checkpoint of a
      // cancellation during it is the annealed state: saved now rather than kept in memory.
      save(ck);
      RelaxOptions relax_options = preset.relax_options;
      if (level == 0 && !multilevel)
        relax_options.lbfgs_block_interval = preset.single_level_block_interval;
      relax(model, plan.slots, ck.state, relax_options, progress);
    }
    const double e = total_energy(model, ck.state);
    if (!ck.has_best || e < ck.best_energy) {
      ck.best_energy = e;
      ck.best = std::move(ck.state);
      ck.has_best = true;
    }
    ck.state = State{};
  }
};

}  // namespace

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const auto& p : anneal_presets()) names.push_back(p.name);
  return names;
}

GroundStateResult find_ground_state(const Model& model, const State& start,
                                    const GroundStateOptions& options, Progress& progress,
                                    CheckpointSink* checkpoint, const std::string* resume_from) {
  return find_ground_state(model, start, anneal_preset(options.preset), options, progress,
                           checkpoint, resume_from);
}

GroundStateResult find_ground_state(const Model& model, const State& start,
                                    const AnnealPreset& preset, const GroundStateOptions& options,
                                    Progress& progress, CheckpointSink* checkpoint,
                                    const std::string* resume_from) {
  validate_preset(preset);
  if (options.threads < 0) {
    throw InvalidInput("threads = " + std::to_string(options.threads) +
                       ": must be >= 0 (0 = all cores)");
  }
  if (!(options.checkpoint_interval_seconds >= 0.0)) {
    throw InvalidInput("checkpoint_interval_seconds = " +
                       std::to_string(options.checkpoint_interval_seconds) + ": must be >= 0");
  }
  validate_state(model.lattice, start);
  // With the polarisation option a start without polarisations starts with polarised cells.
  State polarised_start;
  const State* begin = &start;
  if (model.polarisation.enabled && start.polarisations.size() == 0) {
    polarised_start = start;
    start_polarisations(model, polarised_start);
    begin = &polarised_start;
  }
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  GroundStateResult result;
  arena.execute([&] {
    result = search(model, *begin, options, preset, progress, checkpoint, resume_from, 0);
  });
  return result;
}

namespace {

// The runs of a coarse level, at once: each starts from the same state, keeps its own RNG stream
// (run_seed) and writes no checkpoint, so they are independent and their results are the bits
// of the runs made one after another. Two relaxations of a coarse lattice, one per core, use
// the cores better than one relaxation on two: its per-iteration passes are short (a coarse
// level has an eighth of the cells) and each ends in a join. The lowest run is kept, the first
// of equals, as in order.
GroundStateResult search_runs_at_once(Driver& d) {
  const State& begin = d.run_start();
  const std::size_t runs = d.runs.size();
  std::vector<AnnealCheckpoint> cks(runs);
  SerialProgress serial(d.progress);
  std::atomic<std::uint64_t> level_sweeps{0};
  tbb::parallel_for(std::size_t{0}, runs, [&](std::size_t i) {
    // Isolated: a thread waiting on this run's inner loops helps with them, never starts another
    // run in the middle of this one.
    tbb::this_task_arena::isolate([&] {
      Driver run_driver{d.model, d.start, d.options, d.preset, serial, d.sink, d.level, d.plan};
      run_driver.total_sweeps = d.total_sweeps;
      run_driver.level_sweeps = &level_sweeps;
      AnnealCheckpoint& ck = cks[i];
      ck.run = std::uint32_t(i);
      ck.state = begin;
      const AnnealRun& r = d.runs[i];
      run_driver.begin_run(r, ck);
      run_driver.anneal(r, ck);
      run_driver.finish_run(ck);
    });
  });
  std::size_t best = 0;
  std::uint64_t trial_moves = d.coarse_trial_moves;
  for (std::size_t i = 0; i < runs; ++i) {
    trial_moves += cks[i].trial_moves;
    if (cks[i].best_energy < cks[best].best_energy) best = i;
  }
  GroundStateResult result;
  result.seconds = d.elapsed();
  result.energy = energy_parts(d.model, cks[best].best);
  result.state = std::move(cks[best].best);
  result.trial_moves = trial_moves;
  result.preset = d.preset.name;
  return result;
}

GroundStateResult search(const Model& model, const State& start, const GroundStateOptions& options,
                         const AnnealPreset& preset, Progress& progress, CheckpointSink* sink,
                         const std::string* resume_from, int level) {
  const AnnealPlan plan = make_anneal_plan(model);
  Driver d{model, start, options, preset, progress, sink, level, plan};
  for (const auto& r : d.runs) d.total_sweeps += std::uint64_t(r.schedule.sweeps);
  if (level > 0 && d.runs.size() > 1 && sink == nullptr && resume_from == nullptr) {
    return search_runs_at_once(d);
  }
  AnnealCheckpoint ck;
  bool resumed = false;
  if (resume_from != nullptr) {
    ck = decode_checkpoint(*resume_from);
    verify_checkpoint(ck, model, preset, d.runs.size(), options);
    resumed = true;
  } else {
    ck.model_fingerprint = model_fingerprint(model);
    ck.cells = model.lattice.cells();
    ck.preset = preset.name;
    ck.seed = options.seed;
  }
  d.seconds_before = resumed ? ck.seconds : 0.0;
  for (; ck.run < d.runs.size(); ++ck.run) {
    const AnnealRun& r = d.runs[ck.run];
    d.sweeps_before_run = 0;
    for (std::uint32_t i = 0; i < ck.run; ++i) d.sweeps_before_run += d.runs[i].schedule.sweeps;
    if (!resumed) d.start_run(r, ck);
    resumed = false;
    d.anneal(r, ck);
    d.finish_run(ck);
  }
  GroundStateResult result;
  result.seconds = d.elapsed();
  result.energy = energy_parts(model, ck.best);
  result.state = std::move(ck.best);
  result.trial_moves = ck.trial_moves;
  result.preset = preset.name;
  return result;
}

}  // namespace

}  // namespace condor
