#pragma once
// The ground-state search: the lowest-energy state of the CONDOR model for one mold, by the
// recipe of a preset (core/anneal_presets.h; docs/annealing.md): simulated annealing with
// colour-parallel sweeps (core/sweep.h), then a relaxation (core/relaxer.h), lowest of several
// runs kept.
//
// Deterministic: the same model, start state, preset and seed give a bit-identical result for any
// thread count, and a run resumed from a checkpoint ends bit-identical to an uninterrupted one.

#include <cstdint>
#include <string>
#include <vector>

#include "core/anneal_presets.h"
#include "core/energy.h"
#include "core/model.h"
#include "core/progress.h"

namespace condor {

struct GroundStateOptions {
  std::string preset = "fast";
  std::uint64_t seed = 1;
  int threads = 0;                            ///< 0 = all cores
  double checkpoint_interval_seconds = 60.0;  ///< wall time between checkpoints; 0 = every sweep
};

struct GroundStateResult {
  State state;
  EnergyParts energy;
  std::uint64_t trial_moves = 0;  ///< single-cell and group trial moves, all runs
  double seconds = 0.0;           ///< wall time, including time before a resume
  std::string preset;
};

/// Receives checkpoint bytes (core/checkpoint.h). The caller writes them to a file atomically
/// (temporary name, then rename), so a kill during the write leaves the previous checkpoint.
class CheckpointSink {
 public:
  virtual ~CheckpointSink() = default;
  virtual void save(const std::string& bytes) = 0;
};

/// Find the ground state, starting from `start` (usually cast_state). Saves a checkpoint to
/// `checkpoint` (if given) every options.checkpoint_interval_seconds and before throwing
/// Cancelled; continues from `resume_from` (checkpoint bytes) if given.
/// Throws InvalidInput for an unknown preset, threads < 0, a negative checkpoint interval, a start
/// state that does not fit the lattice, a corrupt checkpoint, or one of another model, preset,
/// seed or format version (the message says which); condor::Cancelled when progress.cancelled().
GroundStateResult find_ground_state(const Model& model, const State& start,
                                    const GroundStateOptions& options,
                                    Progress& progress = null_progress(),
                                    CheckpointSink* checkpoint = nullptr,
                                    const std::string* resume_from = nullptr);

/// The same with a preset given by value (options.preset is ignored): for tests and experiments
/// with recipes that are not built in. The preset is validated first (validate_preset).
GroundStateResult find_ground_state(const Model& model, const State& start,
                                    const AnnealPreset& preset, const GroundStateOptions& options,
                                    Progress& progress = null_progress(),
                                    CheckpointSink* checkpoint = nullptr,
                                    const std::string* resume_from = nullptr);

/// Names of the presets: fast, paper, thorough.
std::vector<std::string> preset_names();

}  // namespace condor
