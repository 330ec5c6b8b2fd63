#include "core/analytic_region.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace condor {
namespace {

TEST(AnalyticRegion, CylinderWell) {
  const CylinderRegion w(3300.0, 660.0);
  EXPECT_TRUE(w.in_working_area(Vec3(0, 0, 1)));
  EXPECT_TRUE(w.in_working_area(Vec3(3299, 0, 659)));
  EXPECT_FALSE(w.in_working_area(Vec3(2400, 2400, 10)));
  EXPECT_FALSE(w.in_working_area(Vec3(0, 0, 661)));
  EXPECT_TRUE(w.in_penalty(Vec3(0, 0, -1)));
  EXPECT_FALSE(w.in_tether(Vec3(0, 0, 1)));
  EXPECT_THROW(CylinderRegion(-1.0, 1.0), InvalidInput);
}

TEST(AnalyticRegion, IShapeHasClampsAtBothEnds) {
  const IShape s{};
  const IShapeRegion r(s);
  const double end = 0.5 * s.centre_length + s.bar_length;
  EXPECT_TRUE(r.in_working_area(Vec3(0, 0.49 * s.centre_width, 1)));
  EXPECT_FALSE(r.in_working_area(Vec3(0, 0.51 * s.centre_width, 1)));  // beside the strip
  EXPECT_TRUE(r.in_working_area(Vec3(end - 1, 0.49 * s.bar_width, 1)));
  EXPECT_TRUE(r.in_tether(Vec3(end - 1, 0, 1)));
  EXPECT_TRUE(r.in_tether(Vec3(-end + 1, 0, 1)));
  EXPECT_FALSE(r.in_tether(Vec3(0, 0, 1)));
  EXPECT_FALSE(r.in_tether(Vec3(end + 1, 0, 1)));  // outside the mold
}

TEST(AnalyticRegion, PillarBoxHoldsCellsAroundItsFourPillars) {
  const PillarBox s{};
  const PillarBoxRegion r(s);
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) {
      const Vec3 axis(sx * s.pillar_x, sy * s.pillar_y, 10);
      EXPECT_FALSE(r.in_working_area(axis)) << "inside a pillar";
      const Vec3 near = axis + Vec3(s.pillar_radius + 0.5 * s.capture_distance, 0, 0);
      EXPECT_TRUE(r.in_working_area(near));
      EXPECT_TRUE(r.in_tether(near));
      EXPECT_FALSE(r.in_tether(axis + Vec3(s.pillar_radius + 2 * s.capture_distance, 0, 0)));
    }
  EXPECT_TRUE(r.in_working_area(Vec3(0, 0, 10)));
  EXPECT_FALSE(r.in_tether(Vec3(0, 0, 10)));
}

}  // namespace
}  // namespace condor
