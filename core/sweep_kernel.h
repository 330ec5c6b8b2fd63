#pragma once
// The interface between the sweep (core/sweep.cpp) and its lane kernel (core/sweep_kernel.cpp).
//
// The kernel is compiled once per instruction set (AVX-512, AVX2, baseline x86-64), each object
// with its own -march, and the sweep picks one at run time from the CPU. Whole objects rather than
// GCC target clones: in a target_clones function GCC lowers the vector comparisons before it
// knows the clone's instruction set, so every lane comparison becomes eight scalar ones with a
// branch each, even in the AVX-512 clone (measured: docs/annealing.md).
//
// So that nothing compiled for a wider instruction set can be linked in place of the baseline's,
// a kernel object includes only this header, core/lanes.h, core/spring_evaluator.h and
// core/tetrahedron_evaluator.h (whose functions live in an inline namespace named after the
// instruction set) and builtins: no Eigen,
// no libstdc++ templates. Hence the plain arrays below.

#include <cstddef>
#include <cstdint>

namespace condor::sweep_kernel {

using CellIndex = std::int32_t;  // condor::Index (core/types.h)

/// Doubles per packed row: x, y, z, s_x, s_y, s_z, p, 0 (one 64-byte cache line per cell; p the
/// polarisation with that option, else 0 and not read).
inline constexpr int kRowDoubles = 8;
/// Slots per cell of the slot table (core/slot_table.h, kSlotsPadded) and those the kernel reads.
inline constexpr int kSlotStride = 20;
inline constexpr int kSlots = 18;

/// Proposal ranges of one move kind for the scales {r, r/10, r/100} (or r alone), computed by the
/// caller (libm's atan stays out of the kernel objects).
struct ScaledRanges {
  double range[3];
  double cauchy_fraction[3];  ///< (2 / pi) atan(cap / range): the part of (0, 1) inside the cap
  double step_half[3];        ///< min(cap, range / 2): the half-width of the truncated step
};

/// Everything a kernel reads and writes, as flat arrays.
struct Input {
  // The slot table (core/slot_table.h).
  const CellIndex* neighbour;        ///< #cells * kSlotStride
  const std::uint64_t* kind_bits;    ///< #cells
  const double* delta;               ///< #cells * kSlotStride, or null when Delta is uniform
  double half_k[3], rest_length[3];  ///< per slot kind
  /// Per slot kind: sqrt(half_k) and, when Delta is uniform, sqrt(half_k) l0 Delta / 2
  /// (SlotTable::half_l0_delta).
  double root_half_k[3], root_half_k_l0_delta[3];
  double uniform_delta;  ///< Delta when `delta` is null
  /// SlotTable::full_kind_bits and, per slot of that pattern, l0, sqrt(half_k) and
  /// sqrt(half_k) l0 Delta / 2 (the last only when Delta is uniform).
  std::uint64_t full_kind_bits;
  double full_l0[kSlots], full_root_k[kSlots], full_b[kSlots];
  /// The excluded volume (SlotTable::tetrahedron_slots, tetrahedron_bits, tetrahedron_h, _w):
  /// null slots when the model has none.
  const std::uint8_t* tetrahedron_slots;
  const std::uint8_t* tetrahedron_bits;
  double tetrahedron_h, tetrahedron_w;
  /// The polarisation option (SlotTable::polarisation_cost, polarisation_gamma): mu_i per cell,
  /// kappa_NN µm^2, or null when the model has none; p_i is column 6 of the rows.
  const double* polarisation_cost;
  double polarisation_gamma;
  const std::uint8_t* fixed;  ///< #cells: 1 = tethered
  // The working-area mask (core/working_area_mask.h) and its penalty.
  bool mask_everywhere;
  const std::uint64_t* mask_bits;
  double mask_origin[3];
  double mask_inv_voxel;
  std::uint64_t mask_dims[3];
  double mask_extent[3];  ///< double(mask_dims[a])
  double penalty;
  // The sweep's parameters (core/sweep.h, SweepParams).
  double inv_eta;  ///< 1 / eta
  bool cauchy;     ///< Cauchy proposals, else step
  bool three_scales;
  double max_position_step;
  ScaledRanges position, orientation;
  int trials[3];
  std::uint64_t seed, sweep;
  // The state: positions and orientations (#cells by 3, row-major) and their packed rows.
  double* positions;
  double* orientations;
  double* polarisations;  ///< #cells, with the polarisation option (the sweep writes it)
  double* rows;
  std::size_t cells;
};

/// Trials and acceptances by kind: position, orientation, both, and polarisation (with that
/// option: one after each orientation trial).
struct Counts {
  std::uint64_t trials[4];
  std::uint64_t accepted[4];
};

/// One instruction set's kernel.
struct Entry {
  const char* isa;  ///< "avx512", "avx2" or "baseline"
  /// Visit `count` cells of one colour, a vector at a time, with their trials; adds to `counts`.
  void (*visit_cells)(const Input& in, const CellIndex* cells, std::size_t count, Counts& counts);
  /// For each of `count` cells: the energy changes of one orientation, one position and one
  /// both trial, evaluated and not applied, into out[3 i + 0..2]; the cells' streams are
  /// Rng(seed, cell).
  void (*sample)(const Input& in, const CellIndex* cells, std::size_t count, std::uint64_t seed,
                 double* out);
  /// The energy change of moving `cell` to x, s (core/sweep.h, kernel_energy_change).
  double (*energy_change)(const Input& in, CellIndex cell, const double* x, const double* s);
  /// dE/dx and the tangent part of dE/ds of the cells [lo, hi) into grad_x, grad_s (#cells by 3,
  /// row-major), from the packed rows (core/relaxer.h, fast_energy_gradient), and, if
  /// cell_energy is not null, each cell's half of the energy of its springs into cell_energy[c]
  /// and a quarter of that of its tetrahedra, and its polarisation cost mu_i p_i (summed over
  /// all cells: the elastic, excluded-volume and polarisation energy; p is held fixed). Reads only
  /// the slot-table fields and the rows of `in`.
  void (*gradient)(const Input& in, CellIndex lo, CellIndex hi, double* grad_x, double* grad_s,
                   double* cell_energy);
};

#if defined(__x86_64__)
extern const Entry kAvx512;
extern const Entry kAvx2;
#endif
extern const Entry kBaseline;

}  // namespace condor::sweep_kernel
