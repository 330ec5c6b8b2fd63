#include "core/rng.h"

#include <gtest/gtest.h>

#include <cmath>

namespace condor {
namespace {

TEST(Rng, UniformHasTheMomentsOfU01) {
  Rng r(42, 0);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  // Standard errors: mean 0.289/sqrt(n) = 6.5e-4, second moment 0.298/sqrt(n) = 6.7e-4; 5 sigma.
  EXPECT_NEAR(sum / n, 0.5, 3.3e-3);
  EXPECT_NEAR(sum2 / n, 1.0 / 3.0, 3.4e-3);
}

TEST(Rng, AdvanceSkipsDraws) {
  Rng a(7, 3), b(7, 3);
  for (int i = 0; i < 1000; ++i) a.next_u64();
  b.advance(1000);
  EXPECT_EQ(a.next_u64(), b.next_u64());
}

TEST(Rng, StreamsAndSeedsDiffer) {
  Rng a(1, 0), b(1, 1), c(2, 0);
  const auto x = a.next_u64(), y = b.next_u64(), z = c.next_u64();
  EXPECT_NE(x, y);
  EXPECT_NE(x, z);
  EXPECT_NE(y, z);
}

TEST(Rng, SphereDirectionsAreUniform) {
  // For uniform directions <s> = 0 and <s s^T> = I/3.
  Rng r(3, 0);
  const int n = 100000;
  Vec3 mean = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 s = uniform_on_sphere(r);
    ASSERT_NEAR(s.norm(), 1.0, 1e-12);
    mean += s;
    second += s * s.transpose();
  }
  mean /= n;
  second /= n;
  // Standard error of each mean component 1/sqrt(3n) = 1.8e-3; of <s_a^2> sqrt(4/45/n) = 9.4e-4.
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 9e-3);
  EXPECT_LT((second - Eigen::Matrix3d::Identity() / 3.0).cwiseAbs().maxCoeff(), 5e-3);
}

}  // namespace
}  // namespace condor
