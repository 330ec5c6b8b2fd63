// Issue 5 performance target: load + check + voxelize a ~1M-triangle mesh into the masks of a
// ~1M-cell lattice in under 30 s. The mesh (a UV sphere holding 1M FCC sites at l0 = 100 µm) is
// generated and written as a binary STL once; each iteration does the whole front end.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "core/model.h"
#include "geometry/check_mesh.h"
#include "geometry/load_mesh.h"
#include "geometry/mold_region.h"

#include "tests/geometry/test_meshes.h"

namespace {

void BM_LoadCheckVoxelize(benchmark::State& state) {
  using namespace condor;
  const int rings = int(state.range(0));
  const double l0 = 100.0;
  const double cells = 1.0e6;
  // (4/3) pi r^3 = cells * l0^3 / sqrt(2)
  const double radius =
      std::cbrt(3.0 * cells * l0 * l0 * l0 / std::sqrt(2.0) / (4 * std::numbers::pi));
  testing::TempDir dir;
  const auto file = dir / "sphere.stl";
  const TriangleMesh sphere = testing::sphere_mesh(Vec3(0, 0, 0), radius, rings);
  testing::write_binary_stl(file, sphere);
  std::size_t lattice_cells = 0, exact = 0;
  for (auto _ : state) {
    auto bodies = load_mesh_bodies(file, 1.0);
    for (std::size_t b = 0; b < bodies.size(); ++b)
      require_sound_mesh(bodies[b], "sphere.stl, body " + std::to_string(b + 1));
    MoldSpec spec;
    spec.cavity = std::move(bodies);
    spec.cavity_label = "sphere.stl";
    spec.voxel = l0 / 4;
    spec.l0 = l0;
    spec.check_meshes = false;  // done above
    const auto region = make_mold_region(spec);
    ModelParams params;
    params.lattice.l0 = l0;
    const Model model = make_model(*region, params);
    lattice_cells = model.lattice.cells();
    exact = region->exact_queries();
    benchmark::DoNotOptimize(model.working_area.inside_volume());
  }
  state.counters["triangles"] = double(sphere.faces.rows());
  state.counters["cells"] = double(lattice_cells);
  state.counters["exact_queries"] = double(exact);
}
BENCHMARK(BM_LoadCheckVoxelize)->Arg(500)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
