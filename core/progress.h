#pragma once
// Progress reporting and cancellation for long work, through one small interface
// (OpenVDB util/NullInterrupter.h). The solvers call report() now and then and poll cancelled();
// when it returns true they stop at the next safe point and throw condor::Cancelled, after
// leaving their state where the caller can checkpoint it.

#include <string_view>

namespace condor {

struct ProgressReport {
  std::string_view stage;      ///< e.g. "lattice", "anneal", "relax"
  double fraction = -1.0;      ///< of this stage, 0..1; < 0 unknown
  double eta = -1.0;           ///< annealing temperature eta; < 0 not applicable
  double acceptance = -1.0;    ///< Metropolis acceptance of the last block, 0..1; < 0 n/a
  double energy = 0.0;         ///< current total energy, kappa_NN µm^2
  double seconds_left = -1.0;  ///< estimated time to finish the stage; < 0 unknown
};

class Progress {
 public:
  virtual ~Progress() = default;
  virtual void report(const ProgressReport& /*report*/) {}
  /// Polled by the solvers; true asks them to stop.
  virtual bool cancelled() const { return false; }
};

/// Reports nothing, never cancels.
inline Progress& null_progress() {
  static Progress p;
  return p;
}

}  // namespace condor
