#pragma once
// Closed test shapes with known volumes, and writers of mesh files (good and broken) for tests.

#include <filesystem>
#include <string>

#include "geometry/triangle_mesh.h"

namespace condor::testing {

/// Axis-aligned box, outward faces. Volume (hi-lo).prod().
TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi);
/// Closed cylinder along z from z0 to z1 with n sides (a prism); volume n/2 r^2 sin(2 pi/n) h.
TriangleMesh cylinder_mesh(const Vec3& centre, double radius, double z0, double z1, int n);
/// Torus about the z axis, major radius R, minor r, n x m quads.
TriangleMesh torus_mesh(const Vec3& centre, double R, double r, int n, int m);
/// UV sphere with n rings and 2n segments.
TriangleMesh sphere_mesh(const Vec3& centre, double radius, int n);

/// A fresh empty folder under the system temp folder, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// ASCII STL (coordinates in file units = µm / scale), faces split over `solids` solid blocks.
void write_ascii_stl(const std::filesystem::path& file, const TriangleMesh& mesh, int solids = 1,
                     double scale = 1.0);
/// Binary STL; `declared` overrides the triangle count in the header (-1 = the real count).
void write_binary_stl(const std::filesystem::path& file, const TriangleMesh& mesh,
                      long declared = -1, double scale = 1.0);
/// Wavefront OBJ with the given faces, plus a line record and a point record to be ignored.
void write_obj(const std::filesystem::path& file, const TriangleMesh& mesh, double scale = 1.0);
void write_text(const std::filesystem::path& file, const std::string& text);

}  // namespace condor::testing
