#pragma once
// Opt-in repair of a body (`condor check --repair`): the fixes that cannot change the design's
// intent, each counted so the user is told what changed.

#include <cstddef>
#include <string>

#include "geometry/triangle_mesh.h"

namespace condor {

struct RepairReport {
  std::size_t duplicate_vertices_merged = 0;  ///< geometrically identical points made one
  std::size_t invalid_faces_removed = 0;      ///< faces with a repeated corner, or duplicates
  std::size_t degenerate_faces_removed = 0;   ///< collinear-corner faces collapsed (CGAL)
  std::size_t vertices_split = 0;             ///< non-manifold vertices duplicated to orient
  std::size_t faces_reoriented = 0;           ///< faces flipped to agree with their neighbours
  std::size_t border_edges_stitched = 0;      ///< pairs of coincident border edges joined
  bool turned_outward = false;                ///< every face flipped: the body was inside out

  bool changed() const;
  /// One line: "removed 2 degenerate faces; stitched 4 border edges; ..." or "nothing to repair".
  std::string summary() const;
};

/// Repair one body: merge duplicate points, drop invalid and duplicate faces, orient the faces
/// consistently (CGAL orient_polygon_soup), collapse degenerate faces, stitch coincident borders
/// and orient a closed result outward. Holes and self-intersections are not repaired: they need
/// the designer. Throws InvalidInput (with `label`) when nothing of the mesh is left.
TriangleMesh repair_mesh(const TriangleMesh& mesh, const std::string& label, RepairReport& report);

}  // namespace condor
