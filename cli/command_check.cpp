// condor check MESH [--units U] [--repair [--repaired-out FILE]]: load a mesh, report every body's
// CGAL checks (a summary when there are many), optionally repair it and write the repaired mesh.
// Exit 2 while a body is unsound.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/error.h"
#include "geometry/check_mesh.h"
#include "geometry/load_mesh.h"
#include "geometry/repair_mesh.h"
#include "geometry/units.h"
#include "geometry/write_mesh.h"

namespace condor::cli {
namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  if (!e.empty() && e[0] == '.') e.erase(0, 1);
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// Up to this many bodies get a line each; more get a summary and their first few problems (a
// broken export can hold thousands of shells).
constexpr std::size_t kBodiesListed = 20, kProblemsListed = 5;

}  // namespace

int run_check(const CheckOptions& o) {
  const double scale = micrometres_per_unit(o.units);
  const std::string unit = canonical_unit(o.units);
  std::vector<TriangleMesh> bodies = load_mesh_bodies(o.mesh, scale);
  std::printf("%s: %zu bod%s (units %s)\n", o.mesh.c_str(), bodies.size(),
              bodies.size() == 1 ? "y" : "ies", unit.c_str());
  const bool listed = bodies.size() <= kBodiesListed;
  std::string first_problem;
  std::size_t sound = 0, closed = 0, manifold = 0, unsound = 0, faces = 0;
  double volume = 0.0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const std::string label = o.mesh + ", body " + std::to_string(b + 1);
    if (o.repair) {
      RepairReport report;
      bodies[b] = repair_mesh(bodies[b], label, report);
      if (listed) std::printf("%s: repair: %s\n", label.c_str(), report.summary().c_str());
    }
    const MeshCheck c = check_mesh(bodies[b]);
    const double body_volume = c.volume / (scale * scale * scale);
    if (listed)
      std::printf("%s: %zu vertices, %zu faces, volume %.6g %s^3: %s\n", label.c_str(), c.vertices,
                  c.faces, body_volume, unit.c_str(), c.sound() ? "sound" : c.problems().c_str());
    faces += c.faces;
    volume += body_volume;
    sound += std::size_t(c.sound());
    closed += std::size_t(c.closed);
    manifold += std::size_t(c.non_manifold_edges == 0 && c.non_manifold_vertices == 0);
    if (!c.sound()) {
      if (!listed && unsound < kProblemsListed)
        std::printf("%s: %zu faces: %s\n", label.c_str(), c.faces, c.problems().c_str());
      ++unsound;
      if (first_problem.empty()) first_problem = label + ": " + c.problems();
    }
  }
  if (!listed) {
    if (unsound > kProblemsListed)
      std::printf("... and %zu more unsound bodies\n", unsound - kProblemsListed);
    std::printf(
        "%s: %zu bodies: %zu sound, %zu closed, %zu manifold; %zu faces, volume %.6g %s^3\n",
        o.mesh.c_str(), bodies.size(), sound, closed, manifold, faces, volume, unit.c_str());
  }
  if (!first_problem.empty() && !listed)
    first_problem = std::to_string(unsound) + " of " + std::to_string(bodies.size()) +
                    " bodies unsound; first: " + first_problem;
  if (o.repair) {
    std::filesystem::path out = o.repaired_out;
    if (out.empty()) {
      const std::filesystem::path in(o.mesh);
      out = in.parent_path() / (in.stem().string() + ".repaired" + in.extension().string());
    }
    std::string format = lower_extension(out);
    if (format != "stl" && format != "obj" && format != "ply")
      throw InvalidInput("--repaired-out " + out.string() +
                         ": extension must be .stl, .obj or .ply");
    write_mesh(merge_meshes(bodies), out, format, scale);
    std::printf("wrote %s\n", out.string().c_str());
  }
  std::fflush(stdout);
  if (!first_problem.empty()) throw InvalidInput(first_problem);
  return 0;
}

}  // namespace condor::cli
