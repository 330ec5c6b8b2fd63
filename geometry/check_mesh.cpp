#include "geometry/check_mesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/error.h"

namespace condor {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

Point point(const TriangleMesh& m, int v) {
  return Point(m.vertices(v, 0), m.vertices(v, 1), m.vertices(v, 2));
}

// Divergence theorem about the centroid (less cancellation than about the origin).
double soup_volume(const TriangleMesh& m) {
  if (m.vertices.rows() == 0) return 0.0;
  const Eigen::RowVector3d c = m.vertices.colwise().mean();
  double v = 0.0;
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
    const Eigen::Vector3d a = (m.vertices.row(m.faces(f, 0)) - c).transpose();
    const Eigen::Vector3d b = (m.vertices.row(m.faces(f, 1)) - c).transpose();
    const Eigen::Vector3d d = (m.vertices.row(m.faces(f, 2)) - c).transpose();
    v += a.dot(b.cross(d));
  }
  return v / 6.0;
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[std::size_t(x)] != x) {
    parent[std::size_t(x)] = parent[std::size_t(parent[std::size_t(x)])];
    x = parent[std::size_t(x)];
  }
  return x;
}

struct HalfEdge {
  int lo, hi;  // vertex ids, lo < hi
  int face;
  bool forward;  // the face traverses lo -> hi
};

// Edge and vertex manifoldness and orientation consistency, straight from the face list: a
// CGAL halfedge structure cannot even hold a non-manifold mesh.
void check_topology(const TriangleMesh& m, MeshCheck& r) {
  const int nf = int(m.faces.rows());
  std::vector<HalfEdge> edges;
  edges.reserve(std::size_t(nf) * 3);
  for (int f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = m.faces(f, c), b = m.faces(f, (c + 1) % 3);
      if (a == b) continue;  // degenerate, counted separately
      edges.push_back({std::min(a, b), std::max(a, b), f, a < b});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.face < y.face;
  });
  // Corner (face, vertex) incidences, joined across manifold edges into fans.
  std::vector<int> parent(std::size_t(nf) * 3);
  std::iota(parent.begin(), parent.end(), 0);
  auto corner = [&](int f, int v) {
    for (int c = 0; c < 3; ++c)
      if (m.faces(f, c) == v) return 3 * f + c;
    return -1;
  };
  for (std::size_t k = 0; k < edges.size();) {
    std::size_t e = k + 1;
    while (e < edges.size() && edges[e].lo == edges[k].lo && edges[e].hi == edges[k].hi) ++e;
    const std::size_t n = e - k;
    if (n == 1) {
      ++r.border_edges;
    } else if (n > 2) {
      ++r.non_manifold_edges;
    } else {
      if (edges[k].forward == edges[k + 1].forward) ++r.inconsistent_edges;
      for (int v : {edges[k].lo, edges[k].hi}) {
        const int a = find_root(parent, corner(edges[k].face, v));
        const int b = find_root(parent, corner(edges[k + 1].face, v));
        if (a != b) parent[std::size_t(b)] = a;
      }
    }
    k = e;
  }
  std::vector<std::pair<int, int>> fans;  // (vertex, fan root)
  fans.reserve(std::size_t(nf) * 3);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) fans.push_back({m.faces(f, c), find_root(parent, 3 * f + c)});
  std::sort(fans.begin(), fans.end());
  fans.erase(std::unique(fans.begin(), fans.end()), fans.end());
  for (std::size_t k = 0; k < fans.size();) {
    std::size_t e = k + 1;
    while (e < fans.size() && fans[e].first == fans[k].first) ++e;
    if (e - k > 1) ++r.non_manifold_vertices;
    k = e;
  }
}

bool build_surface_mesh(const TriangleMesh& m, SurfaceMesh& sm) {
  sm.reserve(SurfaceMesh::size_type(m.vertices.rows()), SurfaceMesh::size_type(3 * m.faces.rows()),
             SurfaceMesh::size_type(m.faces.rows()));
  std::vector<SurfaceMesh::Vertex_index> vid;
  vid.reserve(std::size_t(m.vertices.rows()));
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    vid.push_back(sm.add_vertex(point(m, int(v))));
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
    const auto face = sm.add_face(vid[std::size_t(m.faces(f, 0))], vid[std::size_t(m.faces(f, 1))],
                                  vid[std::size_t(m.faces(f, 2))]);
    if (face == SurfaceMesh::null_face()) return false;
  }
  return true;
}

}  // namespace

bool MeshCheck::sound() const {
  return faces > 0 && border_edges == 0 && non_manifold_edges == 0 && non_manifold_vertices == 0 &&
         inconsistent_edges == 0 && degenerate_faces == 0 && self_intersections_checked &&
         self_intersections == 0 && closed && outward && !zero_volume;
}

std::string MeshCheck::problems() const {
  std::ostringstream os;
  const char* sep = "";
  auto add = [&](std::size_t n, const char* what) {
    if (n == 0) return;
    os << sep << n << ' ' << what;
    sep = "; ";
  };
  if (faces == 0) {
    os << "no faces";
    sep = "; ";
  }
  add(border_edges, border_edges == 1 ? "border edge — the mesh is not closed"
                                      : "border edges — the mesh is not closed");
  add(non_manifold_edges, "non-manifold edges (shared by more than two faces)");
  add(non_manifold_vertices, "non-manifold vertices (faces meet there in separate fans)");
  add(inconsistent_edges, "edges between inconsistently oriented faces — some faces are flipped");
  add(degenerate_faces, "degenerate faces (zero area)");
  add(self_intersections, "pairs of self-intersecting faces");
  if (self_intersections_checked && closed && !outward && !zero_volume) {
    os << sep << "normals point inward (volume " << volume
       << " µm^3) — the faces are oriented inside out";
    sep = "; ";
  }
  if (zero_volume) {
    os << sep << "zero volume (" << volume << " µm^3) — the body encloses no space";
    sep = "; ";
  }
  return os.str();
}

MeshCheck check_mesh(const TriangleMesh& m) {
  MeshCheck r;
  r.vertices = std::size_t(m.vertices.rows());
  r.faces = std::size_t(m.faces.rows());
  if (r.faces == 0) return r;
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c)
      CONDOR_CHECK_MSG(m.faces(f, c) >= 0 && m.faces(f, c) < m.vertices.rows(),
                       "face " << f << " refers to vertex " << m.faces(f, c));
    const int a = m.faces(f, 0), b = m.faces(f, 1), c = m.faces(f, 2);
    if (a == b || b == c || a == c || CGAL::collinear(point(m, a), point(m, b), point(m, c)))
      ++r.degenerate_faces;
  }
  check_topology(m, r);
  r.volume = soup_volume(m);
  if (r.non_manifold_edges > 0 || r.non_manifold_vertices > 0 || r.inconsistent_edges > 0 ||
      r.degenerate_faces > 0)
    return r;
  SurfaceMesh sm;
  if (!build_surface_mesh(m, sm)) return r;
  std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
  PMP::self_intersections<CGAL::Parallel_if_available_tag>(faces(sm), sm,
                                                           std::back_inserter(pairs));
  r.self_intersections = pairs.size();
  r.self_intersections_checked = true;
  r.closed = r.border_edges == 0 && CGAL::is_closed(sm);
  if (!r.closed) return r;
  // Not PMP::volume: it sums tetrahedra about the origin, which loses digits for CAD parts far
  // from it; the centroid-based sum is the same formula without the cancellation.
  r.volume = soup_volume(m);
  const Aabb box = mesh_bounds(m);
  const double diagonal = box.extent().norm();
  // Relative to the bounding box: a flat, closed sheet encloses round-off, not space.
  r.zero_volume = !(std::abs(r.volume) > 1e-12 * diagonal * diagonal * diagonal);
  if (r.self_intersections == 0 && !r.zero_volume)
    r.outward = PMP::is_outward_oriented(sm);
  else
    r.outward = r.volume > 0.0;
  return r;
}

void require_sound_mesh(const TriangleMesh& mesh, const std::string& label) {
  const MeshCheck r = check_mesh(mesh);
  if (!r.sound()) throw InvalidInput(label + ": " + r.problems());
}

double mesh_volume(const TriangleMesh& mesh) {
  return soup_volume(mesh);
}

}  // namespace condor
