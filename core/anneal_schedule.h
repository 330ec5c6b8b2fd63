#pragma once
// How eta falls during one anneal (paper, Sec. "Computational method"): the exponential
// schedule eta_k = eta_0 q^k and the fast (Cauchy) schedule of Szu and Hartley,
// eta_k = eta_0 / (1 + c k); and the choice of eta_0 by raising eta at fixed range until the
// Metropolis acceptance is high.

#include <cstdint>
#include <string>
#include <vector>

namespace condor {

enum class ScheduleKind : std::uint8_t { exponential = 0, fast = 1 };

struct AnnealSchedule {
  ScheduleKind kind = ScheduleKind::exponential;
  int sweeps = 200;               ///< sweeps of the schedule, > 1; eta reaches its end at the last
  double final_eta_ratio = 1e-4;  ///< eta at the last sweep / eta_0, in (0, 1)
};

/// Throws InvalidInput (naming `label`, the field and the value) for a schedule that cannot end:
/// sweeps < 2, or final_eta_ratio not in (0, 1) (a final eta above the initial one).
void validate_schedule(const AnnealSchedule& schedule, const std::string& label);

/// eta at sweep k (0-based) for eta_0 = eta0; k past the end gives the final eta.
///   exponential: eta0 * ratio^(k / (sweeps - 1))
///   fast:        eta0 / (1 + c k), c = (1 / ratio - 1) / (sweeps - 1)
double schedule_eta(const AnnealSchedule& schedule, double eta0, std::int64_t k);

/// Mean Metropolis acceptance min(1, exp(-dE / eta)) of a sample of energy changes.
double mean_acceptance(const std::vector<double>& energy_changes, double eta);

/// The paper's choice of eta_0: starting from a small eta, double it until the mean acceptance of
/// the sampled trial moves reaches `target` (in (0, 1)). Changes above 100 times the median
/// uphill change are left out (moves into the penalty P, the far tail of a Cauchy proposal),
/// or they would drive eta towards P. Returns a positive eta even when no move goes uphill.
double find_initial_eta(const std::vector<double>& energy_changes, double target);

}  // namespace condor
