#include "core/ground_state.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/analytic_region.h"
#include "core/anneal_presets.h"
#include "core/anneal_schedule.h"
#include "core/checkpoint.h"
#include "core/error.h"
#include "core/sweep.h"

#include "test_shapes.h"

namespace condor {
namespace {

// A few hundred cells, four pillars with tethered cells: small enough for CI.
PillarBox small_pillars() {
  PillarBox s;
  s.length = 1400;
  s.width = 900;
  s.height = 250;
  s.pillar_radius = 120;
  s.pillar_x = 450;
  s.pillar_y = 250;
  s.capture_distance = 60;
  return s;
}

struct Recorder : CheckpointSink {
  std::vector<std::string> saved;
  void save(const std::string& bytes) override { saved.push_back(bytes); }
};

struct CancelAfter : Progress {
  explicit CancelAfter(int n) : left(n) {}
  mutable int left;
  bool cancelled() const override { return --left < 0; }
};

// Cancels at the first poll after it has seen a report of stage `when`: "anneal", or "relax"
// after an anneal report.
struct CancelIn : Progress {
  explicit CancelIn(std::string stage) : when(std::move(stage)) {}
  std::string when;
  bool seen_anneal = false, armed = false;
  void report(const ProgressReport& r) override {
    if (r.stage == "anneal") seen_anneal = true;
    if (r.stage == when && (when == "anneal" || seen_anneal)) armed = true;
  }
  bool cancelled() const override { return armed; }
};

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "(no InvalidInput thrown)";
}

// Records each stage label once per change of stage.
struct StageRecorder : Progress {
  std::vector<std::string> seen;
  void report(const ProgressReport& r) override {
    if (seen.empty() || seen.back() != r.stage) seen.emplace_back(r.stage);
  }
};

class GroundState : public ::testing::Test {
 protected:
  GroundState() : region(small_pillars()), model(make_model(region, testing::params(100.0, 0.6))) {}
  PillarBoxRegion region;
  Model model;
};

// The longest spring of a state, relative to its rest length l0_ij, over all springs: at
// Delta = 0 a lattice that has untangled has every spring at its rest length, one that is
// tangled (a cell jumped past a neighbour) has springs stretched or squeezed by tens of percent.
double worst_spring_strain(const Model& m, const State& s) {
  const Lattice& L = m.lattice;
  double worst = 0.0;
  for (std::size_t k = 0; k < L.springs(); ++k) {
    const double len = (s.positions.row(L.spring_j[k]) - s.positions.row(L.spring_i[k])).norm();
    worst = std::max(worst, std::abs(len / L.rest_length(L.kind[k]) - 1.0));
  }
  return worst;
}

class EveryPreset : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPreset, ZeroDeltaReturnsAnUntangledLatticeAtZeroEnergy) {
  // At Delta = 0 the cast lattice is a ground state with E = 0 (every spring at rest length, for
  // any orientation). Each preset heats it and must bring it back. Presets that end with FIRE
  // (tolerance <= 1e-5 kappa l0 = 1e-3 at l0 = 100) leave ~F^2 / kappa ~ 1e-6 per cell; `paper`
  // is pure Monte Carlo and ends thermal, at E ~ (3/2) eta_final per cell. The bounds
  // (1e-4 and 1e-2 per cell; strain 1e-3 and 1e-2) sit far below a tangled lattice (a cell past
  // its neighbour: strains of 10-50%, ~1e2-1e3 per cell; the unbounded-Cauchy `thorough` of the
  // first version ended at 6e4 on this box).
  const auto region = testing::small_box(100.0, 3, 3, 3);
  const Model m = make_model(region, testing::params(100.0, 0.0));
  GroundStateOptions opt;
  opt.preset = GetParam();
  const GroundStateResult r = find_ground_state(m, cast_state(m.lattice, 1), opt);
  const bool relaxed = anneal_preset(GetParam()).relax;
  const double per_cell = r.energy.total() / double(m.lattice.cells());
  const double strain = worst_spring_strain(m, r.state);
  std::printf("[ preset %s: E = %.3g per cell, worst strain %.3g ]\n", GetParam().c_str(), per_cell,
              strain);
  EXPECT_LT(per_cell, relaxed ? 1e-4 : 1e-2);
  EXPECT_LT(strain, relaxed ? 1e-3 : 1e-2);
  EXPECT_EQ(r.energy.cells_outside, 0u);
  EXPECT_GT(r.trial_moves, 100u * m.lattice.cells());
  EXPECT_EQ(r.preset, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Presets, EveryPreset, ::testing::ValuesIn(preset_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST_F(GroundState, BeatsASinglePlainAnneal) {
  // A plain anneal: the paper's Metropolis sweeps alone, exponential schedule from the same
  // initial eta, fixed ranges, as many sweeps as `fast`, no relaxation.
  const State start = cast_state(model.lattice, 3);
  const AnnealPlan plan = make_anneal_plan(model);
  const AnnealRun& run = anneal_preset("fast").runs.front();
  SweepParams p;
  p.position_range = run.initial_position_range * model.lattice.l0;
  p.orientation_range = run.initial_orientation_range;
  p.seed = 99;
  State plain = start;
  const double eta0 = find_initial_eta(sample_energy_changes(plan, plain, p, 4096), 0.8);
  for (int k = 0; k < run.schedule.sweeps; ++k) {
    p.eta = schedule_eta(run.schedule, eta0, k);
    p.sweep = std::uint64_t(k);
    sweep(plan, plain, p);
  }
  const double e_plain = total_energy(model, plain);
  GroundStateOptions opt;
  opt.seed = 3;
  const GroundStateResult fast = find_ground_state(model, start, opt);
  EXPECT_LT(fast.energy.total(), e_plain);
  EXPECT_LT(fast.energy.total(), total_energy(model, start));
  // Tethered cells kept their cast positions.
  std::size_t fixed = 0;
  for (std::size_t c = 0; c < model.lattice.cells(); ++c) {
    if (model.lattice.fixed[c]) {
      ++fixed;
      EXPECT_EQ(fast.state.positions.row(Eigen::Index(c)),
                model.lattice.reference_positions.row(Eigen::Index(c)));
    }
  }
  EXPECT_GT(fixed, 0u);
}

TEST_F(GroundState, BitIdenticalForOneAndTwoThreads) {
  const State start = cast_state(model.lattice, 5);
  GroundStateOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const GroundStateResult a = find_ground_state(model, start, one);
  const GroundStateResult b = find_ground_state(model, start, two);
  EXPECT_TRUE(a.state.positions == b.state.positions);
  EXPECT_TRUE(a.state.orientations == b.state.orientations);
  EXPECT_EQ(a.energy.total(), b.energy.total());
  EXPECT_EQ(a.trial_moves, b.trial_moves);
}

TEST_F(GroundState, ResumeFromAnyCheckpointEndsBitIdentical) {
  const State start = cast_state(model.lattice, 6);
  GroundStateOptions opt;
  opt.checkpoint_interval_seconds = 0.0;  // a checkpoint after every sweep
  Recorder rec;
  const GroundStateResult full = find_ground_state(model, start, opt, null_progress(), &rec);
  ASSERT_GT(rec.saved.size(), 10u);
  for (std::size_t i : {std::size_t(0), rec.saved.size() / 2, rec.saved.size() - 1}) {
    const GroundStateResult resumed =
        find_ground_state(model, start, opt, null_progress(), nullptr, &rec.saved[i]);
    EXPECT_TRUE(resumed.state.positions == full.state.positions) << "checkpoint " << i;
    EXPECT_TRUE(resumed.state.orientations == full.state.orientations) << "checkpoint " << i;
    EXPECT_EQ(resumed.trial_moves, full.trial_moves);
  }
}

TEST_F(GroundState, ACheckpointWithExcludedVolumeResumesOnlyUnderTheSameOption) {
  // The excluded volume's options are in the model fingerprint: a checkpoint of a run with the
  // term resumes to the same end under the same options and is refused without them or with
  // another threshold.
  ModelParams p = testing::params(100.0, 0.6);
  p.excluded_volume = {true, 0.5, 2.0};
  const Model on = make_model(region, p);
  const State start = cast_state(on.lattice, 6);
  GroundStateOptions opt;
  opt.checkpoint_interval_seconds = 0.0;
  Recorder rec;
  const GroundStateResult full = find_ground_state(on, start, opt, null_progress(), &rec);
  ASSERT_GT(rec.saved.size(), 2u);
  EXPECT_GT(full.energy.excluded_volume, 0.0) << "t = 0.5 acts on the contracted state";
  const std::string& middle = rec.saved[rec.saved.size() / 2];
  const GroundStateResult resumed =
      find_ground_state(on, start, opt, null_progress(), nullptr, &middle);
  EXPECT_TRUE(resumed.state.positions == full.state.positions);
  EXPECT_EQ(resumed.energy.total(), full.energy.total());
  EXPECT_THROW(find_ground_state(model, start, opt, null_progress(), nullptr, &middle),
               InvalidInput);
  p.excluded_volume.threshold = 0.4;
  const Model other = make_model(region, p);
  EXPECT_THROW(find_ground_state(other, start, opt, null_progress(), nullptr, &middle),
               InvalidInput);
}

TEST_F(GroundState, CancelSavesACheckpointThatResumesToTheSameEnd) {
  const State start = cast_state(model.lattice, 6);
  GroundStateOptions opt;
  opt.checkpoint_interval_seconds = 1e9;  // only the save on cancellation
  const GroundStateResult full = find_ground_state(model, start, opt);
  auto check = [&](Progress& cancel, const char* label) {
    Recorder rec;
    EXPECT_THROW(find_ground_state(model, start, opt, cancel, &rec), Cancelled) << label;
    ASSERT_EQ(rec.saved.size(), 1u) << label;
    const GroundStateResult resumed =
        find_ground_state(model, start, opt, null_progress(), nullptr, &rec.saved[0]);
    EXPECT_TRUE(resumed.state.positions == full.state.positions) << label;
    EXPECT_TRUE(resumed.state.orientations == full.state.orientations) << label;
    EXPECT_EQ(resumed.trial_moves, full.trial_moves) << label;
  };
  CancelAfter early(5);
  check(early, "first sweeps");
  CancelIn in_anneal("anneal");
  check(in_anneal, "anneal");
  CancelIn in_relax("relax");
  check(in_relax, "final relaxation");
}

TEST_F(GroundState, RefusesBadPresetsAndCheckpoints) {
  const State start = cast_state(model.lattice, 6);
  GroundStateOptions opt;
  opt.preset = "quick";
  EXPECT_NE(message_of([&] { find_ground_state(model, start, opt); }).find("unknown preset"),
            std::string::npos);
  opt.preset = "fast";
  opt.threads = -1;
  EXPECT_NE(message_of([&] { find_ground_state(model, start, opt); }).find("threads"),
            std::string::npos);
  opt.threads = 0;

  CancelAfter cancel(5);
  Recorder rec;
  EXPECT_THROW(find_ground_state(model, start, opt, cancel, &rec), Cancelled);
  ASSERT_EQ(rec.saved.size(), 1u);
  std::string bytes = rec.saved[0];

  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  EXPECT_NE(message_of([&] {
              find_ground_state(model, start, opt, null_progress(), nullptr, &flipped);
            }).find("corrupt"),
            std::string::npos);
  const std::string truncated = bytes.substr(0, bytes.size() / 3);
  EXPECT_NE(message_of([&] {
              find_ground_state(model, start, opt, null_progress(), nullptr, &truncated);
            }).find("corrupt"),
            std::string::npos);
  std::string version = bytes;
  const std::uint32_t future = kCheckpointVersion + 1;  // one this build cannot read
  version[8] = static_cast<char>(future);
  EXPECT_NE(message_of([&] {
              find_ground_state(model, start, opt, null_progress(), nullptr, &version);
            }).find("version " + std::to_string(future)),
            std::string::npos);

  GroundStateOptions other_seed = opt;
  other_seed.seed = 2;
  EXPECT_NE(message_of([&] {
              find_ground_state(model, start, other_seed, null_progress(), nullptr, &bytes);
            }).find("seed"),
            std::string::npos);
  GroundStateOptions other_preset = opt;
  other_preset.preset = "thorough";
  EXPECT_NE(message_of([&] {
              find_ground_state(model, start, other_preset, null_progress(), nullptr, &bytes);
            }).find("preset \"fast\""),
            std::string::npos);
  const Model other = make_model(region, testing::params(100.0, 0.5));
  EXPECT_NE(message_of([&] {
              find_ground_state(other, start, opt, null_progress(), nullptr, &bytes);
            }).find("different model"),
            std::string::npos);
  const auto box = testing::small_box(100.0, 2, 2, 2);
  const Model small = make_model(box, testing::params(100.0, 0.6));
  EXPECT_NE(message_of([&] {
              find_ground_state(small, cast_state(small.lattice, 1), opt, null_progress(), nullptr,
                                &bytes);
            }).find("cells"),
            std::string::npos);
}

// `fast` with the multilevel start switched on for small lattices: the few hundred cells of the
// fixture get one coarse level of a few dozen cells.
AnnealPreset multilevel_fast() {
  AnnealPreset p = anneal_preset("fast");
  p.multilevel_min_cells = 64;
  return p;
}

TEST_F(GroundState, MultilevelStartReachesZeroEnergyAtZeroDelta) {
  const Model m = make_model(testing::small_box(100.0, 4, 4, 4), testing::params(100.0, 0.0));
  ASSERT_GE(m.lattice.cells(), 64u);
  const AnnealPreset preset = multilevel_fast();
  const GroundStateResult r =
      find_ground_state(m, cast_state(m.lattice, 1), preset, GroundStateOptions{});
  // As EveryPreset.ZeroDelta...: a FIRE-relaxed preset ends below 1e-4 per cell and 1e-3 strain.
  EXPECT_LT(r.energy.total() / double(m.lattice.cells()), 1e-4);
  EXPECT_LT(worst_spring_strain(m, r.state), 1e-3);
  // The coarse level's trials are counted too: more than the refine run's alone.
  const AnnealRun& refine = preset.refine_runs.front();
  const std::uint64_t per_sweep =
      std::uint64_t(refine.trials[0] + refine.trials[1] + refine.trials[2]) * m.lattice.cells();
  EXPECT_GT(r.trial_moves, per_sweep * std::uint64_t(refine.schedule.sweeps));
}

TEST_F(GroundState, MultilevelStartIsDeterministicAndResumable) {
  const State start = cast_state(model.lattice, 8);
  const AnnealPreset preset = multilevel_fast();
  GroundStateOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.checkpoint_interval_seconds = 0.0;
  Recorder rec;
  const GroundStateResult a = find_ground_state(model, start, preset, one, null_progress(), &rec);
  const GroundStateResult b = find_ground_state(model, start, preset, two);
  EXPECT_TRUE(a.state.positions == b.state.positions);
  EXPECT_TRUE(a.state.orientations == b.state.orientations);
  EXPECT_EQ(a.trial_moves, b.trial_moves);
  // Checkpoints are of the fine level only (the coarse level is recomputed when needed).
  ASSERT_GT(rec.saved.size(), 10u);
  for (std::size_t i : {std::size_t(0), rec.saved.size() - 1}) {
    const GroundStateResult r =
        find_ground_state(model, start, preset, one, null_progress(), nullptr, &rec.saved[i]);
    EXPECT_TRUE(r.state.positions == a.state.positions) << "checkpoint " << i;
    EXPECT_TRUE(r.state.orientations == a.state.orientations) << "checkpoint " << i;
    EXPECT_EQ(r.trial_moves, a.trial_moves) << "checkpoint " << i;
  }
  EXPECT_EQ(a.preset, "fast");
}

TEST_F(GroundState, MultilevelReportsCoarseLevelsAndCancelsAfterThem) {
  StageRecorder stages;
  const State start = cast_state(model.lattice, 8);
  const GroundStateResult full =
      find_ground_state(model, start, multilevel_fast(), GroundStateOptions{}, stages);
  ASSERT_GE(stages.seen.size(), 4u);
  EXPECT_EQ(stages.seen.front(), "anneal, coarse level 1 (2 l0)");
  EXPECT_EQ(stages.seen.back(), "relax");
  // Cancelled during the coarse level: the coarse level (no checkpoint of its own) finishes,
  // the fine level stops at its next poll with a checkpoint, and that resumes to the end of
  // the uninterrupted search, bit for bit.
  CancelAfter early(3);
  Recorder rec;
  EXPECT_THROW(
      find_ground_state(model, start, multilevel_fast(), GroundStateOptions{}, early, &rec),
      Cancelled);
  ASSERT_FALSE(rec.saved.empty());
  const AnnealCheckpoint ck = decode_checkpoint(rec.saved.back());
  EXPECT_EQ(ck.run, 0u);    // the fine level's first run,
  EXPECT_EQ(ck.stage, 0u);  // annealing
  const GroundStateResult resumed =
      find_ground_state(model, start, multilevel_fast(), GroundStateOptions{}, null_progress(),
                        nullptr, &rec.saved.back());
  EXPECT_TRUE(resumed.state.positions == full.state.positions);
  EXPECT_TRUE(resumed.state.orientations == full.state.orientations);
  EXPECT_EQ(resumed.trial_moves, full.trial_moves);
}

// Two coarse levels: each report names only the level it comes from (the labels of the finer
// levels it passes through are not appended).
TEST_F(GroundState, MultilevelLabelsEachReportWithItsOwnLevel) {
  StageRecorder stages;
  const Model m = make_model(testing::small_box(100.0, 9, 9, 5), testing::params(100.0, 0.5));
  AnnealPreset preset = anneal_preset("fast");
  preset.multilevel_min_cells = 64;
  ASSERT_GE(m.lattice.cells() / 8, 64u);  // the first coarse level is coarsened again
  // One thread, so that the coarsest level's runs (which run at once on more) report in order.
  GroundStateOptions one;
  one.threads = 1;
  find_ground_state(m, cast_state(m.lattice, 1), preset, one, stages);
  // The coarsest level anneals and relaxes once per coarsest-level run (lowest kept, and relaxed
  // on: the last "relax" of the level), then each finer level once; levels appear in order,
  // coarsest first.
  const std::vector<std::string> levels = {", coarse level 2 (4 l0)", ", coarse level 1 (2 l0)",
                                           ""};
  std::vector<std::string> want;
  for (std::size_t i = 0; i < preset.coarsest_runs.size(); ++i) {
    want.push_back("anneal" + levels[0]);
    want.push_back("relax" + levels[0]);
  }
  for (std::size_t l = 1; l < levels.size(); ++l) {
    want.push_back("anneal" + levels[l]);
    want.push_back("relax" + levels[l]);
  }
  ASSERT_EQ(preset.coarsest_runs.size(), 3u);
  EXPECT_EQ(stages.seen, want);
}

// Reports of the coarsest level's runs, which run at once, reach the caller one at a time and
// before any report of a finer level.
struct OverlapRecorder : Progress {
  std::atomic<int> inside{0};
  std::atomic<int> overlaps{0};
  std::vector<std::string> stages;
  void report(const ProgressReport& r) override {
    if (inside.fetch_add(1) != 0) ++overlaps;
    stages.emplace_back(r.stage);
    // Stay inside a while, so that a report made at the same time would be seen.
    std::this_thread::sleep_for(std::chrono::microseconds(50));
    inside.fetch_sub(1);
  }
};

TEST_F(GroundState, CoarsestRunsAtOnceReportOneAtATime) {
  OverlapRecorder rec;
  GroundStateOptions two;
  two.threads = 2;
  const AnnealPreset preset = multilevel_fast();
  ASSERT_GT(preset.coarsest_runs.size(), 1u);
  find_ground_state(model, cast_state(model.lattice, 3), preset, two, rec);
  EXPECT_EQ(rec.overlaps.load(), 0);
  const auto first_fine = std::find_if(
      rec.stages.begin(), rec.stages.end(),
      [](const std::string& s) { return s.find("coarse level") == std::string::npos; });
  ASSERT_NE(first_fine, rec.stages.end());
  EXPECT_TRUE(std::none_of(first_fine, rec.stages.end(), [](const std::string& s) {
    return s.find("coarse level") != std::string::npos;
  }));
}

TEST(Presets, AreKnownValidAndImpossibleSchedulesAreRefused) {
  EXPECT_EQ(preset_names(), (std::vector<std::string>{"fast", "paper", "thorough"}));
  for (const auto& name : preset_names()) EXPECT_NO_THROW(validate_preset(anneal_preset(name)));
  AnnealPreset p = anneal_preset("fast");
  p.runs[0].schedule.final_eta_ratio = 2.0;  // final eta above the initial one
  EXPECT_NE(message_of([&] { validate_preset(p); }).find("final_eta_ratio = 2"), std::string::npos);
  p = anneal_preset("fast");
  p.runs[0].schedule.sweeps = 1;
  EXPECT_NE(message_of([&] { validate_preset(p); }).find("sweeps = 1"), std::string::npos);
  p = anneal_preset("fast");
  p.runs[0].trials = {0, 0, 0};
  EXPECT_THROW(validate_preset(p), InvalidInput);
}

}  // namespace
}  // namespace condor
