#include "geometry/tissue_mesh.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "geometry/check_mesh.h"

namespace condor {
namespace {

// The particle list interface of ParticlesToLevelSet, positions relative to `offset`.
class ParticleList {
 public:
  using PosType = openvdb::Vec3R;
  ParticleList(const Points& p, const Vec3& offset) : p_(p), offset_(offset) {}
  std::size_t size() const { return std::size_t(p_.rows()); }
  void getPos(std::size_t n, openvdb::Vec3R& xyz) const {
    const Eigen::Index i = Eigen::Index(n);
    xyz = openvdb::Vec3R(p_(i, 0) - offset_.x(), p_(i, 1) - offset_.y(), p_(i, 2) - offset_.z());
  }

 private:
  const Points& p_;
  Vec3 offset_;
};

// Median distance from a cell to its nearest neighbour, over up to ~20k sampled cells; cells are
// binned at 1.5 l0 so that neighbours up to that distance are found. l0 when none are.
double median_neighbour_distance(const Points& p, double l0) {
  const Eigen::Index n = p.rows();
  if (n < 2) return l0;
  const double cell = 1.5 * l0;
  const Vec3 lo = p.colwise().minCoeff().transpose();
  auto key_of = [&](const Vec3& x) {
    const Eigen::Vector3d f = ((x - lo) / cell).array().floor();
    return (std::uint64_t(f.x()) << 42) | (std::uint64_t(f.y()) << 21) | std::uint64_t(f.z());
  };
  std::unordered_map<std::uint64_t, std::vector<Eigen::Index>> bins;
  for (Eigen::Index i = 0; i < n; ++i) bins[key_of(p.row(i).transpose())].push_back(i);
  const Eigen::Index stride = std::max<Eigen::Index>(1, n / 20000);
  std::vector<double> d;
  for (Eigen::Index i = 0; i < n; i += stride) {
    const Vec3 x = p.row(i).transpose();
    const Eigen::Vector3d f = ((x - lo) / cell).array().floor();
    double best = std::numeric_limits<double>::infinity();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (f.x() + dx < 0 || f.y() + dy < 0 || f.z() + dz < 0) continue;
          const std::uint64_t k = (std::uint64_t(f.x() + dx) << 42) |
                                  (std::uint64_t(f.y() + dy) << 21) | std::uint64_t(f.z() + dz);
          const auto it = bins.find(k);
          if (it == bins.end()) continue;
          for (Eigen::Index j : it->second)
            if (j != i) best = std::min(best, (p.row(j).transpose() - x).squaredNorm());
        }
    if (std::isfinite(best) && best > 0.0) d.push_back(std::sqrt(best));
  }
  if (d.empty()) return l0;
  std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

TriangleMesh tissue_surface(const Points& positions_um, double l0_um) {
  return tissue_surface(positions_um, l0_um, TissueSurfaceOptions{});
}

TriangleMesh tissue_surface(const Points& positions, double l0, const TissueSurfaceOptions& o) {
  if (positions.rows() == 0) throw InvalidInput("tissue surface: no cells");
  if (!(l0 > 0.0) || !std::isfinite(l0)) {
    std::ostringstream os;
    os << "tissue surface: l0 = " << l0 << " µm: must be positive and finite";
    throw InvalidInput(os.str());
  }
  if (!positions.allFinite()) throw InvalidInput("tissue surface: a cell position is not finite");
  if (!(o.particle_radius > o.boundary_offset) || !(o.boundary_offset > 0.0) || !(o.voxel > 0.0))
    throw InvalidInput("tissue surface: need particle_radius > boundary_offset > 0 and voxel > 0");
  const Vec3 lo = positions.colwise().minCoeff().transpose();
  const Vec3 hi = positions.colwise().maxCoeff().transpose();
  // Cells packed far tighter than l0 would be a broken state; do not let them blow up the grid.
  const double h = std::max(median_neighbour_distance(positions, l0), 0.05 * l0);
  // Strongly contracted tissue (Delta ~ 0.8) packs cells to a fraction of l0 across their axis;
  // a voxel tied to that spacing alone made meshes of ~10^7 triangles for a 60k-cell mold. Floor
  // the voxel at l0 / 8 (the spheres stay >= 1 voxel in radius, ParticlesToLevelSet's minimum).
  const double voxel = std::max(o.voxel * h, 0.125 * l0), radius = o.particle_radius * h;
  const double erode = radius - o.boundary_offset * h;
  if (!((hi - lo).maxCoeff() / voxel < double(1 << 20))) {
    std::ostringstream os;
    os << "tissue surface: the cells span " << (hi - lo).maxCoeff() << " µm, too large for a "
       << voxel << " µm level set";
    throw InvalidInput(os.str());
  }
  openvdb::initialize();
  const Vec3 offset = (0.5 * (lo + hi) / voxel).array().round() * voxel;
  const ParticleList particles(positions, offset);
  auto grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, 3.0);
  openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
  raster.setRmin(1.0);
  raster.rasterizeSpheres(particles, radius);
  raster.finalize(true);
  // The union of spheres is an exact distance only outside; rebuild it as an exact signed
  // distance deep enough inside to erode by `erode` (the closing's second half).
  const float in_band = float(erode / voxel) + 3.0f;
  auto sdf = openvdb::tools::levelSetRebuild(*grid, 0.0f, 3.0f, in_band);
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*sdf, points, triangles, quads, -erode, 0.0);

  TriangleMesh mesh;
  mesh.vertices.resize(Eigen::Index(points.size()), 3);
  for (std::size_t v = 0; v < points.size(); ++v)
    mesh.vertices.row(Eigen::Index(v)) << double(points[v].x()) + offset.x(),
        double(points[v].y()) + offset.y(), double(points[v].z()) + offset.z();
  mesh.faces.resize(Eigen::Index(triangles.size() + 2 * quads.size()), 3);
  Eigen::Index f = 0;
  for (const auto& t : triangles) mesh.faces.row(f++) << int(t[0]), int(t[1]), int(t[2]);
  for (const auto& q : quads) {
    // Split along the shorter diagonal: better-shaped triangles.
    const double d02 = double((points[q[0]] - points[q[2]]).lengthSqr());
    const double d13 = double((points[q[1]] - points[q[3]]).lengthSqr());
    if (d02 <= d13) {
      mesh.faces.row(f++) << int(q[0]), int(q[1]), int(q[2]);
      mesh.faces.row(f++) << int(q[0]), int(q[2]), int(q[3]);
    } else {
      mesh.faces.row(f++) << int(q[0]), int(q[1]), int(q[3]);
      mesh.faces.row(f++) << int(q[1]), int(q[2]), int(q[3]);
    }
  }
  mesh = weld_vertices(mesh);
  CONDOR_CHECK_MSG(mesh.faces.rows() > 0,
                   "tissue surface of " << positions.rows() << " cells has no faces");
  // volumeToMesh winds faces for its own convention; make them point out.
  if (mesh_volume(mesh) < 0.0) mesh.faces.col(1).swap(mesh.faces.col(2));
  return mesh;
}

}  // namespace condor
