#pragma once
// The same mold on a lattice of twice the spacing, for the multilevel ground-state search
// (docs/annealing.md, "Multilevel start").
//
// Why: the cast gel must contract by ~Delta over the whole mold. Local moves (Metropolis, FIRE)
// carry that contraction across N cells in a number of steps that grows with N; on the 60k-cell
// pillar mold FIRE was still lowering the energy after 4000 steps. Solving the mold first on a
// lattice with 8 times fewer cells, where the contraction travels twice as fast per step, and
// interpolating the result to the fine lattice leaves the fine solver only short-wavelength work.
//
// The coarse lattice is a sublattice of the fine one: the sites of one coset of 2 FCC (one colour
// of the fine colouring, core/lattice.h) form an FCC lattice of spacing 2 l0. So every coarse cell
// is a fine cell (restriction is injection), and every other fine site is the midpoint of two
// coarse nearest neighbours or the centre of an octahedron of six coarse sites (prolongation
// averages their displacements: exact for any affine deformation).
//
// The ground-state shape does not depend on the energy scale, so the coarse model keeps kappa_NN,
// kappa_NNN / kappa_NN, the penalty P and the working-area mask; its springs get the mean Delta of
// the fine springs of their cells.

#include <vector>

#include "core/model.h"
#include "core/types.h"

namespace condor {

struct CoarseModel {
  Model model;                 ///< FCC lattice of spacing 2 l0 on the same working area
  std::vector<Index> fine_of;  ///< coarse cell -> the fine cell at the same site
};

/// The coarse model of `fine` on the coset of 2 FCC that holds the most fine cells (the lowest
/// colour among equals). Tethered fine cells stay tethered. Throws InvalidInput if the coset holds
/// no cell (a fine lattice of fewer than 8 cells may).
CoarseModel coarsen_model(const Model& fine);

/// The fine state's cells at the coarse sites (injection).
State restrict_state(const CoarseModel& coarse, const State& fine);

/// A fine state from a coarse one: coarse cells take their coarse position and orientation; every
/// other fine cell takes its cast site plus the mean displacement of the midpoints of opposite
/// pairs of placed neighbours (first the coarse cells: the two ends of the coarse spring it halves,
/// or the three diagonals of its coarse octahedron), which is exact for an affine deformation,
/// and their mean orientation (signs aligned: s and -s are the same cell). Cells without such a
/// pair (corners, thin edges) take the mean of their placed neighbours once no pair is left.
/// Tethered cells keep their cast position.
State prolongate_state(const Model& fine, const CoarseModel& coarse, const State& coarse_state);

}  // namespace condor
