#include "core/relaxer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/energy.h"
#include "core/error.h"
#include "core/relax_lbfgs.h"
#include "core/sweep.h"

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

}  // namespace

void fast_energy_gradient(const SlotTable& slots, const State& state, Points& grad_x,
                          Points& grad_s) {
  SweepWorkspace workspace;
  kernel_energy_gradient(slots, state, workspace, grad_x, grad_s);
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
  if (!(options.lbfgs_history >= 1)) {
    throw InvalidInput("relax lbfgs_history = " + std::to_string(options.lbfgs_history) +
                       ": must be >= 1");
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
  if (options.method == RelaxMethod::lbfgs)
    return relax_lbfgs(model, slots, state, options, progress);
  Points gx(n, 3), gs(n, 3);  // dE/dx, dE/ds (tangent)
  SweepWorkspace workspace;   // the gradient kernel's packed rows, reused by every step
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
    kernel_energy_gradient(slots, state, workspace, gx, gs);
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
          Vec3 x_taken = x_new;
          if (model.working_area.inside(x) && !model.working_area.inside(x_new)) {
            // The cell slides along the wall, which stops the velocity across it.
            x_taken = step_along_walls(model.working_area, x, x_new);
            for (int a = 0; a < 3; ++a) {
              if (x_taken[a] == x[a]) v[a] = 0.0;
            }
          }
          state.positions.row(c) = x_taken.transpose();
          vx.row(c) = v.transpose();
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
