#pragma once
// Analytic molds for tests, benchmarks and validation: the paper's three mold families as exact
// shapes. All lengths µm; the gel's height runs along z, the top view is the xy plane.

#include "core/region.h"

namespace condor {

/// A free box, no tethers.
class BoxRegion final : public Region {
 public:
  explicit BoxRegion(const Aabb& box);
  Aabb bounds() const override { return box_; }
  bool in_working_area(const Vec3& p) const override { return box_.contains(p); }
  bool in_tether(const Vec3&) const override { return false; }

 private:
  Aabb box_;
};

/// A free-floating gel in a cylindrical well: axis along z through (0, 0), z in [0, height].
class CylinderRegion final : public Region {
 public:
  CylinderRegion(double radius, double height);
  Aabb bounds() const override;
  bool in_working_area(const Vec3& p) const override;
  bool in_tether(const Vec3&) const override { return false; }

 private:
  double radius_, height_;
};

/// I-shaped clamp, long axis x, centred at the origin, z in [0, height]: a central strip
/// |x| <= centre_length/2, |y| <= centre_width/2 joined to two end bars
/// centre_length/2 < |x| <= centre_length/2 + bar_length, |y| <= bar_width/2. The outer
/// clamp_depth of each bar is held by the clamp (tether).
struct IShape {
  double centre_length = 8000.0;
  double centre_width = 3000.0;
  double bar_length = 1500.0;
  double bar_width = 6000.0;
  double height = 1000.0;
  double clamp_depth = 1000.0;
};
class IShapeRegion final : public Region {
 public:
  explicit IShapeRegion(const IShape& shape);
  Aabb bounds() const override;
  bool in_working_area(const Vec3& p) const override;
  bool in_tether(const Vec3& p) const override;

 private:
  IShape s_;
};

/// Rectangular mold, long axis x, centred at the origin, z in [0, height], with four vertical
/// cylindrical pillars of radius pillar_radius at (±pillar_x, ±pillar_y). The gel fills the box
/// outside the pillars; cells within capture_distance of a pillar's surface are tethered.
struct PillarBox {
  double length = 10000.0;
  double width = 5000.0;
  double height = 1000.0;
  double pillar_radius = 500.0;
  double pillar_x = 4000.0;
  double pillar_y = 1500.0;
  double capture_distance = 150.0;
};
class PillarBoxRegion final : public Region {
 public:
  explicit PillarBoxRegion(const PillarBox& shape);
  Aabb bounds() const override;
  bool in_working_area(const Vec3& p) const override;
  bool in_tether(const Vec3& p) const override;

 private:
  /// Distance in the xy plane from p to the nearest pillar axis.
  double pillar_axis_distance(const Vec3& p) const;
  PillarBox s_;
};

}  // namespace condor
