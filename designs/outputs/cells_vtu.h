#pragma once
// cells.vtu (docs/outputs.md): the predicted tissue as a VTK XML UnstructuredGrid that ParaView and
// meshio open. Points are the cells (final positions), VTK cells are the springs (VTK_LINE).
//   point data: orientation (3, unit), reference_position (3), displacement (3: position minus
//               reference_position, for Warp By Vector), tension (T_bar), fixed (UInt8),
//               outside (UInt8: in the penalty region, as the energy counts it)
//   cell data:  stiffness (k_ij / kappa_NN), rest_length (l0_ij), delta (Delta_ij),
//               spring_tension (T_ij = k_ij (|l_ij| - l_u,ij), kappa_NN µm)
//   field data: length_unit, um_per_length_unit, tension_unit, the run's Delta and seed, and the
//               texts the caller passes (design name, provenance)
// Lengths (points, reference_position, displacement, rest_length) are in the file's length unit
// (CellsVtuFormat: the design's mesh unit for `condor run`, so the cells overlay the mold and the
// tissue mesh); tensions stay in kappa_NN µm. Arrays are Float64 / Int64 / UInt8 / UInt64, inline
// base64 with UInt64 headers, zlib-compressed (vtkZLibDataCompressor) by default: compression is
// lossless, so the doubles are exact and, in µm, E recomputed from the file equals
// summary.json's energy to rounding. The same file is a starting state for `condor run --resume`.

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "core/model.h"
#include "core/types.h"

namespace condor {

/// One entry of the file's FieldData: a text, stored as a UInt8 array of its UTF-8 bytes (meshio
/// and older VTK readers take no String arrays), or one number (Float64, or UInt64 for counts and
/// seeds, which a double would round).
struct VtuField {
  enum class Kind { kText, kFloat64, kUInt64 };
  std::string name;
  Kind kind = Kind::kText;
  std::string text;
  double number = 0.0;
  std::uint64_t count = 0;

  static VtuField of_text(std::string name, std::string text);
  static VtuField of_number(std::string name, double value);
  static VtuField of_count(std::string name, std::uint64_t value);
};

/// How a cells.vtu states its lengths and stores its arrays.
struct CellsVtuFormat {
  std::string length_unit = "um";  ///< the unit's name, written as FieldData length_unit
  double um_per_unit = 1.0;        ///< µm per length unit (> 0): lengths are written divided by it
  bool compress = true;            ///< zlib blocks; false: raw base64 (the older layout)
};

/// Writes the VTU text of a state to `out` as it is made (what cells_vtu_text returns, byte for
/// byte), without holding the whole file: for the large lattices, whose file is hundreds of MB.
void write_cells_vtu_to(std::ostream& out, const Model& model, const State& state,
                        const Eigen::VectorXd& cell_tension, const Eigen::VectorXd& spring_tension,
                        const std::vector<VtuField>& fields, const CellsVtuFormat& format);

/// The VTU text of a state. spring_tension is #springs, cell_tension #cells, both kappa_NN µm;
/// state and model lengths are µm. `fields` go into the grid's FieldData after the unit fields.
std::string cells_vtu_text(const Model& model, const State& state,
                           const Eigen::VectorXd& cell_tension,
                           const Eigen::VectorXd& spring_tension,
                           const std::vector<VtuField>& fields = {},
                           const CellsVtuFormat& format = {});

/// Write cells.vtu atomically. Throws InvalidInput naming the file if it cannot be written.
void write_cells_vtu(const std::filesystem::path& file, const Model& model, const State& state,
                     const Eigen::VectorXd& cell_tension, const Eigen::VectorXd& spring_tension,
                     const CellsVtuFormat& format = {});

/// What --resume needs back from a cells.vtu.
struct CellsVtuState {
  Points positions;                ///< #cells by 3, µm
  Points orientations;             ///< #cells by 3, unit
  Points reference_positions;      ///< #cells by 3, µm
  Eigen::VectorXd polarisations;   ///< #cells, the "polarisation" array; empty when absent
  std::string length_unit = "um";  ///< the file's FieldData length_unit ("um" when absent)
  double um_per_unit = 1.0;        ///< the factor the file's lengths were scaled back by
};

/// Read the points, orientation and reference_position of a cells.vtu, in µm: inline "binary"
/// base64 with UInt32 or UInt64 headers, raw or zlib-compressed, or "ascii" arrays (not appended
/// data). Lengths are scaled by the FieldData um_per_length_unit; a file without it (written
/// before condor stated units, or saved by ParaView without field data) is in µm.
/// Throws InvalidInput naming the file and what is wrong or missing.
CellsVtuState parse_cells_vtu(std::string_view text, const std::string& file_label);
CellsVtuState read_cells_vtu(const std::filesystem::path& file);

/// The start state for resuming `model` from a cells.vtu: its positions and orientations, after
/// checking that it holds this model's lattice (same number of cells and reference positions
/// within 1e-6 l0). Orientations are renormalised. Throws InvalidInput naming the file otherwise.
State resume_state_from_vtu(const Model& model, const CellsVtuState& vtu,
                            const std::string& file_label);

}  // namespace condor
