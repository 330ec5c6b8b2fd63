#pragma once
// The mold as voxel masks: the cavity and tether meshes turned into OpenVDB level sets at a
// resolution tied to l0 (default voxel l0/4), answering core's Region questions. The cavity's
// level set decides a point only where its exact near-surface distances prove the side (all
// points beyond 1.8 voxels, most beyond a quarter voxel); tethers' where |phi| > 1.5 voxels.
// Elsewhere CGAL's exact side-of-mesh test decides, so a lattice site's status does not depend
// on the voxel size.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/region.h"
#include "geometry/triangle_mesh.h"

namespace condor {

struct MoldSpec {
  std::vector<TriangleMesh> cavity;        ///< bodies of the cavity the gel is cast into, µm
  std::vector<TriangleMesh> tethers;       ///< tether bodies (pillars, bars), µm; may be empty
  std::string cavity_label;                ///< for messages, e.g. "cavity.stl"
  std::vector<std::string> tether_labels;  ///< one per tether body, or one for all, or none
  double voxel = 25.0;                     ///< voxel edge, µm; default l0 / 4
  double capture_distance = 0.0;  ///< cells this close to a tether are held by it, µm (>= 0)
  double l0 = 100.0;              ///< lattice spacing, µm: a cavity thinner than this is refused
  bool check_meshes = true;       ///< run require_sound_mesh on every body first
};

class MoldRegion : public Region {
 public:
  ~MoldRegion() override;
  MoldRegion(const MoldRegion&) = delete;
  MoldRegion& operator=(const MoldRegion&) = delete;

  /// The cavity's bounding box, µm.
  Aabb bounds() const override;
  /// Inside the cavity and outside every tether body (surfaces count as inside the cavity and
  /// inside the tether). Thread-safe.
  bool in_working_area(const Vec3& p) const override;
  /// Inside a tether body or within capture_distance of one. Thread-safe.
  bool in_tether(const Vec3& p) const override;
  /// Not in the working area. Thread-safe.
  bool in_penalty(const Vec3& p) const override;
  /// in_working_area decided by CGAL's exact test alone, never the level sets: slow; the
  /// reference the fast path is tested against.
  bool exact_in_working_area(const Vec3& p) const;

  /// Volume of the working-area level set, µm^3.
  double working_area_volume() const;
  /// Volume of the tether bodies inside the cavity (undilated), µm^3.
  double tether_volume() const;
  /// Mold material inside the cavity's bounding box: bounds volume minus working area, µm^3.
  double penalty_volume() const;
  double voxel() const;
  /// Number of queries CGAL's exact test has answered so far (the rest came from the level sets).
  std::size_t exact_queries() const;

  /// Write working_area.vdb, tether.vdb and penalty.vdb (FloatGrid level sets, world units µm)
  /// into `dir`, atomically. penalty.vdb is the bounding box padded by two voxels minus the
  /// working area. Throws InvalidInput naming the file when it cannot be written.
  void write_vdb(const std::filesystem::path& dir) const;

  struct Impl;

 private:
  explicit MoldRegion(std::unique_ptr<Impl> impl);
  friend std::unique_ptr<MoldRegion> make_mold_region(const MoldSpec& spec);
  std::unique_ptr<Impl> impl_;
};

/// Check (spec.check_meshes) and voxelize the mold. Throws InvalidInput naming the file and body
/// for: no cavity body; an unsound body (require_sound_mesh); voxel or capture distance out of
/// range; a cavity thinner than l0 or a working area smaller than one lattice site; a mold that
/// would need more voxels than fit in memory (coordinates of 1e9 mm...); a tether that does not
/// reach into the cavity (outside it, or not touching the gel).
std::unique_ptr<MoldRegion> make_mold_region(const MoldSpec& spec);

}  // namespace condor
