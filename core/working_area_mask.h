#pragma once
// A dense bit grid of "inside the working area", baked from a Region once, so that the solvers'
// penalty test is an inline bit lookup instead of a virtual call per move.
//
// A voxel is inside when its centre is in the working area, or when it contains a cast lattice
// site (mark_inside): the cast lattice is then never penalised, whatever the voxel size.

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/region.h"
#include "core/types.h"

namespace condor {

class WorkingAreaMask {
 public:
  /// A mask that is inside everywhere (no penalty anywhere).
  static WorkingAreaMask everywhere();

  /// Sample region.in_working_area at the centres of voxels of edge `voxel` µm covering the
  /// region's bounds plus one voxel. Throws InvalidInput for a voxel size that is not positive
  /// or would need more than 2^34 voxels.
  static WorkingAreaMask sample(const Region& region, double voxel);

  /// Mark the voxels that contain these points (#points by 3, µm) inside.
  void mark_inside(const Points& points);

  /// Inside the working area? Points off the grid are outside.
  bool inside(const Vec3& p) const {
    if (everywhere_) return true;
    const double fx = (p.x() - origin_.x()) * inv_voxel_;
    const double fy = (p.y() - origin_.y()) * inv_voxel_;
    const double fz = (p.z() - origin_.z()) * inv_voxel_;
    // Written so that NaN compares false and lands outside.
    if (!(fx >= 0.0 && fy >= 0.0 && fz >= 0.0)) return false;
    if (!(fx < double(dims_[0]) && fy < double(dims_[1]) && fz < double(dims_[2]))) return false;
    const auto i = static_cast<std::uint64_t>(fx), j = static_cast<std::uint64_t>(fy),
               k = static_cast<std::uint64_t>(fz);
    return voxel_inside((k * dims_[1] + j) * dims_[0] + i);
  }

  bool is_everywhere() const { return everywhere_; }
  /// The voxel test of inside() on its own, for callers that compute the voxel index themselves:
  /// voxel (i, j, k) is bit (k dims(1) + j) dims(0) + i.
  bool voxel_inside(std::uint64_t bit) const { return (bits_[bit >> 6] >> (bit & 63)) & 1u; }
  /// The voxel bits as words (bit b of the grid is bit b mod 64 of word b / 64), for the sweep
  /// kernel (core/sweep_kernel.h); empty for everywhere().
  const std::uint64_t* voxel_words() const { return bits_.data(); }
  double inv_voxel() const { return inv_voxel_; }
  double voxel() const { return voxel_; }
  const Vec3& origin() const { return origin_; }
  std::uint64_t dims(int axis) const { return dims_[std::size_t(axis)]; }
  /// Number of inside voxels times the voxel volume, µm^3.
  double inside_volume() const;
  std::size_t bytes() const { return bits_.size() * sizeof(std::uint64_t); }

 private:
  bool everywhere_ = false;
  double voxel_ = 1.0;
  double inv_voxel_ = 1.0;
  Vec3 origin_ = Vec3::Zero();
  std::array<std::uint64_t, 3> dims_{0, 0, 0};
  std::vector<std::uint64_t> bits_;
};

/// Where a step from `from` (inside) towards `to` (outside) ends at the mask's walls: `to` with
/// one Cartesian component reset to `from`'s, or else two, the first in x, y, z order that is
/// inside; else `from`. The walls of a voxel mask are axis planes, so a point at a wall slides
/// along it instead of stopping, as a projected-gradient method does at an active bound.
Vec3 step_along_walls(const WorkingAreaMask& mask, const Vec3& from, const Vec3& to);

}  // namespace condor
