#include "core/deformation.h"

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/nematic_order.h"

namespace condor {

Eigen::VectorXd cell_volumes(const Lattice& L, const Points& x) {
  CONDOR_CHECK(static_cast<std::size_t>(x.rows()) == L.cells());
  const auto n = static_cast<Eigen::Index>(L.cells());
  const double v0 = L.volume_per_site();
  const Points& X = L.reference_positions;
  Eigen::VectorXd v(n);
  tbb::parallel_for(Eigen::Index{0}, n, [&](Eigen::Index c) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero(), B = Eigen::Matrix3d::Zero();
    double stretch = 0.0;
    const int count = L.neighbour_count[std::size_t(c)];
    const std::size_t base = std::size_t(c) * kMaxNeighbours;
    for (int k = 0; k < count; ++k) {
      const Index j = L.neighbour[base + std::size_t(k)];
      const Vec3 dX = (X.row(j) - X.row(c)).transpose();
      const Vec3 dx = (x.row(j) - x.row(c)).transpose();
      A += dx * dX.transpose();
      B += dX * dX.transpose();
      stretch += dx.norm() / dX.norm();
    }
    // B is l0^2 times a sum of outer products of unit bonds: well conditioned iff the bonds span
    // 3D. Compare its smallest eigenvalue with one bond's worth.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(B, Eigen::EigenvaluesOnly);
    if (count > 0 && eig.eigenvalues()[0] > 0.25 * L.l0 * L.l0) {
      const Eigen::Matrix3d F = A * B.inverse();
      v[c] = v0 * std::abs(F.determinant());
    } else if (count > 0) {
      const double s = stretch / count;
      v[c] = v0 * s * s * s;
    } else {
      v[c] = v0;
    }
  });
  return v;
}

CrossSectionProfile cross_section_profile(const Lattice& L, const Points& x, const Vec3& axis,
                                          double bin_width, std::span<const Index> cells) {
  const Vec3 a = unit_axis(axis, "cross-section axis");
  if (!(bin_width > 0.0) || !std::isfinite(bin_width))
    throw InvalidInput("cross-section bin width must be a positive length");
  const Eigen::VectorXd v = cell_volumes(L, x);
  std::vector<Index> all;
  if (cells.empty()) {
    all.resize(L.cells());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = Index(i);
    cells = all;
  }
  if (cells.empty()) throw InvalidInput("cross-section profile of an empty set of cells");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Index c : cells) {
    const double t = x.row(c).dot(a.transpose());
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  const auto bins = static_cast<std::size_t>(std::floor((hi - lo) / bin_width)) + 1;
  CrossSectionProfile p;
  p.position.resize(bins);
  p.area.assign(bins, 0.0);
  for (std::size_t b = 0; b < bins; ++b) p.position[b] = lo + (double(b) + 0.5) * bin_width;
  for (Index c : cells) {
    const double t = x.row(c).dot(a.transpose());
    const auto b = std::min(bins - 1, static_cast<std::size_t>((t - lo) / bin_width));
    p.area[b] += v[c] / bin_width;
  }
  return p;
}

}  // namespace condor
