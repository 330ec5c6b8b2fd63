#include "designs/format/design_region.h"

#include <cmath>
#include <system_error>

#include "core/error.h"
#include "geometry/load_mesh.h"
#include "geometry/write_mesh.h"

namespace condor {
namespace {

// Turn `m` so that the file's `up` axis points along +z (a proper rotation: orientation kept).
void turn_up(TriangleMesh& m, const std::string& up) {
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
    const double x = m.vertices(v, 0), y = m.vertices(v, 1), z = m.vertices(v, 2);
    Vec3 r(x, y, z);
    if (up == "-z") r = Vec3(x, -y, -z);
    if (up == "+y") r = Vec3(x, -z, y);
    if (up == "-y") r = Vec3(x, z, -y);
    if (up == "+x") r = Vec3(-z, y, x);
    if (up == "-x") r = Vec3(z, y, -x);
    m.vertices.row(v) = r.transpose();
  }
}

// The design's mold body, loaded and turned up, and how it is filled at lattice spacing l0.
std::vector<TriangleMesh> mold_body_of(const Design& design, double l0, MoldFill& fill) {
  std::vector<TriangleMesh> body = load_mesh_bodies(design.mold, design.um_per_unit);
  for (auto& b : body) turn_up(b, design.mold_up);
  fill = design.mold_fill;
  fill.voxel = design.voxel_um > 0.0 ? design.voxel_um : l0 / 4.0;
  fill.label = design.mold.filename().string();
  // Voids smaller than one lattice site hold no cell: not cavities.
  fill.min_cavity_volume = l0 * l0 * l0 / std::sqrt(2.0);
  return body;
}

}  // namespace

std::vector<MoldCavity> design_mold_cavities(const Design& design, double l0) {
  if (design.mold.empty())
    throw InvalidInput(design.file.string() +
                       ": no geometry.mold (a mold body) to list cavities of");
  MoldFill fill;
  const std::vector<TriangleMesh> body = mold_body_of(design, l0, fill);
  return mold_cavities(body, fill);
}

std::vector<std::string> MoldNotes::log_lines(const Design& design) const {
  if (!derived) return {};
  std::vector<std::string> lines;
  for (auto& line : derived->log_lines(design.um_per_unit, design.units))
    lines.push_back(design.mold.filename().string() + ": " + line);
  return lines;
}

MoldSpec design_mold_spec(const Design& design, double l0, MoldNotes* notes) {
  MoldSpec spec;
  spec.voxel = design.voxel_um > 0.0 ? design.voxel_um : l0 / 4.0;
  if (design.parametric) {
    if (design.built_cavity.empty())
      throw InvalidInput(design.file.string() +
                         ": the mold is parametric ([mold]) and has not been built for a "
                         "candidate (load the design with load_any_design)");
    spec.cavity = design.built_cavity;
    spec.cavity_label = design.file.filename().string() + ", [mold] cavity";
    spec.tethers = design.built_tethers;
    spec.tether_labels = design.built_tether_labels;
  } else if (design.mold.empty()) {
    spec.cavity = load_mesh_bodies(design.cavity, design.um_per_unit);
    spec.cavity_label = design.cavity.filename().string();
    if (notes) {
      const std::string w = mold_body_warning(spec.cavity, spec.cavity_label);
      if (!w.empty()) notes->warnings.push_back(w);
    }
  } else {
    const std::string name = design.mold.filename().string();
    if (design.each_cavity)
      throw InvalidInput(design.file.string() +
                         ": geometry.cavity_index = \"all\": each cavity is a candidate of its own "
                         "for condor rank; this command needs one (give its index or "
                         "cavity_point)");
    MoldFill fill;
    const std::vector<TriangleMesh> body = mold_body_of(design, l0, fill);
    DerivedMold derived = cavity_from_mold(body, fill);
    spec.cavity.push_back(derived.cavity);
    spec.cavity_label = name + ", cavity " + std::to_string(derived.chosen);
    for (std::size_t t = 0; t < derived.tethers.size(); ++t) {
      spec.tethers.push_back(derived.tethers[t]);
      spec.tether_labels.push_back(name + ", tether " + std::to_string(t + 1));
    }
    if (notes) notes->derived = std::move(derived);
  }
  for (const auto& file : design.tethers) {
    std::vector<std::string> names;
    auto bodies = load_mesh_bodies(file, design.um_per_unit, &names);
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (!design.mold.empty()) turn_up(bodies[b], design.mold_up);
      spec.tethers.push_back(std::move(bodies[b]));
      spec.tether_labels.push_back(file.filename().string() + ", body " + std::to_string(b + 1) +
                                   (names[b].empty() ? "" : " (" + names[b] + ")"));
    }
  }
  spec.capture_distance = design.capture_distance_um;
  spec.l0 = l0;
  return spec;
}

std::unique_ptr<MoldRegion> make_design_region(const Design& design, double l0, MoldNotes* notes) {
  return make_mold_region(design_mold_spec(design, l0, notes));
}

void write_derived_mold(const DerivedMold& derived, const Design& design,
                        const std::filesystem::path& dir) {
  std::error_code ec;  // a folder that cannot be made is reported by write_mesh, naming the file
  std::filesystem::create_directories(dir, ec);
  write_mesh(derived.cavity, dir / "mold_cavity.stl", "stl", design.um_per_unit);
  if (!derived.tethers.empty())
    write_mesh(merge_meshes(derived.tethers), dir / "mold_tethers.stl", "stl", design.um_per_unit);
}

}  // namespace condor
