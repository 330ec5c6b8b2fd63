#include "core/analytic_region.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

namespace condor {
namespace {
void require_positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream os;
    os << name << " = " << v << " µm: must be a positive finite length";
    throw InvalidInput(os.str());
  }
}
}  // namespace

BoxRegion::BoxRegion(const Aabb& box) : box_(box) {
  for (int a = 0; a < 3; ++a) require_positive(box.hi[a] - box.lo[a], "box extent");
}

CylinderRegion::CylinderRegion(double radius, double height) : radius_(radius), height_(height) {
  require_positive(radius, "well radius");
  require_positive(height, "gel height");
}

Aabb CylinderRegion::bounds() const {
  return {Vec3(-radius_, -radius_, 0.0), Vec3(radius_, radius_, height_)};
}

bool CylinderRegion::in_working_area(const Vec3& p) const {
  return p.z() >= 0.0 && p.z() <= height_ && p.x() * p.x() + p.y() * p.y() <= radius_ * radius_;
}

IShapeRegion::IShapeRegion(const IShape& s) : s_(s) {
  require_positive(s.centre_length, "centre_length");
  require_positive(s.centre_width, "centre_width");
  require_positive(s.bar_length, "bar_length");
  require_positive(s.bar_width, "bar_width");
  require_positive(s.height, "height");
  require_positive(s.clamp_depth, "clamp_depth");
  if (!(s.clamp_depth <= s.bar_length))
    throw InvalidInput("clamp_depth must not exceed bar_length");
}

Aabb IShapeRegion::bounds() const {
  const double hx = 0.5 * s_.centre_length + s_.bar_length;
  const double hy = 0.5 * std::max(s_.centre_width, s_.bar_width);
  return {Vec3(-hx, -hy, 0.0), Vec3(hx, hy, s_.height)};
}

bool IShapeRegion::in_working_area(const Vec3& p) const {
  if (!(p.z() >= 0.0 && p.z() <= s_.height)) return false;
  const double ax = std::abs(p.x()), ay = std::abs(p.y());
  if (ax <= 0.5 * s_.centre_length) return ay <= 0.5 * s_.centre_width;
  return ax <= 0.5 * s_.centre_length + s_.bar_length && ay <= 0.5 * s_.bar_width;
}

bool IShapeRegion::in_tether(const Vec3& p) const {
  return in_working_area(p) &&
         std::abs(p.x()) >= 0.5 * s_.centre_length + s_.bar_length - s_.clamp_depth;
}

PillarBoxRegion::PillarBoxRegion(const PillarBox& s) : s_(s) {
  require_positive(s.length, "length");
  require_positive(s.width, "width");
  require_positive(s.height, "height");
  require_positive(s.pillar_radius, "pillar_radius");
  if (!(s.capture_distance >= 0.0)) throw InvalidInput("capture_distance must be >= 0");
}

Aabb PillarBoxRegion::bounds() const {
  return {Vec3(-0.5 * s_.length, -0.5 * s_.width, 0.0),
          Vec3(0.5 * s_.length, 0.5 * s_.width, s_.height)};
}

double PillarBoxRegion::pillar_axis_distance(const Vec3& p) const {
  // The pillars sit symmetrically, so fold the point into the first quadrant.
  const double dx = std::abs(p.x()) - s_.pillar_x, dy = std::abs(p.y()) - s_.pillar_y;
  return std::sqrt(dx * dx + dy * dy);
}

bool PillarBoxRegion::in_working_area(const Vec3& p) const {
  return bounds().contains(p) && pillar_axis_distance(p) > s_.pillar_radius;
}

bool PillarBoxRegion::in_tether(const Vec3& p) const {
  return in_working_area(p) && pillar_axis_distance(p) <= s_.pillar_radius + s_.capture_distance;
}

}  // namespace condor
