#include "core/anneal_schedule.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace condor {

namespace {
constexpr double kOutlierFactor = 100.0;
}  // namespace

void validate_schedule(const AnnealSchedule& s, const std::string& label) {
  if (s.sweeps < 2) {
    throw InvalidInput(label + ": sweeps = " + std::to_string(s.sweeps) +
                       ": a schedule needs at least 2 sweeps");
  }
  if (!(s.final_eta_ratio > 0.0 && s.final_eta_ratio < 1.0)) {
    std::ostringstream os;
    os << label << ": final_eta_ratio = " << s.final_eta_ratio
       << ": the final eta must be below the initial one and above 0 (ratio in (0, 1)), or the "
          "anneal cannot end";
    throw InvalidInput(os.str());
  }
}

double schedule_eta(const AnnealSchedule& s, double eta0, std::int64_t k) {
  const double last = double(s.sweeps - 1);
  const double t = std::min(double(std::max<std::int64_t>(k, 0)), last);
  if (s.kind == ScheduleKind::exponential) return eta0 * std::pow(s.final_eta_ratio, t / last);
  const double c = (1.0 / s.final_eta_ratio - 1.0) / last;
  return eta0 / (1.0 + c * t);
}

double mean_acceptance(const std::vector<double>& dE, double eta) {
  if (dE.empty()) return 1.0;
  double sum = 0.0;
  for (double d : dE) sum += d <= 0.0 ? 1.0 : std::exp(-d / eta);  // NaN adds 0
  return sum / double(dE.size());
}

double find_initial_eta(const std::vector<double>& dE, double target) {
  CONDOR_CHECK(target > 0.0 && target < 1.0);
  std::vector<double> up;
  for (double d : dE)
    if (d > 0.0 && std::isfinite(d)) up.push_back(d);
  if (up.empty()) return 1e-12;  // nothing to climb over: any small eta is as good
  std::nth_element(up.begin(), up.begin() + std::ptrdiff_t(up.size() / 2), up.end());
  const double median = up[up.size() / 2];
  // Moves far above the typical uphill change (into the penalty, or the far tail of a Cauchy
  // proposal) are never meant to be accepted; "high acceptance" is measured without them.
  const double cap = kOutlierFactor * median;
  std::vector<double> typical;
  for (double d : dE)
    if (!(d > cap)) typical.push_back(d);
  double eta = median / 64.0;
  for (int i = 0; i < 200 && mean_acceptance(typical, eta) < target; ++i) eta *= 2.0;
  return eta;
}

}  // namespace condor
