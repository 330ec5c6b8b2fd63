#include "geometry/tissue_untangle.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <utility>
#include <vector>

namespace condor {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Face = SurfaceMesh::Face_index;
namespace PMP = CGAL::Polygon_mesh_processing;

// Vertices of the crossing faces and everything within `rings` edges of them.
std::vector<char> patch_around(const std::vector<std::pair<Face, Face>>& pairs,
                               const TriangleMesh& m, const std::vector<std::vector<int>>& nbr,
                               int rings) {
  std::vector<char> in(std::size_t(m.vertices.rows()), 0);
  std::vector<int> front;
  for (const auto& p : pairs)
    for (Face f : {p.first, p.second})
      for (int c = 0; c < 3; ++c) {
        const int v = m.faces(Eigen::Index(f.idx()), c);
        if (!in[std::size_t(v)]) front.push_back(v);
        in[std::size_t(v)] = 1;
      }
  for (int r = 0; r < rings; ++r) {
    std::vector<int> next;
    for (int v : front)
      for (int w : nbr[std::size_t(v)])
        if (!in[std::size_t(w)]) {
          in[std::size_t(w)] = 1;
          next.push_back(w);
        }
    front.swap(next);
  }
  return in;
}

}  // namespace

UntangleReport smooth_self_intersections(TriangleMesh& m, int max_rounds) {
  UntangleReport report;
  const Eigen::Index nv = m.vertices.rows(), nf = m.faces.rows();
  SurfaceMesh sm;
  for (Eigen::Index v = 0; v < nv; ++v)
    sm.add_vertex(Point(m.vertices(v, 0), m.vertices(v, 1), m.vertices(v, 2)));
  for (Eigen::Index f = 0; f < nf; ++f) {
    const auto face = sm.add_face(SurfaceMesh::Vertex_index(std::uint32_t(m.faces(f, 0))),
                                  SurfaceMesh::Vertex_index(std::uint32_t(m.faces(f, 1))),
                                  SurfaceMesh::Vertex_index(std::uint32_t(m.faces(f, 2))));
    if (face == SurfaceMesh::null_face()) return report;  // not a 2-manifold: leave it
  }
  std::vector<std::pair<Face, Face>> pairs;
  PMP::self_intersections<CGAL::Parallel_if_available_tag>(faces(sm), sm,
                                                           std::back_inserter(pairs));
  report.intersecting_pairs = report.remaining_pairs = pairs.size();
  if (pairs.empty()) return report;
  std::vector<std::vector<int>> nbr(static_cast<std::size_t>(nv));
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = m.faces(f, c), b = m.faces(f, (c + 1) % 3);
      nbr[std::size_t(a)].push_back(b);
      nbr[std::size_t(b)].push_back(a);
    }
  for (auto& n : nbr) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  // Smooth a patch `rings` edges around the crossings: three is wide enough for most folds to open
  // up and small enough to leave the rest of the surface exactly where the cells put it; a fold
  // that survives a round without losing a crossing gets a patch one edge wider (up to 12).
  int rings = 3;
  std::size_t last_count = pairs.size();
  while (!pairs.empty() && report.rounds < max_rounds) {
    ++report.rounds;
    const std::vector<char> patch = patch_around(pairs, m, nbr, rings);
    for (int step = 0; step < 3; ++step) {
      const auto before = m.vertices;
      for (Eigen::Index v = 0; v < nv; ++v) {
        if (!patch[std::size_t(v)] || nbr[std::size_t(v)].empty()) continue;
        Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
        for (int w : nbr[std::size_t(v)]) mean += before.row(w);
        mean /= double(nbr[std::size_t(v)].size());
        m.vertices.row(v) = 0.5 * (before.row(v) + mean);
      }
    }
    for (Eigen::Index v = 0; v < nv; ++v)
      if (patch[std::size_t(v)])
        sm.point(SurfaceMesh::Vertex_index(std::uint32_t(v))) =
            Point(m.vertices(v, 0), m.vertices(v, 1), m.vertices(v, 2));
    // Re-test the faces of a wider patch (smoothing moved faces up to three edges out), then,
    // when it looks clean, the whole surface once to be sure.
    const std::vector<char> wide = patch_around(pairs, m, nbr, 2 * rings);
    std::vector<Face> near;
    for (Eigen::Index f = 0; f < nf; ++f)
      if (wide[std::size_t(m.faces(f, 0))] || wide[std::size_t(m.faces(f, 1))] ||
          wide[std::size_t(m.faces(f, 2))])
        near.push_back(Face(std::uint32_t(f)));
    pairs.clear();
    PMP::self_intersections<CGAL::Parallel_if_available_tag>(near, sm, std::back_inserter(pairs));
    if (pairs.empty())
      PMP::self_intersections<CGAL::Parallel_if_available_tag>(faces(sm), sm,
                                                               std::back_inserter(pairs));
    if (pairs.size() >= last_count) rings = std::min(rings + 1, 12);
    last_count = pairs.size();
  }
  report.remaining_pairs = pairs.size();
  return report;
}

}  // namespace condor
