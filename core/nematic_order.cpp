#include "core/nematic_order.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace condor {
namespace {

// Apply f to the orientation of each selected cell.
template <class F>
std::size_t for_each_selected(const Points& s, std::span<const Index> cells, F&& f) {
  if (cells.empty()) {
    for (Eigen::Index c = 0; c < s.rows(); ++c) f(Vec3(s.row(c).transpose()));
    return static_cast<std::size_t>(s.rows());
  }
  for (Index c : cells) {
    CONDOR_CHECK_MSG(c >= 0 && c < s.rows(), "cell " << c << " of " << s.rows());
    f(Vec3(s.row(c).transpose()));
  }
  return cells.size();
}

}  // namespace

Vec3 unit_axis(const Vec3& axis, const char* what) {
  const double n = axis.norm();
  if (!(n > 0.0) || !std::isfinite(n)) {
    std::ostringstream os;
    os << what << " = (" << axis.x() << ", " << axis.y() << ", " << axis.z()
       << "): must be a non-zero finite vector";
    throw InvalidInput(os.str());
  }
  return axis / n;
}

NematicOrder nematic_order(const Points& orientations, std::span<const Index> cells) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  const std::size_t n =
      for_each_selected(orientations, cells, [&](const Vec3& s) { sum += s * s.transpose(); });
  if (n == 0) throw InvalidInput("nematic order of an empty set of cells");
  NematicOrder out;
  out.Q = 1.5 * sum / double(n) - 0.5 * Eigen::Matrix3d::Identity();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(out.Q);
  out.order = eig.eigenvalues()[2];  // ascending order
  out.director = eig.eigenvectors().col(2).normalized();
  return out;
}

double axial_order(const Points& orientations, std::span<const Index> cells, const Vec3& axis) {
  const Vec3 a = unit_axis(axis);
  double sum = 0.0;
  const std::size_t n = for_each_selected(orientations, cells, [&](const Vec3& s) {
    const double c = s.dot(a);
    sum += 1.5 * c * c - 0.5;
  });
  if (n == 0) throw InvalidInput("axial order of an empty set of cells");
  return sum / double(n);
}

double fraction_within_angle(const Points& orientations, std::span<const Index> cells,
                             const Vec3& axis, double angle_rad) {
  const Vec3 a = unit_axis(axis);
  const double cos_limit = std::cos(angle_rad);
  std::size_t within = 0;
  const std::size_t n = for_each_selected(orientations, cells, [&](const Vec3& s) {
    within += std::abs(s.dot(a)) >= cos_limit ? 1 : 0;
  });
  if (n == 0) throw InvalidInput("aligned fraction of an empty set of cells");
  return double(within) / double(n);
}

}  // namespace condor
