#include "designs/outputs/cells_vtu.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "core/analytic_region.h"
#include "core/error.h"
#include "core/tension.h"
#include "geometry/atomic_file.h"

namespace condor {
namespace {

struct Fixture {
  Model model;
  State state;
  Fixture() {
    BoxRegion box(Aabb{Vec3(0, 0, 0), Vec3(500, 400, 300)});
    ModelParams p;
    p.lattice.delta = 0.4;
    model = make_model(box, p);
    state = cast_state(model.lattice, 3);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g(0.0, 7.0);
    for (Eigen::Index c = 0; c < state.positions.rows(); ++c)
      for (int a = 0; a < 3; ++a) state.positions(c, a) += g(rng);
    state.positions(0, 0) = -1e4;  // one cell far outside the working area
  }
  std::string text(const CellsVtuFormat& format = {}) const {
    return cells_vtu_text(model, state, cell_tension(model.lattice, state),
                          spring_tension(model.lattice, state), {}, format);
  }
};

TEST(CellsVtu, RoundTripsPositionsAndOrientationsBitExactly) {
  const Fixture f;
  const std::string text = f.text();
  EXPECT_NE(text.find("NumberOfPoints=\"" + std::to_string(f.model.lattice.cells()) + "\""),
            std::string::npos);
  EXPECT_NE(text.find("NumberOfCells=\"" + std::to_string(f.model.lattice.springs()) + "\""),
            std::string::npos);
  for (const char* name :
       {"orientation", "reference_position", "displacement", "tension", "fixed", "outside",
        "stiffness", "rest_length", "delta", "spring_tension", "connectivity", "offsets", "types",
        "length_unit", "um_per_length_unit", "tension_unit"}) {
    EXPECT_NE(text.find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
  }
  const CellsVtuState back = parse_cells_vtu(text, "cells.vtu");
  EXPECT_NE(text.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_EQ(back.positions, f.state.positions);  // exact: zlib is lossless, Float64 in base64
  EXPECT_EQ(back.orientations, f.state.orientations);
  EXPECT_EQ(back.reference_positions, f.model.lattice.reference_positions);
  const State resumed = resume_state_from_vtu(f.model, back, "cells.vtu");
  EXPECT_EQ(resumed.positions, f.state.positions);
  EXPECT_TRUE(resumed.orientations.isApprox(f.state.orientations, 1e-15));
}

TEST(CellsVtu, TheFileIsTheTextStreamed) {
  const Fixture f;
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "condor-cells-vtu-streamed.vtu";
  write_cells_vtu(file, f.model, f.state, cell_tension(f.model.lattice, f.state),
                  spring_tension(f.model.lattice, f.state), {});
  const std::string written = read_file(file);
  std::filesystem::remove(file);
  EXPECT_EQ(written, f.text());
  EXPECT_EQ(parse_cells_vtu(written, "cells.vtu").positions, f.state.positions);
}

TEST(CellsVtu, PolarisationsAreWrittenAndResumedWithTheOption) {
  Fixture f;
  f.model.polarisation = {true, 0.1, 0.6};
  EXPECT_EQ(f.text().find("Name=\"polarisation\""), std::string::npos);  // a state without p
  f.state.polarisations = Eigen::VectorXd::LinSpaced(f.state.positions.rows(), 0.0, 1.0);
  const std::string text = cells_vtu_text(f.model, f.state, cell_tension(f.model, f.state),
                                          spring_tension(f.model, f.state), {}, {});
  EXPECT_NE(text.find("Name=\"polarisation\""), std::string::npos);
  const CellsVtuState back = parse_cells_vtu(text, "cells.vtu");
  EXPECT_EQ(back.polarisations, f.state.polarisations);
  EXPECT_EQ(resume_state_from_vtu(f.model, back, "cells.vtu").polarisations, f.state.polarisations);
  // A file without them resumes with polarised cells; a model without the option ignores them.
  CellsVtuState bare = back;
  bare.polarisations.resize(0);
  EXPECT_EQ(resume_state_from_vtu(f.model, bare, "cells.vtu").polarisations,
            Eigen::VectorXd::Ones(f.state.positions.rows()));
  Model off = f.model;
  off.polarisation.enabled = false;
  EXPECT_EQ(resume_state_from_vtu(off, back, "cells.vtu").polarisations.size(), 0);
}

TEST(CellsVtu, CompressionMakesTheFileSmallerAndReadsBackTheSame) {
  const Fixture f;
  const std::string raw = f.text({.length_unit = "um", .um_per_unit = 1.0, .compress = false});
  const std::string zipped = f.text();
  EXPECT_EQ(raw.find("compressor"), std::string::npos);
  // Connectivity, offsets, types and the per-kind spring constants repeat: they compress well.
  EXPECT_LT(zipped.size(), raw.size() * 3 / 4) << raw.size() << " -> " << zipped.size();
  const CellsVtuState a = parse_cells_vtu(raw, "raw.vtu"), b = parse_cells_vtu(zipped, "z.vtu");
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.orientations, b.orientations);
  EXPECT_EQ(a.reference_positions, b.reference_positions);
}

TEST(CellsVtu, LengthsInTheDesignUnitReadBackInMicrometres) {
  const Fixture f;
  const std::string text = f.text({.length_unit = "mm", .um_per_unit = 1000.0});
  EXPECT_NE(text.find("points = cells (mm)"), std::string::npos);
  const CellsVtuState back = parse_cells_vtu(text, "mm.vtu");
  EXPECT_EQ(back.length_unit, "mm");
  EXPECT_EQ(back.um_per_unit, 1000.0);
  // x / 1000 * 1000 is x to one rounding of each operation.
  const double scale = f.state.positions.cwiseAbs().maxCoeff();
  EXPECT_LE((back.positions - f.state.positions).cwiseAbs().maxCoeff(), 4e-16 * scale);
  EXPECT_LE((back.reference_positions - f.model.lattice.reference_positions).cwiseAbs().maxCoeff(),
            4e-16 * scale);
  EXPECT_EQ(back.orientations, f.state.orientations);  // unit vectors are not scaled
  const State resumed = resume_state_from_vtu(f.model, back, "mm.vtu");
  EXPECT_EQ(resumed.positions, back.positions);
}

TEST(CellsVtu, FieldDataCarriesTextsAndNumbers) {
  const Fixture f;
  const std::string text =
      cells_vtu_text(f.model, f.state, cell_tension(f.model.lattice, f.state),
                     spring_tension(f.model.lattice, f.state),
                     {VtuField::of_text("design", "pillar"), VtuField::of_number("run_delta", 0.8),
                      VtuField::of_count("run_seed", 18446744073709551615ull)},
                     {.length_unit = "mm", .um_per_unit = 1000.0, .compress = false});
  const std::size_t a = text.find("<FieldData>"), b = text.find("</FieldData>");
  ASSERT_NE(a, std::string::npos);
  const std::string fd = text.substr(a, b - a);
  EXPECT_NE(fd.find("type=\"UInt8\" Name=\"design\" NumberOfTuples=\"6\""), std::string::npos);
  EXPECT_NE(fd.find("type=\"Float64\" Name=\"run_delta\" NumberOfTuples=\"1\""), std::string::npos);
  EXPECT_NE(fd.find("type=\"UInt64\" Name=\"run_seed\" NumberOfTuples=\"1\""), std::string::npos);
  // The largest seed survives: 8 bytes 0xFF after the byte count 8 ("CAAAAAAAAAD//////////w==").
  EXPECT_NE(fd.find("CAAAAAAAAAD//////////w=="), std::string::npos);
}

// Files written before cells.vtu stated units and compressed its arrays (raw base64, µm), and
// the same file as ASCII (as a tool re-saving it may write), must still resume. The model is the
// one they were written for: a 300 x 250 x 200 µm box at the default l0 = 100 µm.
TEST(CellsVtu, OlderFilesInMicrometresStillResume) {
  const char* src = std::getenv("CONDOR_SOURCE_DIR");
  if (!src) GTEST_SKIP() << "CONDOR_SOURCE_DIR not set (ctest sets it)";
  BoxRegion box(Aabb{Vec3(0, 0, 0), Vec3(300, 250, 200)});
  ModelParams p;
  p.lattice.delta = 0.4;
  const Model model = make_model(box, p);
  const State cast = cast_state(model.lattice, 3);
  // The positions they hold: cast state plus a fixed offset pattern (in [-1.25, 1.25] µm).
  Points expected = cast.positions;
  for (Eigen::Index c = 0; c < expected.rows(); ++c)
    for (int a = 0; a < 3; ++a) expected(c, a) += 0.25 * double((c * 7 + a * 3) % 11) - 1.25;
  const std::filesystem::path dir =
      std::filesystem::path(src) / "tests/designs/reference/cells_vtu";
  for (const char* name : {"old-binary-um.vtu", "old-ascii-um.vtu"}) {
    SCOPED_TRACE(name);
    const CellsVtuState st = read_cells_vtu(dir / name);
    EXPECT_EQ(st.length_unit, "um");
    EXPECT_EQ(st.um_per_unit, 1.0);
    const State s = resume_state_from_vtu(model, st, name);
    // The binary file holds the doubles exactly; the ASCII one as Python's repr, which reads back
    // to the same double.
    EXPECT_EQ(s.positions, expected);
    EXPECT_TRUE(s.orientations.isApprox(cast.orientations, 1e-15));
  }
}

TEST(CellsVtu, ReadsAsciiArraysAndUInt32Headers) {
  const std::string text = R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
<UnstructuredGrid><Piece NumberOfPoints="2" NumberOfCells="0">
<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">1 2 3 4.5 5 -6e2</DataArray></Points>
<PointData>
<DataArray type="Float32" Name="orientation" NumberOfComponents="3" format="ascii">1 0 0 0 1 0</DataArray>
<DataArray type="Float64" Name="reference_position" NumberOfComponents="3" format="binary">MAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA==</DataArray>
</PointData></Piece></UnstructuredGrid></VTKFile>)";
  // The base64 block: UInt32 header 48, then six zero doubles.
  const CellsVtuState st = parse_cells_vtu(text, "x.vtu");
  EXPECT_DOUBLE_EQ(st.positions(1, 2), -600.0);
  EXPECT_DOUBLE_EQ(st.orientations(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(st.reference_positions.cwiseAbs().maxCoeff(), 0.0);
}

TEST(CellsVtu, BadFilesAreNamedErrors) {
  const Fixture f;
  const std::string good = f.text();
  auto message = [](const std::string& text) {
    try {
      parse_cells_vtu(text, "run/cells.vtu");
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("hello").find("run/cells.vtu: not a VTK XML file"), std::string::npos);
  const std::size_t at = good.find("Name=\"orientation\"");
  const std::string no_orientation = good.substr(0, at) + "Name=\"o\"" + good.substr(at + 18);
  EXPECT_NE(message(no_orientation).find("'orientation'"), std::string::npos);
  std::string truncated = good.substr(0, good.size() / 3);
  EXPECT_FALSE(message(truncated).empty());
  const std::size_t np = good.find("NumberOfPoints=\"") + 16;
  const std::string bad_count = good.substr(0, np) + "x" + good.substr(np + 1);
  EXPECT_NE(message(bad_count).find("NumberOfPoints"), std::string::npos);

  // A state of another lattice is refused by resume.
  BoxRegion other(Aabb{Vec3(0, 0, 0), Vec3(400, 400, 300)});
  const Model m2 = make_model(other, ModelParams{});
  EXPECT_THROW(resume_state_from_vtu(m2, parse_cells_vtu(good, "c.vtu"), "c.vtu"), InvalidInput);
}

}  // namespace
}  // namespace condor
