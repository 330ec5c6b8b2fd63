#pragma once
// The model has no volume exclusion: next to a tether, where fixed cells hold the gel while the
// rest contracts, cells can pass each other (2354 of the pillar mold's 59,871 cells have
// det F < 0 at Delta 0.8), and the tissue surface carried along by them folds over itself in
// small patches. This smooths just those patches until the surface no longer crosses itself.

#include <cstddef>

#include "geometry/triangle_mesh.h"

namespace condor {

struct UntangleReport {
  std::size_t intersecting_pairs = 0;  ///< pairs of crossing faces found before smoothing
  std::size_t remaining_pairs = 0;     ///< after it (0 unless max_rounds ran out)
  int rounds = 0;                      ///< smoothing rounds used
};

/// Umbrella (Laplacian) smoothing, in rounds, of the vertices within three edges (more for a fold
/// that resists: one edge more per round that removes no crossing, up to 12) of a pair of
/// self-intersecting faces (CGAL, exact predicates), until no pair is left or after max_rounds.
/// Connectivity is unchanged; vertices away from the crossings do not move. `mesh` must be an
/// oriented 2-manifold (what check_mesh calls closed); otherwise it is left as it is.
UntangleReport smooth_self_intersections(TriangleMesh& mesh, int max_rounds = 60);

}  // namespace condor
