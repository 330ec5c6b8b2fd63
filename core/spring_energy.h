#pragma once
// One spring of the CONDOR model (paper, eq. for E; SPEC §1.3):
//
//   E_ij  = kappa_ij / 2 (|l_ij| - l_u,ij)^2
//   l_u,ij = l0_ij (1 - Delta_ij / 2 (2 - (l^_ij . s_i)^2 - (l^_ij . s_j)^2))
//
// with l_ij = x_j - x_i and s_i, s_j the (headless) unit orientations of the cells at its ends.
// Inline so that the solvers' inner loops see through it.

#include <cmath>

#include "core/types.h"

namespace condor {

/// l_u = l0 (1 - Delta/2 (2 - c_i^2 - c_j^2)), with c = cos(Theta) = l^ . s.
inline double undeformed_length(double l0, double delta, double ci, double cj) {
  return l0 * (1.0 - 0.5 * delta * (2.0 - ci * ci - cj * cj));
}

/// Energy of one spring. A spring of zero length has no direction; it is given c_i = c_j = 0.
inline double spring_energy(double k, double l0, double delta, const Vec3& xi, const Vec3& xj,
                            const Vec3& si, const Vec3& sj) {
  const Vec3 l = xj - xi;
  const double len = l.norm();
  const double inv = len > 0.0 ? 1.0 / len : 0.0;
  const double ci = l.dot(si) * inv;
  const double cj = l.dot(sj) * inv;
  const double r = len - undeformed_length(l0, delta, ci, cj);
  return 0.5 * k * r * r;
}

/// Tension T = kappa (|l| - l_u) of one spring (positive when stretched), kappa_NN µm.
inline double spring_tension(double k, double l0, double delta, const Vec3& xi, const Vec3& xj,
                             const Vec3& si, const Vec3& sj) {
  const Vec3 l = xj - xi;
  const double len = l.norm();
  const double inv = len > 0.0 ? 1.0 / len : 0.0;
  return k * (len - undeformed_length(l0, delta, l.dot(si) * inv, l.dot(sj) * inv));
}

/// Gradient of one spring's energy. With r = |l| - l_u and c = l^ . s:
///   dE/dx_j = -dE/dx_i = k r (l^ - l0 Delta / |l| (c_i (s_i - c_i l^) + c_j (s_j - c_j l^)))
///   dE/ds_i = -k r l0 Delta c_i l^   (unprojected; s lives on the sphere)
/// Adds to the four outputs.
inline void add_spring_gradient(double k, double l0, double delta, const Vec3& xi, const Vec3& xj,
                                const Vec3& si, const Vec3& sj, Vec3& gxi, Vec3& gxj, Vec3& gsi,
                                Vec3& gsj) {
  const Vec3 l = xj - xi;
  const double len = l.norm();
  if (!(len > 0.0)) return;  // no direction: the energy is not differentiable here
  const double inv = 1.0 / len;
  const Vec3 lhat = l * inv;
  const double ci = lhat.dot(si);
  const double cj = lhat.dot(sj);
  const double r = len - undeformed_length(l0, delta, ci, cj);
  const double kr = k * r;
  const double a = l0 * delta;
  const Vec3 dl = kr * (lhat - a * inv * (ci * (si - ci * lhat) + cj * (sj - cj * lhat)));
  gxj += dl;
  gxi -= dl;
  gsi -= kr * a * ci * lhat;
  gsj -= kr * a * cj * lhat;
}

}  // namespace condor
