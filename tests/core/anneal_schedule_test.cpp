#include "core/anneal_schedule.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace condor {
namespace {

TEST(Schedule, ExponentialAndFastEndAtTheFinalEta) {
  for (ScheduleKind kind : {ScheduleKind::exponential, ScheduleKind::fast}) {
    const AnnealSchedule s{kind, 101, 1e-3};
    EXPECT_DOUBLE_EQ(schedule_eta(s, 5.0, 0), 5.0);
    EXPECT_NEAR(schedule_eta(s, 5.0, 100), 5e-3, 1e-15);
    EXPECT_NEAR(schedule_eta(s, 5.0, 1000), 5e-3, 1e-15);  // past the end: stays at the end
    for (int k = 1; k <= 100; ++k) EXPECT_LT(schedule_eta(s, 5.0, k), schedule_eta(s, 5.0, k - 1));
  }
  // Exponential: constant ratio per sweep, q = (1e-3)^(1/100). Fast: 1/eta linear in k.
  const AnnealSchedule e{ScheduleKind::exponential, 101, 1e-3};
  EXPECT_NEAR(schedule_eta(e, 1.0, 51) / schedule_eta(e, 1.0, 50), std::pow(1e-3, 0.01), 1e-14);
  const AnnealSchedule f{ScheduleKind::fast, 101, 1e-3};
  EXPECT_NEAR(1.0 / schedule_eta(f, 1.0, 50), 0.5 * (1.0 + 1e3), 1e-9);
}

TEST(Schedule, SchedulesThatCannotEndAreRefused) {
  EXPECT_THROW(validate_schedule({ScheduleKind::fast, 100, 1.5}, "run 1"), InvalidInput);
  EXPECT_THROW(validate_schedule({ScheduleKind::fast, 100, 0.0}, "run 1"), InvalidInput);
  EXPECT_THROW(validate_schedule({ScheduleKind::fast, 1, 0.1}, "run 1"), InvalidInput);
  EXPECT_THROW(validate_schedule({ScheduleKind::fast, 100, std::nan("")}, "run 1"), InvalidInput);
  EXPECT_NO_THROW(validate_schedule({ScheduleKind::exponential, 2, 0.5}, "run 1"));
}

TEST(Schedule, InitialEtaReachesTheTargetAcceptance) {
  // Energy changes 1..100: the acceptance at the chosen eta is at least the target, and at half
  // that eta (the previous doubling) below it.
  std::vector<double> dE;
  for (int i = 1; i <= 100; ++i) dE.push_back(double(i));
  const double eta = find_initial_eta(dE, 0.8);
  EXPECT_GE(mean_acceptance(dE, eta), 0.8);
  EXPECT_LT(mean_acceptance(dE, 0.5 * eta), 0.8);
  // Moves into the penalty (dE = 1e4, a fifth of them) do not drive eta up to the penalty.
  std::vector<double> with_penalty = dE;
  for (int i = 0; i < 25; ++i) with_penalty.push_back(1e4);
  EXPECT_LT(find_initial_eta(with_penalty, 0.9), 1e3);
  // Nothing uphill: a small positive eta.
  EXPECT_GT(find_initial_eta({-1.0, 0.0}, 0.8), 0.0);
}

}  // namespace
}  // namespace condor
