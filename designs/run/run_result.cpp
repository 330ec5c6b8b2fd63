#include "designs/run/run_result.h"

#include <Eigen/Geometry>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/contraction.h"
#include "core/deformation.h"
#include "core/error.h"
#include "core/excluded_volume.h"
#include "core/format_number.h"
#include "core/tension.h"
#include "designs/format/design_region.h"
#include "designs/outputs/cells_vtu.h"
#include "designs/run/provenance.h"
#include "designs/run/run_figures.h"
#include "designs/run/run_key.h"
#include "designs/run/run_report.h"
#include "designs/run/scores.h"
#include "geometry/atomic_file.h"
#include "geometry/tissue_mesh.h"
#include "geometry/units.h"
#include "geometry/write_mesh.h"

namespace condor {
namespace {

using Clock = std::chrono::steady_clock;

// In-plane direction across the target axis, for the width at the centre.
Vec3 width_axis_of(const Vec3& axis) {
  Vec3 w = Vec3::UnitZ().cross(axis);
  if (!(w.norm() > 1e-9)) w = Vec3::UnitY();
  return w.normalized();
}

RunResult solve(const Design& design, std::shared_ptr<const Region> region,
                const RunRequest& request, Progress& progress, CheckpointSink* checkpoint,
                Clock::time_point t0) {
  RunResult r;
  r.design = design;
  r.region = std::move(region);

  progress.report({.stage = "lattice"});
  r.model = design_model(design, *r.region);
  const Model& model = r.model;

  // Start: the cast state, a cells.vtu, or a checkpoint.
  State start;
  std::string resume_bytes;
  const std::string* resume_ptr = nullptr;
  if (!request.resume.empty()) {
    if (request.resume.extension() == ".vtu") {
      start = resume_state_from_vtu(model, read_cells_vtu(request.resume), request.resume.string());
    } else {
      start = cast_state(model.lattice, design.seed);
      resume_bytes = read_file(request.resume);
      resume_ptr = &resume_bytes;
    }
  } else {
    start = cast_state(model.lattice, design.seed);
  }

  GroundStateOptions options;
  options.preset = design.preset;
  options.seed = design.seed;
  options.threads = request.threads;
  options.checkpoint_interval_seconds = request.checkpoint_interval_seconds;
  GroundStateResult result;
  try {
    result = find_ground_state(model, start, options, progress, checkpoint, resume_ptr);
  } catch (const InvalidInput& e) {
    if (resume_ptr) throw InvalidInput(request.resume.string() + ": " + e.what());
    throw;
  }

  progress.report({.stage = "outputs"});
  r.state = std::move(result.state);
  const State& st = r.state;
  r.energy = energy_parts(model, st);
  r.spring_tension = spring_tension(model, st);
  r.cell_tension = cell_tension(model, st);

  RunSummary& s = r.summary;
  s.design = design.name;
  s.out_dir = output_folder(design, request);
  s.cells = model.lattice.cells();
  s.springs = model.lattice.springs();
  for (auto f : model.lattice.fixed) s.fixed_cells += f;
  s.l0 = design.l0_um;
  s.delta = design.delta;
  s.energy = r.energy.total();
  s.elastic_energy = r.energy.elastic;
  s.penalty = model.penalty;
  s.cells_outside = r.energy.cells_outside;
  s.seed = design.seed;
  s.trial_moves = result.trial_moves;
  s.preset = result.preset.empty() ? design.preset : result.preset;
  s.contraction["radial"] = radial_contraction(model.lattice, st.positions);
  s.contraction["width_center"] =
      width_contraction(model.lattice, st.positions, design.axis, width_axis_of(design.axis));
  s.scores = score_design(design, model, st);
  {
    const std::vector<double> v =
        tetrahedron_volume_ratios(model.lattice, lattice_tetrahedra(model.lattice), st.positions);
    s.polarisation.enabled = model.polarisation.enabled;
    if (model.polarisation.enabled) {
      s.polarisation.threshold = model.polarisation.threshold;
      s.polarisation.gamma = model.polarisation.gamma;
      const Eigen::VectorXd& p = st.polarisations;
      s.polarisation.mean = p.size() > 0 ? p.mean() : 1.0;
      s.polarisation.polarised_fraction =
          p.size() > 0 ? double((p.array() > 0.5).count()) / double(p.size()) : 1.0;
    }
    s.volume.excluded_volume = model.excluded_volume.enabled();
    s.volume.excluded_volume_energy = r.energy.excluded_volume;
    s.volume.min_tetrahedron_volume_ratio = v.empty() ? 1.0 : *std::min_element(v.begin(), v.end());
    s.volume.inverted_tetrahedra =
        std::size_t(std::count_if(v.begin(), v.end(), [](double x) { return x <= 0.0; }));
  }
  s.runtime_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace

Model design_model(const Design& design, const Region& region) {
  return make_model(region, model_params_for(design));
}

Design design_with_overrides(Design d, const RunRequest& r) {
  return resolve_design(std::move(d), r);
}

RunResult solve_design(const Design& design, const RunRequest& request, Progress& progress,
                       CheckpointSink* checkpoint) {
  const auto t0 = Clock::now();
  const Design d = design_with_overrides(design, request);
  progress.report({.stage = "voxelize"});
  MoldNotes notes;
  std::shared_ptr<const Region> region = make_design_region(d, d.l0_um, &notes);
  RunResult r = solve(d, std::move(region), request, progress, checkpoint, t0);
  r.mold_notes = std::move(notes);
  return r;
}

RunResult solve_design_in_region(const Design& design, std::shared_ptr<const Region> region,
                                 const RunRequest& request, Progress& progress,
                                 CheckpointSink* checkpoint) {
  CONDOR_CHECK(region != nullptr);
  return solve(design, std::move(region), request, progress, checkpoint, Clock::now());
}

std::vector<std::uint8_t> outside_flags(const RunResult& r) {
  const std::size_t nc = r.model.lattice.cells();
  std::vector<std::uint8_t> outside(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    outside[c] =
        r.model.working_area.inside(r.state.positions.row(Eigen::Index(c)).transpose()) ? 0 : 1;
  }
  return outside;
}

namespace {

// cells.vtu's FieldData: what the run was (design, Delta, seed, l0) and, once run_design has
// set it, the provenance known when the file is written (timings are in summary.json).
std::vector<VtuField> vtu_fields(const RunResult& r) {
  std::vector<VtuField> f = {
      VtuField::of_text("design", r.design.name), VtuField::of_number("run_delta", r.design.delta),
      VtuField::of_count("run_seed", r.design.seed), VtuField::of_number("l0_um", r.design.l0_um)};
  const Provenance& p = r.summary.provenance;
  if (p.content_key.empty()) return f;
  for (auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
           {"condor_version", p.condor_version},
           {"git_commit", p.git_commit},
           {"solver_fingerprint", p.solver_fingerprint},
           {"content_key", p.content_key},
           {"command_line", p.command_line},
           {"start_time_utc", p.start_time_utc},
           {"host", p.host},
           {"instruction_set", p.instruction_set}})
    f.push_back(VtuField::of_text(name, value));
  f.push_back(VtuField::of_count("threads", std::uint64_t(std::max(0, p.threads))));
  return f;
}

}  // namespace

CellsVtuFormat cells_vtu_format(const Design& design, bool in_um) {
  CellsVtuFormat f;
  if (!in_um) {
    f.length_unit = canonical_unit(design.units);
    f.um_per_unit = design.um_per_unit;
  }
  return f;
}

std::string cells_vtu_of(const RunResult& r, bool in_um) {
  return cells_vtu_text(r.model, r.state, r.cell_tension, r.spring_tension, vtu_fields(r),
                        cells_vtu_format(r.design, in_um));
}

namespace {

// cells.vtu, written as it is made under a temporary name (StagedFile): for a million cells the
// file is hundreds of MB, which a string would hold through the figures and the tissue mesh.
StagedFile staged_cells_vtu(const RunResult& r, const std::filesystem::path& file, bool in_um) {
  return StagedFile(file, [&](std::ostream& out) {
    write_cells_vtu_to(out, r.model, r.state, r.cell_tension, r.spring_tension, vtu_fields(r),
                       cells_vtu_format(r.design, in_um));
  });
}

}  // namespace

namespace {

RunFigureInput figure_input(const RunResult& r) {
  return {.design = r.design,
          .model = r.model,
          .region = *r.region,
          .state = r.state,
          .cell_tension = r.cell_tension,
          .scores = r.summary.scores};
}

}  // namespace

std::vector<FigureFile> figure_files_of(const RunResult& r) {
  return run_figure_files(figure_input(r));
}

std::string orientation_png_of(const RunResult& r) {
  return render_figure(orientation_figure(figure_input(r)), FigureFormat::kPng);
}

std::string tension_png_of(const RunResult& r) {
  return render_figure(tension_figure(figure_input(r)), FigureFormat::kPng);
}

namespace {

// The tissue surface and its summary; `done` gets the line that reports its cost. Reports no
// progress, so that it can run beside the figures.
TriangleMesh make_tissue_mesh(RunResult& r, std::string& done) {
  const auto t_mesh = Clock::now();
  TissueSurfaceReport report;
  // The surface's level is chosen so that it encloses the cells' volume.
  const double cells_volume = cell_volumes(r.model.lattice, r.state.positions).sum();
  TissueSurfaceOptions options;
  options.target_volume = cells_volume;
  TriangleMesh tissue = tissue_surface(r.model.lattice.reference_positions, r.state.positions,
                                       r.model.lattice.l0, options, &report);
  RunSummary::TissueMesh& m = r.summary.tissue_mesh;
  m.written = true;
  m.bodies = report.bodies;
  m.triangles = std::size_t(tissue.faces.rows());
  m.crossing_face_pairs = report.remaining_pairs;
  constexpr double kMm3PerUm3 = 1e-9;
  m.volume_mm3 = kMm3PerUm3 * enclosed_volume(tissue);
  m.cells_volume_mm3 = kMm3PerUm3 * cells_volume;
  // The export's cost on its own line: it was minutes for large molds once.
  const TissueSurfaceReport::Seconds& ts = report.seconds;
  char line[256];
  std::snprintf(line, sizeof line,
                "tissue mesh: %lld triangles in %.2f s (density %.2f, mesh %.2f, bodies %.2f, "
                "untangle %.2f s; level %.3f, %d meshes)",
                static_cast<long long>(tissue.faces.rows()),
                std::chrono::duration<double>(Clock::now() - t_mesh).count(), ts.density, ts.mesh,
                ts.bodies, ts.untangle, report.level, report.surfaces);
  done = line;
  return tissue;
}

// The done line is a message, not a stage of its own.
void report_tissue_mesh_done(RunResult& r, Progress& progress, const std::string& done) {
  (r.stage_timer ? r.stage_timer->inner() : progress).report({.stage = done});
}

}  // namespace

TriangleMesh tissue_mesh_of(RunResult& r, Progress& progress) {
  progress.report({.stage = "tissue mesh"});
  std::string done;
  TriangleMesh tissue = make_tissue_mesh(r, done);
  report_tissue_mesh_done(r, progress, done);
  return tissue;
}

RunSummary write_run_outputs(RunResult& r, const RunRequest& request, Clock::time_point started,
                             Progress& progress) {
  const std::filesystem::path out = output_folder(r.design, request);
  r.summary.out_dir = out;
  // cells.vtu is made beside the figures and the tissue mesh (all three only read the state; the
  // mesh writes summary.tissue_mesh, which neither of the others reads), and renamed to its name
  // with the other files once all are made.
  StagedFile vtu;
  const auto stage_vtu = [&] { vtu = staged_cells_vtu(r, out / "cells.vtu", request.vtu_um); };
  std::vector<FigureFile> figures;
  TriangleMesh tissue;
  if (request.write_images && request.write_mesh) {
    // The "tissue mesh" stage is the wait for the mesh once the figures are done; its done line
    // gives its own time.
    progress.report({.stage = "figures"});
    std::string done;
    tbb::parallel_invoke([&] { tissue = make_tissue_mesh(r, done); },
                         [&] {
                           figures = figure_files_of(r);
                           progress.report({.stage = "tissue mesh"});
                         },
                         stage_vtu);
    report_tissue_mesh_done(r, progress, done);
  } else if (request.write_images) {
    progress.report({.stage = "figures"});
    tbb::parallel_invoke([&] { figures = figure_files_of(r); }, stage_vtu);
  } else if (request.write_mesh) {
    tbb::parallel_invoke([&] { tissue = tissue_mesh_of(r, progress); }, stage_vtu);
  } else {
    stage_vtu();
  }

  // summary.json last, so that its presence says the run completed.
  progress.report({.stage = "write files"});
  vtu.commit();
  if (request.write_mesh) {
    write_mesh(tissue, out / ("tissue." + request.mesh_format), request.mesh_format,
               r.design.um_per_unit);
  }
  for (const FigureFile& f : figures) write_file_atomically(out / f.name, f.bytes);
  r.summary.runtime_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  r.summary.provenance.wall_seconds = r.summary.runtime_seconds;
  if (r.cpu_start >= 0.0) r.summary.provenance.cpu_seconds = process_cpu_seconds() - r.cpu_start;
  if (r.stage_timer) r.summary.provenance.stages = r.stage_timer->finish();
  std::vector<std::string> files = {"summary.json", "cells.vtu"};
  if (request.write_mesh) files.push_back("tissue." + request.mesh_format);
  for (const FigureFile& f : figures) files.push_back(f.name);
  write_file_atomically(out / "report.html", run_report_html(r.summary, r.design, files));
  write_file_atomically(out / "summary.json", summary_json_text(r.summary));
  return r.summary;
}

}  // namespace condor
