#include "geometry/check_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "geometry/repair_mesh.h"

#include "tests/geometry/test_meshes.h"

namespace condor {
namespace {

std::string message_of(const TriangleMesh& m, const std::string& label) {
  try {
    require_sound_mesh(m, label);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(CheckMesh, SoundShapesPassWithTheirVolumes) {
  // Polyhedral volumes: exact formulas of the discretized shapes (not of the smooth ones).
  const auto box = testing::box_mesh(Vec3(-1, -2, -3), Vec3(4, 5, 6));
  const auto cyl = testing::cylinder_mesh(Vec3(0, 0, 0), 10.0, 0.0, 5.0, 64);
  const auto sph = testing::sphere_mesh(Vec3(1, 1, 1), 3.0, 24);
  const auto tor = testing::torus_mesh(Vec3(0, 0, 0), 10.0, 3.0, 64, 32);
  for (const TriangleMesh* m : {&box, &cyl, &sph, &tor}) {
    const MeshCheck c = check_mesh(*m);
    EXPECT_TRUE(c.sound()) << c.problems();
    EXPECT_TRUE(c.closed && c.outward && c.self_intersections_checked);
    EXPECT_EQ(message_of(*m, "x"), "");
  }
  EXPECT_NEAR(check_mesh(box).volume, 5.0 * 7.0 * 9.0, 1e-9);
  const double prism = 0.5 * 64 * 100.0 * std::sin(2 * std::numbers::pi / 64) * 5.0;
  EXPECT_NEAR(mesh_volume(cyl), prism, 1e-9 * prism);
  // Torus of quads split into triangles: within 1% of 2 pi^2 R r^2 at 64 x 32.
  EXPECT_NEAR(mesh_volume(tor), 2 * std::numbers::pi * std::numbers::pi * 10 * 9, 0.01 * 1777);
}

TEST(CheckMesh, OpenMeshCountsBorderEdges) {
  auto box = testing::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  TriangleMesh open = box;
  open.faces.conservativeResize(10, 3);  // drop the last two triangles: one square hole
  const MeshCheck c = check_mesh(open);
  EXPECT_EQ(c.border_edges, 4u);
  EXPECT_FALSE(c.sound());
  const std::string msg = message_of(open, "cavity.stl, body 1");
  EXPECT_TRUE(contains(msg, "cavity.stl, body 1: 4 border edges — the mesh is not closed")) << msg;
}

TEST(CheckMesh, InvertedNormalsAreReported) {
  auto box = testing::box_mesh(Vec3(0, 0, 0), Vec3(2, 2, 2));
  box.faces.col(1).swap(box.faces.col(2));
  const MeshCheck c = check_mesh(box);
  EXPECT_TRUE(c.closed);
  EXPECT_FALSE(c.outward);
  EXPECT_NEAR(c.volume, -8.0, 1e-12);
  EXPECT_TRUE(contains(message_of(box, "t.stl, body 1"), "normals point inward"));
}

TEST(CheckMesh, OneFlippedFaceIsInconsistentOrientation) {
  auto box = testing::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  std::swap(box.faces(3, 1), box.faces(3, 2));
  const MeshCheck c = check_mesh(box);
  EXPECT_EQ(c.inconsistent_edges, 3u);
  EXPECT_TRUE(contains(c.problems(), "inconsistently oriented"));
}

TEST(CheckMesh, SelfIntersectionIsCounted) {
  // Push the (1,1,1) corner of a unit cube through the opposite corner's faces.
  auto box = testing::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  box.vertices.row(7) << -0.5, -0.5, -0.5;
  const MeshCheck c = check_mesh(box);
  EXPECT_TRUE(c.self_intersections_checked);
  EXPECT_GT(c.self_intersections, 0u);
  EXPECT_TRUE(contains(message_of(box, "m.stl, body 1"), "self-intersecting"));
}

TEST(CheckMesh, ZeroVolumeAndDegenerateFaces) {
  // Two triangles back to back: closed, manifold, but encloses nothing.
  TriangleMesh pillow;
  pillow.vertices.resize(3, 3);
  pillow.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  pillow.faces.resize(2, 3);
  pillow.faces << 0, 1, 2, 0, 2, 1;
  const MeshCheck c = check_mesh(pillow);
  EXPECT_FALSE(c.sound());
  EXPECT_TRUE(c.zero_volume || c.self_intersections > 0) << c.problems();
  // A box flattened to zero height: its side faces have no area.
  const auto flat = testing::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 0));
  const MeshCheck f = check_mesh(flat);
  EXPECT_EQ(f.degenerate_faces, 8u);
  EXPECT_TRUE(contains(message_of(flat, "flat.stl, body 1"), "8 degenerate faces"));
}

TEST(CheckMesh, NonManifoldEdgeAndVertex) {
  // Two cubes sharing one edge: that edge has four faces.
  const TriangleMesh a = testing::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const TriangleMesh b = testing::box_mesh(Vec3(1, 1, 0), Vec3(2, 2, 1));
  const TriangleMesh both[] = {a, b};
  const auto edge = weld_vertices(merge_meshes(both));
  EXPECT_EQ(check_mesh(edge).non_manifold_edges, 1u);
  // Two cubes sharing one corner only.
  const TriangleMesh c = testing::box_mesh(Vec3(1, 1, 1), Vec3(2, 2, 2));
  const TriangleMesh corner[] = {a, c};
  const auto vertex = weld_vertices(merge_meshes(corner));
  const MeshCheck r = check_mesh(vertex);
  EXPECT_EQ(r.non_manifold_vertices, 1u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(split_bodies(vertex).size(), 1u);
}

TEST(RepairMesh, FlipsOutwardAndFixesOrientationAndSaysSo) {
  auto box = testing::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  box.faces.col(1).swap(box.faces.col(2));      // inside out
  std::swap(box.faces(3, 1), box.faces(3, 2));  // and one face the other way
  RepairReport report;
  const TriangleMesh fixed = repair_mesh(box, "box.stl, body 1", report);
  EXPECT_TRUE(check_mesh(fixed).sound()) << check_mesh(fixed).problems();
  EXPECT_EQ(report.faces_reoriented, 1u);
  EXPECT_TRUE(report.turned_outward);
  EXPECT_TRUE(report.changed());
  EXPECT_TRUE(contains(report.summary(), "flipped inconsistently oriented faces: 1"))
      << report.summary();
  EXPECT_NEAR(mesh_volume(fixed), 1.0, 1e-12);
}

TEST(RepairMesh, StitchesUnweldedBordersAndDropsDegenerateFaces) {
  auto box = testing::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  // A repeated-corner face and an unwelded copy of vertex 0 used by one face.
  box.vertices.conservativeResize(9, 3);
  box.vertices.row(8) = box.vertices.row(0);
  box.faces(0, 0) = 8;
  box.faces.conservativeResize(13, 3);
  box.faces.row(12) << 1, 1, 2;
  RepairReport report;
  const TriangleMesh fixed = repair_mesh(box, "b", report);
  const MeshCheck c = check_mesh(fixed);
  EXPECT_TRUE(c.sound()) << c.problems() << " / " << report.summary();
  EXPECT_EQ(fixed.faces.rows(), 12);
  EXPECT_TRUE(report.changed());
  const auto sound = testing::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  RepairReport none;
  repair_mesh(sound, "s", none);
  EXPECT_FALSE(none.changed());
  EXPECT_EQ(none.summary(), "nothing to repair");
}

}  // namespace
}  // namespace condor
