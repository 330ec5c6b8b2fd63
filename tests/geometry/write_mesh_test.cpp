#include "geometry/write_mesh.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "geometry/check_mesh.h"
#include "geometry/load_mesh.h"

#include "tests/geometry/test_meshes.h"

namespace condor {
namespace {

TEST(WriteMesh, RoundTripsThroughEveryFormatInTheDesignUnits) {
  testing::TempDir dir;
  const auto sphere = testing::sphere_mesh(Vec3(1000, 2000, 500), 750.0, 16);
  const double volume = mesh_volume(sphere);
  for (const char* format : {"stl", "obj", "ply"}) {
    const auto file = dir / (std::string("tissue.") + format);
    write_mesh(sphere, file, format, 1000.0);  // mm
    const auto back = load_mesh_bodies(file, 1000.0);
    ASSERT_EQ(back.size(), 1u) << format;
    EXPECT_EQ(back[0].faces.rows(), sphere.faces.rows()) << format;
    EXPECT_EQ(back[0].vertices.rows(), sphere.vertices.rows()) << format;
    EXPECT_TRUE(check_mesh(back[0]).sound()) << format << ": " << check_mesh(back[0]).problems();
    // Float storage: 1e-6 relative.
    EXPECT_NEAR(mesh_volume(back[0]), volume, 1e-5 * volume) << format;
    // Written in mm: the file coordinates are the µm values / 1000.
    const auto raw = load_mesh_bodies(file, 1.0);
    EXPECT_NEAR(mesh_bounds(raw[0]).hi.x(), 1.75, 1e-5) << format;
  }
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 3u);  // no temporaries, no .mtl
}

TEST(WriteMesh, RefusesUnknownFormatsAndUnits) {
  testing::TempDir dir;
  const auto box = testing::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_THROW(write_mesh(box, dir / "x.vtk", "vtk", 1.0), InvalidInput);
  EXPECT_THROW(write_mesh(box, dir / "x.stl", "stl", 0.0), InvalidInput);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.stl"));
}

}  // namespace
}  // namespace condor
