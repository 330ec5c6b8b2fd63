#include "core/working_area_mask.h"

#include <tbb/parallel_for.h>

#include <bit>
#include <sstream>

#include "core/error.h"

namespace condor {

WorkingAreaMask WorkingAreaMask::everywhere() {
  WorkingAreaMask m;
  m.everywhere_ = true;
  return m;
}

WorkingAreaMask WorkingAreaMask::sample(const Region& region, double voxel) {
  if (!(voxel > 0.0) || !std::isfinite(voxel)) {
    std::ostringstream os;
    os << "voxel size = " << voxel << " µm: must be a positive finite number";
    throw InvalidInput(os.str());
  }
  const Aabb box = region.bounds();
  WorkingAreaMask m;
  m.voxel_ = voxel;
  m.inv_voxel_ = 1.0 / voxel;
  m.origin_ = box.lo - Vec3::Constant(voxel);
  double total = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double n = std::ceil(box.extent()[a] / voxel) + 2.0;
    if (!std::isfinite(n) || n < 1.0) throw InvalidInput("region bounds are not a finite box");
    m.dims_[std::size_t(a)] = static_cast<std::uint64_t>(n);
    total *= n;
  }
  if (total > double(std::uint64_t(1) << 34)) {
    std::ostringstream os;
    os << "voxel size = " << voxel << " µm: the working-area mask would need " << total
       << " voxels (more than 2^34); use a coarser voxel or larger l0";
    throw InvalidInput(os.str());
  }
  const std::uint64_t nx = m.dims_[0], ny = m.dims_[1], nz = m.dims_[2];
  const std::uint64_t row_words = (nx + 63) / 64;
  // Rows padded to whole words while sampling, so that threads never share a word; packed after.
  std::vector<std::uint64_t> padded(row_words * ny * nz, 0);
  tbb::parallel_for(std::uint64_t{0}, nz * ny, [&](std::uint64_t row) {
    const std::uint64_t k = row / ny, j = row % ny;
    for (std::uint64_t i = 0; i < nx; ++i) {
      const Vec3 p = m.origin_ + voxel * Vec3(double(i) + 0.5, double(j) + 0.5, double(k) + 0.5);
      if (region.in_working_area(p))
        padded[row * row_words + i / 64] |= std::uint64_t(1) << (i % 64);
    }
  });
  m.bits_.assign((nx * ny * nz + 63) / 64, 0);
  for (std::uint64_t row = 0; row < ny * nz; ++row) {
    for (std::uint64_t i = 0; i < nx; ++i) {
      if ((padded[row * row_words + i / 64] >> (i % 64)) & 1u) {
        const std::uint64_t bit = row * nx + i;
        m.bits_[bit >> 6] |= std::uint64_t(1) << (bit & 63);
      }
    }
  }
  return m;
}

void WorkingAreaMask::mark_inside(const Points& points) {
  if (everywhere_) return;
  for (Eigen::Index r = 0; r < points.rows(); ++r) {
    const Vec3 p = points.row(r).transpose();
    const Vec3 f = (p - origin_) * inv_voxel_;
    if (!(f.x() >= 0 && f.y() >= 0 && f.z() >= 0)) continue;
    if (!(f.x() < double(dims_[0]) && f.y() < double(dims_[1]) && f.z() < double(dims_[2])))
      continue;
    const std::uint64_t bit =
        (std::uint64_t(f.z()) * dims_[1] + std::uint64_t(f.y())) * dims_[0] + std::uint64_t(f.x());
    bits_[bit >> 6] |= std::uint64_t(1) << (bit & 63);
  }
}

double WorkingAreaMask::inside_volume() const {
  std::uint64_t n = 0;
  for (std::uint64_t w : bits_) n += static_cast<std::uint64_t>(std::popcount(w));
  return double(n) * voxel_ * voxel_ * voxel_;
}

Vec3 step_along_walls(const WorkingAreaMask& mask, const Vec3& from, const Vec3& to) {
  for (int drop = 0; drop < 3; ++drop) {
    Vec3 p = to;
    p[drop] = from[drop];
    if (mask.inside(p)) return p;
  }
  for (int keep = 0; keep < 3; ++keep) {
    Vec3 p = from;
    p[keep] = to[keep];
    if (mask.inside(p)) return p;
  }
  return from;
}

}  // namespace condor
