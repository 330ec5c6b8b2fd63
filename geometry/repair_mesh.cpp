#include "geometry/repair_mesh.h"

// GCC 12 at -O3 reports a false "potential null pointer dereference" inside CGAL's
// repair_polygon_soup.h (std::vector::resize of a polygon); nothing in this file dereferences null.
#pragma GCC diagnostic ignored "-Wnull-dereference"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <array>
#include <map>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace condor {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

// Same corners in the opposite cyclic order.
bool reversed(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b) {
  if (a.size() != 3 || b.size() != 3) return false;
  for (int s = 0; s < 3; ++s)
    if (a[0] == b[std::size_t(s)] && a[1] == b[std::size_t((s + 2) % 3)] &&
        a[2] == b[std::size_t((s + 1) % 3)])
      return true;
  return false;
}

}  // namespace

bool RepairReport::changed() const {
  return duplicate_vertices_merged + invalid_faces_removed + degenerate_faces_removed +
                 vertices_split + faces_reoriented + border_edges_stitched >
             0 ||
         turned_outward;
}

std::string RepairReport::summary() const {
  std::ostringstream os;
  const char* sep = "";
  auto add = [&](std::size_t n, const char* what) {
    if (n == 0) return;
    os << sep << what << ' ' << n;
    sep = "; ";
  };
  add(duplicate_vertices_merged, "merged duplicate vertices:");
  add(invalid_faces_removed, "removed invalid or duplicate faces:");
  add(degenerate_faces_removed, "removed degenerate faces:");
  add(vertices_split, "split non-manifold vertices:");
  add(faces_reoriented, "flipped inconsistently oriented faces:");
  add(border_edges_stitched, "stitched border edges:");
  if (turned_outward) os << sep << "turned the body outward (it was inside out)";
  const std::string s = os.str();
  return s.empty() ? "nothing to repair" : s;
}

TriangleMesh repair_mesh(const TriangleMesh& mesh, const std::string& label, RepairReport& report) {
  report = RepairReport{};
  std::vector<Point> points;
  points.reserve(std::size_t(mesh.vertices.rows()));
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
    points.emplace_back(mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2));
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(std::size_t(mesh.faces.rows()));
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f)
    polygons.push_back({std::size_t(mesh.faces(f, 0)), std::size_t(mesh.faces(f, 1)),
                        std::size_t(mesh.faces(f, 2))});

  const std::size_t points_before = points.size(), polygons_before = polygons.size();
  PMP::repair_polygon_soup(points, polygons);
  report.duplicate_vertices_merged = points_before - std::min(points_before, points.size());
  report.invalid_faces_removed = polygons_before - std::min(polygons_before, polygons.size());
  if (polygons.empty()) throw InvalidInput(label + ": no valid faces left after repair");

  const std::vector<std::vector<std::size_t>> before_orient = polygons;
  const std::size_t points_before_orient = points.size();
  PMP::orient_polygon_soup(points, polygons);
  report.vertices_split = points.size() - points_before_orient;
  for (std::size_t p = 0; p < polygons.size() && p < before_orient.size(); ++p)
    if (reversed(polygons[p], before_orient[p])) ++report.faces_reoriented;
  // orient_polygon_soup orients each connected patch as a whole; when it picked the minority
  // orientation, flipping nearly every face, report the smaller number of flips.
  if (report.faces_reoriented > polygons.size() / 2) {
    report.faces_reoriented = polygons.size() - report.faces_reoriented;
    for (auto& p : polygons) std::reverse(p.begin(), p.end());
  }

  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  const std::size_t faces_before = std::size_t(sm.number_of_faces());
  PMP::remove_degenerate_faces(sm);
  sm.collect_garbage();
  report.degenerate_faces_removed =
      faces_before - std::min(faces_before, std::size_t(sm.number_of_faces()));
  report.border_edges_stitched = PMP::stitch_borders(sm);
  sm.collect_garbage();
  if (sm.number_of_faces() == 0) throw InvalidInput(label + ": no faces left after repair");
  if (CGAL::is_closed(sm) && PMP::volume(sm) < 0.0) {
    PMP::reverse_face_orientations(sm);
    report.turned_outward = true;
  }

  TriangleMesh out;
  out.vertices.resize(Eigen::Index(sm.number_of_vertices()), 3);
  std::map<SurfaceMesh::Vertex_index, int> id;
  int n = 0;
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    out.vertices.row(n) << p.x(), p.y(), p.z();
    id[v] = n++;
  }
  out.faces.resize(Eigen::Index(sm.number_of_faces()), 3);
  int f = 0;
  for (auto face : sm.faces()) {
    int c = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(face), sm)) {
      if (c < 3) out.faces(f, c) = id[v];
      ++c;
    }
    CONDOR_CHECK_MSG(c == 3, "repaired face " << f << " has " << c << " corners");
    ++f;
  }
  return out;
}

}  // namespace condor
