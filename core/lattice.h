#pragma once
// The FCC lattice of cells cast into the working area, and its spring network (paper, Sec. II A).
//
// Sites are integer triples (i, j, k) with i + j + k even, in units of half the cubic lattice
// constant a = sqrt(2) l0; the site (0, 0, 0) sits at the centre of the region's bounds so that
// symmetric molds get symmetric lattices. Nearest neighbours differ by (±1, ±1, 0) and its
// permutations (12, distance l0), next-nearest by (±2, 0, 0) and permutations (6, distance a).

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/region.h"
#include "core/types.h"

namespace condor {

struct LatticeParams {
  double l0 = 100.0;         ///< nearest-neighbour spacing l0, µm (> 0)
  double kappa_nn = 1.0;     ///< kappa_NN, stiffness of nearest-neighbour springs (> 0)
  double kappa_ratio = 0.4;  ///< kappa_NNN / kappa_NN (> 0)
  double delta = 0.0;        ///< uniform Delta of every spring, in [0, 1)
  /// Refuse lattices with more cells than this; 0 = as many as fit in 80% of available memory.
  std::size_t max_cells = 0;
};

enum class SpringKind : std::uint8_t { nearest = 0, next_nearest = 1 };

/// Maximum springs per cell: 12 nearest + 6 next-nearest.
inline constexpr int kMaxNeighbours = 18;

/// The cast lattice: cells at FCC sites and the springs between them. Flat arrays indexed by
/// cell or spring number; no pointers between elements.
struct Lattice {
  double l0 = 100.0;
  double kappa_nn = 1.0;
  double kappa_ratio = 0.4;

  // Per cell.
  Points reference_positions;        ///< #cells by 3, µm: the cast site of each cell
  std::vector<std::uint8_t> fixed;   ///< #cells: 1 = held by a tether (position frozen)
  std::vector<std::uint8_t> colour;  ///< #cells: 0..7, no spring joins two cells of one colour

  // Per spring, parallel arrays; spring_i < spring_j.
  std::vector<Index> spring_i, spring_j;
  std::vector<SpringKind> kind;  ///< k_ij and l0_ij follow from it: stiffness(), rest_length()
  std::vector<double> delta;     ///< Delta_ij

  // Neighbour table, kMaxNeighbours slots per cell: the first neighbour_count[c] slots of row c
  // hold (neighbour cell, spring) pairs.
  std::vector<std::uint8_t> neighbour_count;  ///< #cells
  std::vector<Index> neighbour;               ///< #cells * kMaxNeighbours
  std::vector<Index> neighbour_spring;        ///< #cells * kMaxNeighbours

  std::size_t cells() const { return fixed.size(); }
  /// k_ij: kappa_NN for nearest, kappa_ratio * kappa_NN for next-nearest neighbours.
  double stiffness(SpringKind k) const {
    return k == SpringKind::nearest ? kappa_nn : kappa_ratio * kappa_nn;
  }
  /// l0_ij, µm: l0 for nearest, sqrt(2) l0 for next-nearest neighbours (before the cell
  /// correction).
  double rest_length(SpringKind k) const;
  std::size_t springs() const { return spring_i.size(); }
  /// Memory held by this lattice, bytes.
  std::size_t bytes() const;
  /// The cubic lattice constant a = sqrt(2) l0, µm.
  double cube_edge() const;
  /// Volume of the gel per FCC site, a^3 / 4 = l0^3 / sqrt(2), µm^3.
  double volume_per_site() const;
};

/// Number of colours of the lattice colouring (Lattice::colour).
inline constexpr int kColours = 8;

/// Colour of an FCC site such that no nearest or next-nearest neighbours share a colour: the
/// coset of the site in the sublattice 2 * FCC (index 8), which contains no (1,1,0)- or
/// (2,0,0)-type vector.
int fcc_colour(const std::array<std::int32_t, 3>& site);

/// Fill the working area of `region` with an FCC lattice of spacing params.l0 (one cell per site
/// inside the working area) and connect nearest and next-nearest neighbours by springs. Cells
/// that are in_tether are flagged fixed.
/// Throws InvalidInput naming the parameter for l0, a stiffness or delta out of range or NaN, for
/// a region that holds no lattice site, and for a lattice larger than max_cells or memory.
Lattice build_fcc_lattice(const Region& region, const LatticeParams& params);

/// The FCC lattice on given sites: integer triples (i, j, k), i + j + k even, sorted by (k, j, i)
/// without repeats, cast at centre + (l0 / sqrt 2) (i, j, k); springs join the present nearest
/// and next-nearest neighbours; no cell is fixed; every spring has Delta = params.delta.
/// build_fcc_lattice is the scan of a region followed by this; the multilevel search
/// (core/coarse_model.h) builds its coarse lattices with it.
Lattice fcc_lattice_on_sites(const std::vector<std::array<std::int32_t, 3>>& sites,
                             const Vec3& centre, const LatticeParams& params);

/// Per-cell Delta field (uneven seeding): each spring gets the mean of its two cells' values.
/// Throws InvalidInput if the size is wrong or a value is outside [0, 1).
void set_cell_delta(Lattice& lattice, const Eigen::VectorXd& cell_delta);

/// Set the same Delta on every spring. Throws InvalidInput if delta is outside [0, 1).
void set_uniform_delta(Lattice& lattice, double delta);

/// Bytes a lattice of n cells is expected to use (lattice + solver state), for memory checks.
std::size_t estimated_bytes_per_cell();

}  // namespace condor
