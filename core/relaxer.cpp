#include "core/relaxer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/energy.h"
#include "core/error.h"

namespace condor {
namespace {

// FIRE parameters of Bitzek et al. (2006), Table I; times in units of 1 / sqrt(kappa_NN) for
// unit mass. The stiffest mode of a bulk cell has omega^2 of order 8 kappa_NN, so dt_max = 0.3
// stays well inside the stability limit 2 / omega.
constexpr int kNMin = 5;
constexpr double kFInc = 1.1;
constexpr double kFDec = 0.5;
constexpr double kAlphaStart = 0.1;
constexpr double kFAlpha = 0.99;
constexpr double kDtStart = 0.05;
constexpr double kDtMax = 0.3;

// Fixed chunks, summed in order: reductions do not depend on the thread count.
constexpr Index kChunk = 4096;

constexpr double kTinyLength = 1e-300;  // µm: makes 1/|l| branch-free, exact for |l| > 1e-284

}  // namespace

namespace {

// The gradient of the cells [lo, hi) on their slot rows, cloned for AVX2 and baseline x86-64 like
// the sweep kernel (core/sweep.cpp, visit_cells): neither clone contracts multiply-adds, so both
// round identically. Per cell: its springs in slot order, then sums in slot order, so the result
// does not depend on how cells are split between threads.
#if defined(__x86_64__) && !defined(__AVX2__)
[[gnu::target_clones("avx2", "default")]]
#endif
void gradient_of_cells(const SlotTable& T, const double* P, const double* S, Index lo, Index hi,
                       double* grad_x, double* grad_s) {
  constexpr int kN = kSlotsPadded;
  alignas(64) double x[kN], y[kN], z[kN], sx[kN], sy[kN], sz[kN];
  alignas(64) double k[kN], l0[kN], d[kN];
  alignas(64) double ex[kN], ey[kN], ez[kN], wx[kN], wy[kN], wz[kN];
  const double full_k[3] = {2.0 * T.half_k[0], 2.0 * T.half_k[1], 0.0};
  for (Index c = lo; c != hi; ++c) {
    const std::size_t base = std::size_t(c) * kN;
    const Index* neighbour = T.neighbour.data() + base;
    const std::uint8_t* kind = T.kind.data() + base;
    for (int q = 0; q < kN; ++q) {
      const auto j = std::size_t(neighbour[q]);
      const int kq = kind[q];
      x[q] = P[3 * j];
      y[q] = P[3 * j + 1];
      z[q] = P[3 * j + 2];
      sx[q] = S[3 * j];
      sy[q] = S[3 * j + 1];
      sz[q] = S[3 * j + 2];
      k[q] = full_k[kq];
      l0[q] = T.rest_length[kq];
      d[q] = kq == kSlotEmpty ? 0.0 : T.uniform_delta;
    }
    if (!T.uniform()) {
      for (int q = 0; q < kN; ++q) d[q] = T.delta[base + std::size_t(q)];
    }
    const double* xc = P + 3 * std::size_t(c);
    const double* sc = S + 3 * std::size_t(c);
    const double px = xc[0], py = xc[1], pz = xc[2], qx = sc[0], qy = sc[1], qz = sc[2];
    for (int q = 0; q < kN; ++q) {
      const double lx = x[q] - px, ly = y[q] - py, lz = z[q] - pz;
      const double len = std::sqrt(lx * lx + ly * ly + lz * lz);
      const double inv = 1.0 / (len + kTinyLength);
      const double ux = lx * inv, uy = ly * inv, uz = lz * inv;  // l^
      const double ci = ux * qx + uy * qy + uz * qz;
      const double cj = ux * sx[q] + uy * sy[q] + uz * sz[q];
      const double res = len - l0[q] * (1.0 - 0.5 * d[q] * (2.0 - ci * ci - cj * cj));
      const double kr = k[q] * res;
      const double a = l0[q] * d[q];
      const double b = a * inv;
      // dE/dx_j = -dE/dx_i = k r (l^ - l0 Delta / |l| (c_i (s_i - c_i l^) + c_j (s_j - c_j l^)))
      ex[q] = kr * (ux - b * (ci * (qx - ci * ux) + cj * (sx[q] - cj * ux)));
      ey[q] = kr * (uy - b * (ci * (qy - ci * uy) + cj * (sy[q] - cj * uy)));
      ez[q] = kr * (uz - b * (ci * (qz - ci * uz) + cj * (sz[q] - cj * uz)));
      // dE/ds_i = -k r l0 Delta c_i l^
      const double w = kr * a * ci;
      wx[q] = w * ux;
      wy[q] = w * uy;
      wz[q] = w * uz;
    }
    double gx = 0, gy = 0, gz = 0, hx = 0, hy = 0, hz = 0;
    for (int q = 0; q < kN; ++q) {  // slot order: independent of the thread count
      gx -= ex[q];
      gy -= ey[q];
      gz -= ez[q];
      hx -= wx[q];
      hy -= wy[q];
      hz -= wz[q];
    }
    const double t = hx * qx + hy * qy + hz * qz;  // tangent to the sphere at s_i
    double* gxc = grad_x + 3 * std::size_t(c);
    double* gsc = grad_s + 3 * std::size_t(c);
    gxc[0] = gx;
    gxc[1] = gy;
    gxc[2] = gz;
    gsc[0] = hx - t * qx;
    gsc[1] = hy - t * qy;
    gsc[2] = hz - t * qz;
  }
}

}  // namespace

void fast_energy_gradient(const SlotTable& slots, const State& state, Points& grad_x,
                          Points& grad_s) {
  const auto n = static_cast<Index>(slots.neighbour.size() / kSlotsPadded);
  grad_x.resize(n, 3);
  grad_s.resize(n, 3);
  const double* P = state.positions.data();
  const double* S = state.orientations.data();
  tbb::parallel_for(tbb::blocked_range<Index>(0, n, 512), [&](const tbb::blocked_range<Index>& r) {
    gradient_of_cells(slots, P, S, r.begin(), r.end(), grad_x.data(), grad_s.data());
  });
}

void fast_energy_gradient(const Model& model, const State& state, Points& grad_x, Points& grad_s) {
  fast_energy_gradient(make_slot_table(model.lattice), state, grad_x, grad_s);
}

namespace {

struct Sums {
  double power = 0.0;  // F . v
  double f2 = 0.0;     // |F|^2
  double v2 = 0.0;     // |v|^2
  double fmax2 = 0.0;  // max over cells of |F_i|^2 (position and orientation separately)
};

}  // namespace

RelaxResult relax(const Model& model, State& state, const RelaxOptions& options,
                  Progress& progress) {
  return relax(model, make_slot_table(model.lattice), state, options, progress);
}

RelaxResult relax(const Model& model, const SlotTable& slots, State& state,
                  const RelaxOptions& options, Progress& progress) {
  if (!(options.max_iterations > 0)) {
    throw InvalidInput("relax max_iterations = " + std::to_string(options.max_iterations) +
                       ": must be > 0");
  }
  if (!(options.energy_tolerance >= 0.0) || !std::isfinite(options.energy_tolerance)) {
    throw InvalidInput("relax energy_tolerance = " + std::to_string(options.energy_tolerance) +
                       ": must be a finite number >= 0");
  }
  if (!(options.force_tolerance > 0.0) || !std::isfinite(options.force_tolerance)) {
    throw InvalidInput("relax force_tolerance = " + std::to_string(options.force_tolerance) +
                       ": must be a positive finite number");
  }
  validate_state(model.lattice, state);
  const Lattice& L = model.lattice;
  const auto n = static_cast<Index>(L.cells());
  const double l0 = L.l0;
  const double time_unit = 1.0 / std::sqrt(L.kappa_nn);
  const double dt_max = kDtMax * time_unit;
  const double tol = options.force_tolerance * L.kappa_nn * l0;

  if (slots.neighbour.size() != L.cells() * std::size_t(kSlotsPadded)) {
    throw InvalidInput("relax: the slot table holds " +
                       std::to_string(slots.neighbour.size() / kSlotsPadded) +
                       " cells, the lattice " + std::to_string(L.cells()));
  }
  Points gx(n, 3), gs(n, 3);                                // dE/dx, dE/ds (tangent)
  Points vx = Points::Zero(n, 3), vu = Points::Zero(n, 3);  // velocities of x and u = l0 s
  const Index chunks = (n + kChunk - 1) / kChunk;
  std::vector<Sums> partial(static_cast<std::size_t>(chunks));

  double dt = kDtStart * time_unit;
  double alpha = kAlphaStart;
  int steps_since_reset = 0;
  double last_energy = 0.0;  // at the last multiple of 256 steps
  RelaxResult result;

  auto for_chunks = [&](auto&& body) {
    tbb::parallel_for(Index{0}, chunks, [&](Index ch) {
      const Index lo = ch * kChunk, hi = std::min(n, lo + kChunk);
      body(ch, lo, hi);
    });
  };

  for (int it = 0; it < options.max_iterations; ++it) {
    if (progress.cancelled()) throw Cancelled("relaxation cancelled");
    fast_energy_gradient(slots, state, gx, gs);
    // Forces F = -grad: on x for movable cells, on u = l0 s (dE/du = dE/ds / l0).
    for_chunks([&](Index ch, Index lo, Index hi) {
      Sums s;
      for (Index c = lo; c < hi; ++c) {
        const bool move_x = options.positions && !L.fixed[std::size_t(c)];
        if (move_x) {
          const Vec3 f = -gx.row(c).transpose();
          const Vec3 v = vx.row(c).transpose();
          s.power += f.dot(v);
          s.f2 += f.squaredNorm();
          s.v2 += v.squaredNorm();
          s.fmax2 = std::max(s.fmax2, f.squaredNorm());
        }
        if (options.orientations) {
          const Vec3 f = -gs.row(c).transpose() / l0;
          const Vec3 v = vu.row(c).transpose();
          s.power += f.dot(v);
          s.f2 += f.squaredNorm();
          s.v2 += v.squaredNorm();
          s.fmax2 = std::max(s.fmax2, f.squaredNorm());
        }
      }
      partial[std::size_t(ch)] = s;
    });
    Sums tot;
    for (const Sums& s : partial) {
      tot.power += s.power;
      tot.f2 += s.f2;
      tot.v2 += s.v2;
      tot.fmax2 = std::max(tot.fmax2, s.fmax2);
    }
    result.iterations = it;
    if (std::sqrt(tot.fmax2) < tol) {
      result.converged = true;
      break;
    }
    if (!std::isfinite(tot.f2)) break;  // cannot happen for a finite state; never loop on NaN
    // FIRE: uphill (P <= 0) stops the motion and shortens the step; downhill lengthens it and
    // steers v towards F.
    double mix_v = 1.0, mix_f = 0.0;
    if (tot.power > 0.0) {
      mix_v = 1.0 - alpha;
      mix_f = tot.f2 > 0.0 ? alpha * std::sqrt(tot.v2 / tot.f2) : 0.0;
      if (++steps_since_reset > kNMin) {
        dt = std::min(dt * kFInc, dt_max);
        alpha *= kFAlpha;
      }
    } else {
      mix_v = 0.0;
      dt *= kFDec;
      alpha = kAlphaStart;
      steps_since_reset = 0;
    }
    // Semi-implicit Euler step with the FIRE velocity mixing; per cell, so independent of the
    // thread count.
    for_chunks([&](Index, Index lo, Index hi) {
      for (Index c = lo; c < hi; ++c) {
        if (options.positions && !L.fixed[std::size_t(c)]) {
          const Vec3 f = -gx.row(c).transpose();
          Vec3 v = mix_v * vx.row(c).transpose() + mix_f * f;
          v += dt * f;
          const Vec3 x = state.positions.row(c).transpose();
          const Vec3 x_new = x + dt * v;
          if (model.working_area.inside(x) && !model.working_area.inside(x_new)) {
            vx.row(c).setZero();  // the wall stops the cell
          } else {
            state.positions.row(c) = x_new.transpose();
            vx.row(c) = v.transpose();
          }
        }
        if (options.orientations) {
          const Vec3 f = -gs.row(c).transpose() / l0;
          Vec3 v = mix_v * vu.row(c).transpose() + mix_f * f;
          v += dt * f;
          const Vec3 u = l0 * state.orientations.row(c).transpose() + dt * v;
          const Vec3 s = u.normalized();
          state.orientations.row(c) = s.transpose();
          vu.row(c) = (v - v.dot(s) * s).transpose();
        }
      }
    });
    result.iterations = it + 1;
    if (it % 256 == 0) {
      ProgressReport r;
      r.stage = "relax";
      r.fraction = double(it) / double(options.max_iterations);
      r.energy = total_energy(model, state);
      progress.report(r);
      // energy_parts sums in fixed chunks, so this test is the same for any thread count.
      if (it > 0 && options.energy_tolerance > 0.0 &&
          last_energy - r.energy <= options.energy_tolerance * std::abs(r.energy)) {
        result.settled = true;
        break;
      }
      last_energy = r.energy;
    }
  }
  result.energy = total_energy(model, state);
  return result;
}

}  // namespace condor
