#include "tests/geometry/test_meshes.h"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <unistd.h>
#include <vector>

namespace condor::testing {
namespace {
using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

TriangleMesh from(const std::vector<Vec3>& v, const std::vector<std::array<int, 3>>& f) {
  TriangleMesh m;
  m.vertices.resize(Eigen::Index(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.vertices.row(Eigen::Index(i)) = v[i].transpose();
  m.faces.resize(Eigen::Index(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i)
    m.faces.row(Eigen::Index(i)) << f[i][0], f[i][1], f[i][2];
  return m;
}

// Quad grid on a (u, v) torus-like parametrisation, both directions periodic or not.
}  // namespace

TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const std::vector<std::array<int, 3>> f = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                             {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                             {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return from(v, f);
}

TriangleMesh cylinder_mesh(const Vec3& c, double r, double z0, double z1, int n) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    v.emplace_back(c.x() + r * std::cos(t), c.y() + r * std::sin(t), z0);
    v.emplace_back(c.x() + r * std::cos(t), c.y() + r * std::sin(t), z1);
  }
  const int bottom = int(v.size());
  v.emplace_back(c.x(), c.y(), z0);
  const int top = int(v.size());
  v.emplace_back(c.x(), c.y(), z1);
  for (int k = 0; k < n; ++k) {
    const int a = 2 * k, b = 2 * ((k + 1) % n);
    f.push_back({a, b, a + 1});
    f.push_back({b, b + 1, a + 1});
    f.push_back({bottom, b, a});
    f.push_back({top, a + 1, b + 1});
  }
  return from(v, f);
}

TriangleMesh torus_mesh(const Vec3& c, double R, double r, int n, int m) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * std::numbers::pi * i / n;
    for (int j = 0; j < m; ++j) {
      const double w = 2 * std::numbers::pi * j / m;
      v.emplace_back(c.x() + (R + r * std::cos(w)) * std::cos(u),
                     c.y() + (R + r * std::cos(w)) * std::sin(u), c.z() + r * std::sin(w));
    }
  }
  auto id = [&](int i, int j) { return ((i + n) % n) * m + (j + m) % m; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return from(v, f);
}

TriangleMesh sphere_mesh(const Vec3& c, double radius, int n) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
  const int seg = 2 * n;
  v.push_back(c + Vec3(0, 0, -radius));
  for (int i = 1; i < n; ++i) {
    const double th = std::numbers::pi * i / n - std::numbers::pi / 2;
    for (int j = 0; j < seg; ++j) {
      const double ph = 2 * std::numbers::pi * j / seg;
      v.push_back(c + radius * Vec3(std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph),
                                    std::sin(th)));
    }
  }
  v.push_back(c + Vec3(0, 0, radius));
  const int north = int(v.size()) - 1;
  auto id = [&](int ring, int j) { return 1 + (ring - 1) * seg + (j % seg); };
  for (int j = 0; j < seg; ++j) f.push_back({0, id(1, j + 1), id(1, j)});
  for (int i = 1; i + 1 < n; ++i)
    for (int j = 0; j < seg; ++j) {
      f.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  for (int j = 0; j < seg; ++j) f.push_back({north, id(n - 1, j), id(n - 1, j + 1)});
  return from(v, f);
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("condor-geom-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}
TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void write_ascii_stl(const std::filesystem::path& file, const TriangleMesh& m, int solids,
                     double scale) {
  std::ofstream out(file);
  out.precision(17);
  const Eigen::Index per = (m.faces.rows() + solids - 1) / solids;
  for (int s = 0; s < solids; ++s) {
    out << "solid part" << s << "\n";
    for (Eigen::Index f = s * per; f < std::min(m.faces.rows(), (s + 1) * per); ++f) {
      out << "  facet normal 0 0 0\n    outer loop\n";
      for (int c = 0; c < 3; ++c) {
        const auto p = m.vertices.row(m.faces(f, c)) / scale;
        out << "      vertex " << p(0) << ' ' << p(1) << ' ' << p(2) << "\n";
      }
      out << "    endloop\n  endfacet\n";
    }
    out << "endsolid part" << s << "\n";
  }
}

void write_binary_stl(const std::filesystem::path& file, const TriangleMesh& m, long declared,
                      double scale) {
  std::ofstream out(file, std::ios::binary);
  char header[80] = {};
  std::memcpy(header, "binary test mesh", 16);
  out.write(header, 80);
  const std::uint32_t n = declared < 0 ? std::uint32_t(m.faces.rows()) : std::uint32_t(declared);
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
    float rec[12] = {};
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) rec[3 + 3 * c + a] = float(m.vertices(m.faces(f, c), a) / scale);
    out.write(reinterpret_cast<const char*>(rec), sizeof rec);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

void write_obj(const std::filesystem::path& file, const TriangleMesh& m, double scale) {
  std::ofstream out(file);
  out.precision(17);
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    out << "v " << m.vertices(v, 0) / scale << ' ' << m.vertices(v, 1) / scale << ' '
        << m.vertices(v, 2) / scale << "\n";
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f)
    out << "f " << m.faces(f, 0) + 1 << ' ' << m.faces(f, 1) + 1 << ' ' << m.faces(f, 2) + 1
        << "\n";
  out << "l 1 2\np 3\n";
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

}  // namespace condor::testing
