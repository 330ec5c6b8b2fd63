#include "geometry/tissue_mesh.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <openvdb/openvdb.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "core/error.h"
#include "geometry/check_mesh.h"
#include "geometry/tissue_deformation.h"
#include "geometry/tissue_untangle.h"
#include "geometry/volume_to_triangle_mesh.h"

namespace condor {
namespace {

using Clock = std::chrono::steady_clock;

// Seconds since `t`, and `t` moved to now.
double lap(Clock::time_point& t) {
  const Clock::time_point now = Clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}

// The volume match (TissueSurfaceOptions::target_volume) meshes at most this many levels.
constexpr int kMaxSurfaces = 6;

// The tissue as a density in the space of the contracted cells: every cell contributes
// W(|S_i (x - x_i)| / h) round its current position x_i, W(r) = (1 - r^2)^3 for r < 1, where
// S_i = F_i^-1 maps the cell's neighbourhood back to the cast (F_i the local affine fit of
// tissue_deformation.h, singular values clamped to >= 1/4 of the largest so that a degenerate
// or inverted neighbourhood still gives a kernel) and h a support radius in the cast's units.
// Under an affine deformation the field is the cast's field carried along exactly, so the
// surface follows the cells as the carried surface would, and being a level set of one field it
// cannot cross itself, however tangled the cells. Stored negated (inside < iso), in leaves of
// 8^3 voxels each summing its cells in index order: deterministic whatever the thread count.
struct TissueField {
  openvdb::FloatGrid::Ptr grid;
  Vec3 offset;
  double plateau = 0.0;  ///< the field deep inside an undeformed lattice
  /// Voxels by field value: bin b holds the values in [b, b + 1) * bin_width (the last bin all
  /// above), so that the volume above a level is known without meshing it.
  std::vector<std::uint32_t> histogram;
  double bin_width = 0.0, voxel_volume = 0.0;

  // Volume of the voxels whose value is above `level` (the field's units), µm^3, interpolating
  // linearly within a bin.
  double volume_above(double level) const {
    const double x = level / bin_width;
    const std::size_t b = std::size_t(std::clamp(x, 0.0, double(histogram.size() - 1)));
    double count = double(histogram[b]) * (double(b + 1) - std::clamp(x, double(b), double(b + 1)));
    for (std::size_t k = b + 1; k < histogram.size(); ++k) count += double(histogram[k]);
    return count * voxel_volume;
  }
  // The level whose volume_above is `volume` (bisection: volume_above falls as the level rises).
  double level_of_volume(double volume) const {
    double lo = 0.0, hi = bin_width * double(histogram.size());
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (volume_above(mid) > volume ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

// The field of an undeformed FCC lattice at one of its sites, support `h` (l0 units).
double lattice_plateau(double h) {
  const int n = int(std::ceil(h * std::numbers::sqrt2));
  double sum = 0.0;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k) {
        if ((i + j + k) % 2 != 0) continue;
        const double r2 = 0.5 * double(i * i + j * j + k * k) / (h * h);
        if (r2 < 1.0) sum += (1.0 - r2) * (1.0 - r2) * (1.0 - r2);
      }
  return sum;
}

TissueField tissue_field(const Points& reference, const Points& positions, double l0,
                         const TissueSurfaceOptions& o, TissueSurfaceReport::Seconds& seconds) {
  Clock::time_point clock = Clock::now();
  const Eigen::Index n = reference.rows();
  std::vector<Eigen::Matrix3d> gradients =
      deformation_gradients(reference, reference, positions, l0);
  const double h = o.support * l0;
  // Per cell: the metric A = S / h (|A y| < 1 inside the support) and the support's half-extents.
  std::vector<Eigen::Matrix3d> metric(static_cast<std::size_t>(n));
  std::vector<Vec3> extent(static_cast<std::size_t>(n));
  double log_scale = 0.0;
  tbb::parallel_for(Eigen::Index{0}, n, [&](Eigen::Index i) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(gradients[std::size_t(i)], Eigen::ComputeFullU);
    Vec3 sigma = svd.singularValues();
    const double floor = std::max(0.25 * sigma[0], 1e-3);
    sigma = sigma.cwiseMax(floor);
    const Eigen::Matrix3d us = svd.matrixU() * sigma.asDiagonal();
    metric[std::size_t(i)] = sigma.cwiseInverse().asDiagonal() * svd.matrixU().transpose() / h;
    extent[std::size_t(i)] = h * us.rowwise().norm();
  });
  for (Eigen::Index i = 0; i < n; ++i)
    log_scale += std::log(std::abs(gradients[std::size_t(i)].determinant()) + 1e-12);
  // Not needed past here: freed before the leaves are made (72 bytes a cell).
  std::vector<Eigen::Matrix3d>().swap(gradients);
  // Voxels sized by the mean linear contraction, so the mesh's resolution is tied to l0 in the
  // cast whatever the contraction (within 5x).
  const double scale = std::clamp(std::exp(log_scale / (3.0 * double(n))), 0.2, 1.0);
  const double voxel = o.voxel * l0 * scale;
  const Vec3 lo = positions.colwise().minCoeff().transpose();
  const Vec3 hi = positions.colwise().maxCoeff().transpose();
  if (!((hi - lo).maxCoeff() / voxel < double(1 << 20))) {
    std::ostringstream os;
    os << "tissue surface: the cells span " << (hi - lo).maxCoeff() << " µm, too large for a "
       << voxel << " µm grid";
    throw InvalidInput(os.str());
  }
  openvdb::initialize();
  TissueField out;
  out.offset = (0.5 * (lo + hi) / voxel).array().round() * voxel;
  out.plateau = lattice_plateau(o.support);
  // Which leaves (8^3 voxels, index coordinates >> 3) each cell's support box reaches.
  using Key = std::array<std::int32_t, 3>;
  auto index_of = [&](double x, int a) {
    return std::int32_t(std::floor((x - out.offset[a]) / voxel));
  };
  auto leaf_box = [&](Eigen::Index i, Key& l, Key& u) {
    for (int a = 0; a < 3; ++a) {
      l[std::size_t(a)] = index_of(positions(i, a) - extent[std::size_t(i)][a], a) >> 3;
      u[std::size_t(a)] = index_of(positions(i, a) + extent[std::size_t(i)][a], a) >> 3;
    }
  };
  // Counted first, so that the list is allocated once at its size (a growing vector would hold
  // up to twice that at its last reallocation: a large share of a large run's peak memory).
  std::size_t touch_count = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    Key l{}, u{};
    leaf_box(i, l, u);
    touch_count +=
        std::size_t(u[0] - l[0] + 1) * std::size_t(u[1] - l[1] + 1) * std::size_t(u[2] - l[2] + 1);
  }
  std::vector<std::pair<Key, std::int32_t>> touches;
  touches.reserve(touch_count);
  for (Eigen::Index i = 0; i < n; ++i) {
    Key l{}, u{};
    leaf_box(i, l, u);
    for (std::int32_t z = l[2]; z <= u[2]; ++z)
      for (std::int32_t y = l[1]; y <= u[1]; ++y)
        for (std::int32_t x = l[0]; x <= u[0]; ++x)
          touches.push_back({Key{x, y, z}, std::int32_t(i)});
  }
  std::sort(touches.begin(), touches.end());
  std::vector<std::size_t> starts;
  for (std::size_t t = 0; t < touches.size(); ++t)
    if (t == 0 || touches[t].first != touches[t - 1].first) starts.push_back(t);
  starts.push_back(touches.size());
  using Leaf = openvdb::FloatTree::LeafNodeType;
  std::vector<Leaf*> leaves(starts.size() - 1, nullptr);
  tbb::parallel_for(std::size_t{0}, leaves.size(), [&](std::size_t g) {
    const Key& k = touches[starts[g]].first;
    const openvdb::Coord origin(k[0] * 8, k[1] * 8, k[2] * 8);
    std::array<float, 512> acc{};
    for (std::size_t t = starts[g]; t < starts[g + 1]; ++t) {
      const Eigen::Index i = touches[t].second;
      const Eigen::Matrix3d& A = metric[std::size_t(i)];
      const Vec3 c = positions.row(i).transpose() - out.offset;
      const Vec3& e = extent[std::size_t(i)];
      int lo_v[3], hi_v[3];
      for (int a = 0; a < 3; ++a) {
        lo_v[a] = std::max(0, int(std::floor((c[a] - e[a]) / voxel)) - origin[a]);
        hi_v[a] = std::min(7, int(std::ceil((c[a] + e[a]) / voxel)) - origin[a]);
      }
      for (int x = lo_v[0]; x <= hi_v[0]; ++x)
        for (int y = lo_v[1]; y <= hi_v[1]; ++y) {
          const Vec3 base =
              A *
              (Vec3(double(origin[0] + x), double(origin[1] + y), double(origin[2])) * voxel - c);
          const Vec3 dz = A.col(2) * voxel;
          // |base + z dz|^2 < 1 on an interval of z: solve the quadratic instead of testing the
          // whole column of the support's box.
          const double qa = dz.squaredNorm(), qb = base.dot(dz), qc = base.squaredNorm() - 1.0;
          const double disc = qb * qb - qa * qc;
          if (disc <= 0.0) continue;
          const double root = std::sqrt(disc);
          const int z0 = std::max(lo_v[2], int(std::ceil((-qb - root) / qa)));
          const int z1 = std::min(hi_v[2], int(std::floor((-qb + root) / qa)));
          for (int z = z0; z <= z1; ++z) {
            const double r2 = (base + double(z) * dz).squaredNorm();
            if (r2 < 1.0) {
              const double t1 = 1.0 - r2;
              acc[std::size_t(x * 64 + y * 8 + z)] += float(t1 * t1 * t1);
            }
          }
        }
    }
    Leaf* leaf = new Leaf(origin, 0.0f, true);
    for (std::size_t v = 0; v < 512; ++v) leaf->setValueOnly(openvdb::Index(v), -acc[v]);
    leaves[g] = leaf;
  });
  out.bin_width = 2.0 * out.plateau / 4096.0;
  out.voxel_volume = voxel * voxel * voxel;
  out.histogram.assign(4096, 0);
  for (const Leaf* leaf : leaves)
    for (auto v = leaf->cbeginValueAll(); v; ++v) {
      const double value = -double(*v);
      if (value > 0.0)
        ++out.histogram[std::min(std::size_t(value / out.bin_width), out.histogram.size() - 1)];
    }
  out.grid = openvdb::FloatGrid::create(0.0f);
  out.grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
  for (Leaf* leaf : leaves) out.grid->tree().addLeaf(leaf);
  seconds.density += lap(clock);
  return out;
}

// The level set `iso` of the (negated) field as volumeToMesh meshes it, µm: its own shared
// vertices (no welding by coordinates, which could join different sheets that meet at one
// point), every shell, consistently oriented by the field's gradient (the sign of the
// orientation is volumeToMesh's convention, fixed later).
TriangleMesh mesh_level(const TissueField& d, double iso, double adaptivity) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*d.grid, points, triangles, quads, iso, adaptivity);
  return volume_to_triangle_mesh(points, triangles, quads, d.offset);
}

// Cells missing from the middle of the cast leave a void, whose shell is wound against the
// outer ones (a negative volume where theirs is positive): it is dropped, so the void is tissue
// (docs/outputs.md, one closed body; tested). What remains is one shell per connected piece of
// tissue, outward; every piece is kept, however small: no
// tissue is dropped silently.
TriangleMesh outward_bodies(const TriangleMesh& cast_surface, std::size_t& bodies) {
  std::vector<TriangleMesh> kept = split_bodies(cast_surface);
  CONDOR_CHECK_MSG(!kept.empty(), "tissue surface is empty");
  // volumeToMesh winds faces for its own convention; the orientation that gives the largest
  // shell a positive volume points out.
  double largest = 0.0;
  std::vector<double> volumes;
  for (const TriangleMesh& shell : kept) {
    volumes.push_back(mesh_volume(shell));
    if (std::abs(volumes.back()) > std::abs(largest)) largest = volumes.back();
  }
  std::size_t n_kept = 0;
  for (std::size_t b = 0; b < kept.size(); ++b)
    if ((volumes[b] < 0.0) == (largest < 0.0)) kept[n_kept++] = std::move(kept[b]);
  kept.resize(n_kept);
  bodies = kept.size();
  TriangleMesh mesh = merge_meshes(kept);
  if (largest < 0.0) mesh.faces.col(1).swap(mesh.faces.col(2));
  return mesh;
}

}  // namespace

TriangleMesh tissue_surface(const Points& reference, const Points& positions, double l0) {
  return tissue_surface(reference, positions, l0, TissueSurfaceOptions{});
}

TriangleMesh tissue_surface(const Points& reference, const Points& positions, double l0,
                            const TissueSurfaceOptions& o, TissueSurfaceReport* report) {
  if (reference.rows() == 0) throw InvalidInput("tissue surface: no cells");
  if (positions.rows() != reference.rows()) {
    std::ostringstream os;
    os << "tissue surface: " << positions.rows() << " positions for " << reference.rows()
       << " cells";
    throw InvalidInput(os.str());
  }
  if (!(l0 > 0.0) || !std::isfinite(l0)) {
    std::ostringstream os;
    os << "tissue surface: l0 = " << l0 << " µm: must be positive and finite";
    throw InvalidInput(os.str());
  }
  if (!reference.allFinite() || !positions.allFinite())
    throw InvalidInput("tissue surface: a cell position is not finite");
  if (!(o.support >= 1.0 && o.support <= 4.0) || !(o.iso > 0.0 && o.iso < 1.0) ||
      !(o.voxel > 0.0 && o.voxel <= 1.0) || !(o.adaptivity >= 0.0 && o.adaptivity <= 1.0) ||
      !(o.target_volume >= 0.0) || !std::isfinite(o.target_volume) || !(o.volume_tolerance > 0.0))
    throw InvalidInput(
        "tissue surface: need support in [1, 4], iso in (0, 1), voxel in (0, 1], adaptivity in "
        "[0, 1], a finite target volume >= 0 and a positive volume tolerance");

  TissueSurfaceReport r;
  const TissueField field = tissue_field(reference, positions, l0, o, r.seconds);
  Clock::time_point t = Clock::now();
  struct Level {
    TriangleMesh mesh;
    double fraction = 0.0, volume = 0.0;
    std::size_t bodies = 0;
  };
  auto level_at = [&](double fraction) {
    Level c;
    c.fraction = fraction;
    const TriangleMesh m = mesh_level(field, -fraction * field.plateau, o.adaptivity);
    r.seconds.mesh += lap(t);
    c.mesh = outward_bodies(m, c.bodies);
    c.volume = enclosed_volume(c.mesh);
    r.seconds.bodies += lap(t);
    return c;
  };
  Level best;
  if (o.target_volume <= 0.0) {
    best = level_at(o.iso);
    r.surfaces = 1;
  }
  if (o.target_volume > 0.0) {
    // The voxels above a level give its volume without meshing, up to the discretisation,
    // whose ratio to the mesh's volume varies slowly with the level: so the level whose voxel
    // volume, scaled by the ratio found at the last mesh, is the target, then secant steps on
    // the meshes' volumes (the volume falls as the level rises; the level sets are nested).
    const double target = o.target_volume, P = field.plateau;
    auto error = [&](const Level& c) { return c.volume / target - 1.0; };
    Level last = level_at(field.level_of_volume(target) / P);
    r.surfaces = 1;
    best = last;
    double ratio = last.volume / field.volume_above(last.fraction * P);
    std::optional<Level> previous;
    while (std::abs(error(best)) > o.volume_tolerance && r.surfaces < kMaxSurfaces) {
      double x = field.level_of_volume(target / ratio) / P;
      if (previous && previous->volume != last.volume)
        x = last.fraction + (target - last.volume) * (last.fraction - previous->fraction) /
                                (last.volume - previous->volume);
      if (!(x > 0.0 && x < 2.0) || std::abs(x - last.fraction) < 1e-7) break;
      Level c = level_at(x);
      ++r.surfaces;
      ratio = c.volume / field.volume_above(c.fraction * P);
      previous = std::move(last);
      last = c;
      if (std::abs(error(c)) < std::abs(error(best))) best = std::move(c);
    }
  }
  r.level = best.fraction;
  r.bodies = best.bodies;
  TriangleMesh mesh = std::move(best.mesh);
  t = Clock::now();
  const UntangleReport untangled = smooth_self_intersections(mesh);
  r.seconds.untangle = lap(t);
  r.folded_pairs = untangled.intersecting_pairs;
  r.remaining_pairs = untangled.remaining_pairs;
  if (report) *report = r;
  return mesh;
}

}  // namespace condor
