#include "core/contraction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/error.h"
#include "core/nematic_order.h"

namespace condor {

double footprint_area(const Lattice& L, const Points& x) {
  CONDOR_CHECK(static_cast<std::size_t>(x.rows()) == L.cells());
  const auto n = static_cast<Eigen::Index>(L.cells());
  if (n == 0) return 0.0;
  std::vector<double> radius(static_cast<std::size_t>(n));
  double rmax = 0.0;
  for (Eigen::Index c = 0; c < n; ++c) {
    const std::size_t base = std::size_t(c) * kMaxNeighbours;
    double sum = 0.0;
    int nn = 0;
    for (int k = 0; k < L.neighbour_count[std::size_t(c)]; ++k) {
      if (L.kind[std::size_t(L.neighbour_spring[base + std::size_t(k)])] != SpringKind::nearest)
        continue;
      sum += (x.row(L.neighbour[base + std::size_t(k)]) - x.row(c)).norm();
      ++nn;
    }
    radius[std::size_t(c)] = 0.5 * (nn > 0 ? sum / nn : L.l0);
    rmax = std::max(rmax, radius[std::size_t(c)]);
  }
  double xlo = std::numeric_limits<double>::infinity(), ylo = xlo, xhi = -xlo, yhi = -xlo;
  for (Eigen::Index c = 0; c < n; ++c) {
    xlo = std::min(xlo, x(c, 0));
    xhi = std::max(xhi, x(c, 0));
    ylo = std::min(ylo, x(c, 1));
    yhi = std::max(yhi, x(c, 1));
  }
  xlo -= rmax;
  ylo -= rmax;
  xhi += rmax;
  yhi += rmax;
  // l0 / 8 pixels, coarser only if the raster would exceed 16 M pixels.
  double h = L.l0 / 8.0;
  h = std::max(h, std::sqrt((xhi - xlo) * (yhi - ylo) / 16.0e6));
  const auto nx = static_cast<std::size_t>(std::ceil((xhi - xlo) / h)) + 1;
  const auto ny = static_cast<std::size_t>(std::ceil((yhi - ylo) / h)) + 1;
  std::vector<std::uint8_t> covered(nx * ny, 0);
  for (Eigen::Index c = 0; c < n; ++c) {
    const double cx = x(c, 0), cy = x(c, 1), r = radius[std::size_t(c)];
    const auto i0 = static_cast<std::size_t>(std::max(0.0, std::floor((cx - r - xlo) / h)));
    const auto i1 = std::min(nx - 1, static_cast<std::size_t>((cx + r - xlo) / h));
    const auto j0 = static_cast<std::size_t>(std::max(0.0, std::floor((cy - r - ylo) / h)));
    const auto j1 = std::min(ny - 1, static_cast<std::size_t>((cy + r - ylo) / h));
    for (std::size_t j = j0; j <= j1; ++j) {
      const double py = ylo + (double(j) + 0.5) * h - cy;
      for (std::size_t i = i0; i <= i1; ++i) {
        const double px = xlo + (double(i) + 0.5) * h - cx;
        if (px * px + py * py <= r * r) covered[j * nx + i] = 1;
      }
    }
  }
  std::size_t count = 0;
  for (auto b : covered) count += b;
  return double(count) * h * h;
}

double equivalent_radius(double area) {
  return std::sqrt(std::max(0.0, area) / std::numbers::pi);
}

double radial_contraction(const Lattice& L, const Points& x) {
  const double r0 = equivalent_radius(footprint_area(L, L.reference_positions));
  const double r = equivalent_radius(footprint_area(L, x));
  return r0 > 0.0 ? 1.0 - r / r0 : 0.0;
}

double width_at_centre(const Lattice& L, const Points& x, const Vec3& long_axis,
                       const Vec3& width_axis) {
  const Vec3 a = unit_axis(long_axis, "long axis");
  const Vec3 w = unit_axis(width_axis, "width axis");
  const Points& X = L.reference_positions;
  const auto n = static_cast<Eigen::Index>(L.cells());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Eigen::Index c = 0; c < n; ++c) {
    const double t = X.row(c).dot(a.transpose());
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  const double centre = 0.5 * (lo + hi);
  double wlo = std::numeric_limits<double>::infinity(), whi = -wlo;
  for (Eigen::Index c = 0; c < n; ++c) {
    if (std::abs(X.row(c).dot(a.transpose()) - centre) > L.l0) continue;
    const double t = x.row(c).dot(w.transpose());
    wlo = std::min(wlo, t);
    whi = std::max(whi, t);
  }
  return whi >= wlo ? whi - wlo : 0.0;
}

double width_contraction(const Lattice& L, const Points& x, const Vec3& long_axis,
                         const Vec3& width_axis) {
  const double w0 = width_at_centre(L, L.reference_positions, long_axis, width_axis);
  const double w = width_at_centre(L, x, long_axis, width_axis);
  return w0 > 0.0 ? 1.0 - w / w0 : 0.0;
}

}  // namespace condor
