#pragma once
// Is a body fit to be a mold cavity or tether? CGAL Polygon Mesh Processing checks with counts,
// so that a message can say exactly what is wrong and how much of it there is.

#include <cstddef>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace condor {

/// What check_mesh found in one body. Sound = every count zero and a positive volume.
struct MeshCheck {
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t border_edges = 0;           ///< edges of one face only: holes, the mesh is not closed
  std::size_t non_manifold_edges = 0;     ///< edges shared by more than two faces
  std::size_t non_manifold_vertices = 0;  ///< vertices where faces meet in several separate fans
  std::size_t inconsistent_edges = 0;  ///< edges both faces traverse the same way (flipped faces)
  std::size_t degenerate_faces = 0;    ///< zero area: a repeated corner or collinear corners
  std::size_t self_intersections = 0;  ///< pairs of faces that cross (CGAL, exact predicates)
  /// Self-intersections, orientation and the CGAL volume need an oriented 2-manifold without
  /// degenerate faces; when the counts above say otherwise they are not checked.
  bool self_intersections_checked = false;
  bool closed = false;       ///< no border edges and an oriented 2-manifold
  bool outward = false;      ///< closed and normals point out of the enclosed volume (CGAL)
  bool zero_volume = false;  ///< closed but encloses no volume (relative to its bounding box)
  double volume = 0.0;       ///< signed enclosed volume, µm^3 (negative when inside out)

  bool sound() const;
  /// The problems in one line ("3496 border edges — the mesh is not closed; ..."); empty when
  /// sound.
  std::string problems() const;
};

/// Check one body (use split_bodies/load_mesh_bodies first: several shells are several bodies).
MeshCheck check_mesh(const TriangleMesh& mesh);

/// Throws InvalidInput("<label>: <problems>") unless check_mesh(mesh).sound(); label names the file
/// and body, e.g. "cavity.stl, body 1".
void require_sound_mesh(const TriangleMesh& mesh, const std::string& label);

/// Signed volume enclosed by a closed, consistently oriented mesh, µm^3: the divergence-theorem
/// sum of PMP::volume, taken about the centroid (no cancellation for parts far from the origin).
/// Meaningless for a mesh that is not closed.
double mesh_volume(const TriangleMesh& mesh);

}  // namespace condor
