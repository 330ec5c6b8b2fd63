#include "core/relax_lbfgs.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/energy.h"
#include "core/error.h"
#include "core/sweep.h"
#include "core/sweep_kernel.h"

namespace condor {
namespace {

// Armijo's sufficient-decrease constant (Nocedal & Wright, Sec. 3.1: "quite small, say 1e-4").
constexpr double kArmijo = 1e-4;
constexpr int kMaxBacktracks = 40;
// Largest change of one cell's position or u per iteration, × l0: a quasi-Newton step far along
// a soft mode must not carry a cell past its neighbours (the springs would tangle) or swing an
// orientation by more than ~0.1 rad at once.
constexpr double kMaxCellStep = 0.1;
// Before any curvature is known H0 = 1 / (kStiffestMode kappa_NN): the stiffest mode of a bulk
// cell has omega^2 of order 8 kappa_NN (core/relaxer.cpp), so the first step is stable.
constexpr double kStiffestMode = 8.0;
// Iterations between energy-tolerance tests.
constexpr int kSettleWindow = 64;
// Cells per reduction chunk, and elements (three per cell) per chunk of a flat vector: sums are
// taken in fixed chunks, in order, so they do not depend on the thread count.
constexpr std::size_t kCellChunk = 4096;
// Doubles per packed row (core/sweep.h, workspace_rows).
constexpr auto kRowDoubles = std::size_t(sweep_kernel::kRowDoubles);
constexpr std::size_t kChunk = 3 * kCellChunk;

// The variables z = (x_1 .. x_n, u_1 .. u_n) and vectors like them, flat: in double where the
// kernel writes a gradient, in single precision where a vector only shapes the search direction
// (the curvature pairs, the current gradient, the direction). At a million cells each of these is
// 26 MB in single precision; in double, four pairs alone would take 416 MB.
using Flat = std::vector<double>;
using Pair = std::vector<float>;

std::size_t chunks_of(std::size_t size, std::size_t chunk) {
  return (size + chunk - 1) / chunk;
}

// f(lo, hi) for every chunk of [0, size), in parallel.
template <class F>
void for_chunks(std::size_t size, std::size_t chunk, F&& f) {
  tbb::parallel_for(std::size_t{0}, chunks_of(size, chunk), [&](std::size_t ch) {
    const std::size_t lo = ch * chunk;
    f(ch, lo, std::min(size, lo + chunk));
  });
}

// The sum over chunks of f(lo, hi), each chunk in parallel, the partial sums added in order.
template <class F>
double chunked_sum(std::size_t size, std::size_t chunk, std::vector<double>& partial, F&& f) {
  partial.assign(chunks_of(size, chunk), 0.0);
  for_chunks(size, chunk,
             [&](std::size_t ch, std::size_t lo, std::size_t hi) { partial[ch] = f(lo, hi); });
  double s = 0.0;
  for (double p : partial) s += p;
  return s;
}

// The last m pairs (s_k, y_k) = (z_k+1 - z_k, g_k+1 - g_k) and rho_k = 1 / (s_k . y_k), in a ring.
struct History {
  std::vector<Pair> s, y;
  std::vector<double> rho;
  std::size_t count = 0;  // pairs held
  std::size_t next = 0;   // the slot the next pair goes to (the oldest when full)
  // The slot of the k-th newest pair (k = 0: the newest).
  std::size_t slot(std::size_t k) const { return (next + s.size() - 1 - k) % s.size(); }
};

}  // namespace

RelaxResult relax_lbfgs(const Model& model, const SlotTable& slots, State& state,
                        const RelaxOptions& options, Progress& progress) {
  const Lattice& L = model.lattice;
  const std::size_t n = L.cells();
  const std::size_t half = 3 * n;  // positions first, then u
  const std::size_t size = 2 * half;
  const double l0 = L.l0;
  const double tol = options.force_tolerance * L.kappa_nn * l0;
  const double max_step = kMaxCellStep * l0;
  const auto m = static_cast<std::size_t>(options.lbfgs_history);
  if (n == 0) {  // nothing to move (and no chunk to take a maximum over)
    RelaxResult none;
    none.converged = true;
    none.energy = total_energy(model, state);
    return none;
  }

  SweepWorkspace workspace;
  std::vector<double> partial, cell_energy(n);
  Flat g_trial(size);  // the kernel's gradient of the trial state
  Pair g(size), d(size);
  History h;
  h.s.assign(m, Pair(size));
  h.y.assign(m, Pair(size));
  h.rho.assign(m, 0.0);

  // E and g = dE/dz of the state in `rows` in one kernel pass: dE/dx of movable cells,
  // dE/du = (tangent dE/ds) / l0. `outside` cells pay the penalty P (piecewise constant: no
  // gradient). The rows hold the current state at first and every trial state after it.
  kernel_energy_gradient(slots, state, workspace, g_trial.data(), g_trial.data() + half,
                         cell_energy.data());
  double* const rows = workspace_rows(workspace, n);  // the same storage: same size
  auto evaluate = [&](std::size_t outside, Flat& grad, bool run_kernel) {
    if (run_kernel) {
      kernel_energy_gradient_of_rows(slots, rows, grad.data(), grad.data() + half,
                                     cell_energy.data());
    }
    const double elastic = chunked_sum(n, kCellChunk, partial, [&](std::size_t lo, std::size_t hi) {
      double e = 0.0;
      for (std::size_t c = lo; c < hi; ++c) {
        e += cell_energy[c];
        const double keep_x = options.positions && !L.fixed[c] ? 1.0 : 0.0;
        const double u_scale = options.orientations ? 1.0 / l0 : 0.0;
        for (std::size_t a = 0; a < 3; ++a) {
          grad[3 * c + a] *= keep_x;
          grad[half + 3 * c + a] *= u_scale;
        }
      }
      return e;
    });
    return elastic + model.penalty * double(outside);
  };
  // The largest per-cell norm of v's position parts and of its u parts (a maximum: the same for
  // any split into chunks).
  std::vector<double> chunk_max;
  auto max_cell_norm = [&](const auto& v) {
    chunk_max.assign(chunks_of(size, kChunk), 0.0);
    for_chunks(size, kChunk, [&](std::size_t ch, std::size_t lo, std::size_t hi) {
      double worst = 0.0;
      for (std::size_t i = lo; i < hi; i += 3) {
        const double a = double(v[i]), b = double(v[i + 1]), c = double(v[i + 2]);
        worst = std::max(worst, a * a + b * b + c * c);
      }
      chunk_max[ch] = worst;
    });
    return std::sqrt(*std::max_element(chunk_max.begin(), chunk_max.end()));
  };
  auto dot = [&](const auto& a, const auto& b) {
    return chunked_sum(size, kChunk, partial, [&](std::size_t lo, std::size_t hi) {
      double s = 0.0;
      for (std::size_t i = lo; i < hi; ++i) s += double(a[i]) * double(b[i]);
      return s;
    });
  };
  // q = a q + b v, then w . q (0 if w is null): one pass per step of the two-loop recursion.
  auto update_dot = [&](Pair& q, double a, double b, const Pair* v, const Pair* w) {
    return chunked_sum(size, kChunk, partial, [&](std::size_t lo, std::size_t hi) {
      double s = 0.0;
      for (std::size_t i = lo; i < hi; ++i) {
        q[i] = float(a * double(q[i]) + (v != nullptr ? b * double((*v)[i]) : 0.0));
        if (w != nullptr) s += double((*w)[i]) * double(q[i]);
      }
      return s;
    });
  };

  // d = -H g by the two-loop recursion (Nocedal & Wright, Algorithm 7.4), H0 = gamma I with
  // gamma = s.y / y.y of the newest pair (their eq. 7.20).
  std::vector<double> alpha(m);
  auto direction = [&]() {
    if (h.count == 0) {
      const double gamma0 = 1.0 / (kStiffestMode * L.kappa_nn);
      for_chunks(size, kChunk, [&](std::size_t, std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i) d[i] = float(-gamma0 * double(g[i]));
      });
      return;
    }
    for_chunks(size, kChunk, [&](std::size_t, std::size_t lo, std::size_t hi) {
      std::copy(g.begin() + std::ptrdiff_t(lo), g.begin() + std::ptrdiff_t(hi),
                d.begin() + std::ptrdiff_t(lo));
    });
    double s_dot = dot(h.s[h.slot(0)], d);
    for (std::size_t k = 0; k < h.count; ++k) {
      const std::size_t i = h.slot(k);
      alpha[k] = h.rho[i] * s_dot;
      const Pair* next = k + 1 < h.count ? &h.s[h.slot(k + 1)] : nullptr;
      s_dot = update_dot(d, 1.0, -alpha[k], &h.y[i], next);
    }
    const std::size_t newest = h.slot(0);
    const double gamma = 1.0 / (h.rho[newest] * dot(h.y[newest], h.y[newest]));
    const std::size_t oldest = h.slot(h.count - 1);
    double y_dot = update_dot(d, gamma, 0.0, nullptr, &h.y[oldest]);
    for (std::size_t k = h.count; k-- > 0;) {
      const std::size_t i = h.slot(k);
      const double beta = h.rho[i] * y_dot;
      const Pair* next = k > 0 ? &h.y[h.slot(k - 1)] : nullptr;
      y_dot = update_dot(d, 1.0, alpha[k] - beta, &h.s[i], next);
    }
    update_dot(d, -1.0, 0.0, nullptr, nullptr);
  };

  // The trial state state + t d into the rows, except that a cell that would leave the working
  // area slides along its walls (step_along_walls); the change actually made (u = l0 s) goes to
  // the history slot of the next pair. Returns the number of trial cells outside the working area.
  std::vector<std::size_t> outside_of_chunk;
  auto take_step = [&](double t, Pair& step) {
    outside_of_chunk.assign(chunks_of(n, kCellChunk), 0);
    for_chunks(n, kCellChunk, [&](std::size_t ch, std::size_t lo, std::size_t hi) {
      std::size_t outside = 0;
      for (std::size_t c = lo; c < hi; ++c) {
        const auto r = Index(c);
        const Vec3 x = state.positions.row(r).transpose();
        const Vec3 dx(static_cast<double>(d[3 * c]), static_cast<double>(d[3 * c + 1]),
                      static_cast<double>(d[3 * c + 2]));
        const Vec3 x_new = x + t * dx;
        const bool was_inside = model.working_area.inside(x);
        const bool now_inside = model.working_area.inside(x_new);
        const Vec3 x_taken =
            was_inside && !now_inside ? step_along_walls(model.working_area, x, x_new) : x_new;
        outside += was_inside || now_inside ? 0 : 1;
        const Vec3 s = state.orientations.row(r).transpose();
        const Vec3 du(static_cast<double>(d[half + 3 * c]),
                      static_cast<double>(d[half + 3 * c + 1]),
                      static_cast<double>(d[half + 3 * c + 2]));
        const Vec3 s_new = (l0 * s + t * du).normalized();
        double* row = rows + kRowDoubles * c;
        for (std::size_t a = 0; a < 3; ++a) {
          row[a] = x_taken[Index(a)];
          row[3 + a] = s_new[Index(a)];
        }
        for (std::size_t a = 0; a < 3; ++a) {
          step[3 * c + a] = float(x_taken[Index(a)] - x[Index(a)]);
          step[half + 3 * c + a] = float(l0 * (s_new[Index(a)] - s[Index(a)]));
        }
      }
      outside_of_chunk[ch] = outside;
    });
    std::size_t outside = 0;
    for (std::size_t o : outside_of_chunk) outside += o;
    return outside;
  };

  // g (single precision) from the kernel's gradient (double), once the pair is made.
  auto keep_gradient = [&]() {
    for_chunks(size, kChunk, [&](std::size_t, std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i) g[i] = float(g_trial[i]);
    });
  };

  RelaxResult result;
  double energy = evaluate(energy_parts(model, state).cells_outside, g_trial, false);
  keep_gradient();
  double last_energy = energy;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (progress.cancelled()) throw Cancelled("relaxation cancelled");
    result.iterations = it;
    if (max_cell_norm(g) < tol) {
      result.converged = true;
      break;
    }
    if (it % kSettleWindow == 0) {
      ProgressReport r;
      r.stage = "relax";
      r.fraction = double(it) / double(options.max_iterations);
      r.energy = energy;
      progress.report(r);
      if (it > 0 && options.energy_tolerance > 0.0 &&
          last_energy - energy <= options.energy_tolerance * std::abs(energy)) {
        result.settled = true;
        break;
      }
      last_energy = energy;
    }
    direction();
    if (!(dot(g, d) < 0.0)) {  // not a descent direction: forget the curvature model
      h.count = 0;
      direction();
    }
    // The step and the gradient change go to the oldest slot, which the direction no longer needs.
    Pair& step = h.s[h.next];
    const double longest = max_cell_norm(d);
    double t = longest > max_step ? max_step / longest : 1.0;
    bool accepted = false;
    double trial_energy = energy;
    for (int b = 0; b < kMaxBacktracks && !accepted; ++b, t *= 0.5) {
      const std::size_t outside = take_step(t, step);
      trial_energy = evaluate(outside, g_trial, true);
      // Armijo on the step actually taken (blocked cells change it), and strictly downhill.
      const double slope = std::min(0.0, dot(g, step));
      accepted = std::isfinite(trial_energy) && trial_energy < energy &&
                 trial_energy <= energy + kArmijo * slope;
    }
    if (h.count == m) --h.count;  // the oldest pair's slot now holds the step
    if (!accepted) {
      if (h.count > 0) {  // the curvature model misled the search: retry from steepest descent
        h.count = 0;
        continue;
      }
      break;  // no downhill step at rounding level: a minimum as far as doubles can tell
    }
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t c) {
      const double* row = rows + kRowDoubles * c;
      for (Index a = 0; a < 3; ++a) {
        state.positions(Index(c), a) = row[a];
        state.orientations(Index(c), a) = row[3 + a];
      }
    });
    energy = trial_energy;
    Pair& change = h.y[h.next];
    for_chunks(size, kChunk, [&](std::size_t, std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i) change[i] = float(g_trial[i] - double(g[i]));
    });
    const double sy = dot(step, change);
    if (sy > 0.0) {  // keep only pairs of positive curvature, so H stays positive definite
      h.rho[h.next] = 1.0 / sy;
      h.next = (h.next + 1) % m;
      h.count = std::min(h.count + 1, m);
    }
    keep_gradient();
    result.iterations = it + 1;
  }
  result.energy = total_energy(model, state);
  return result;
}

}  // namespace condor
