#include "core/relax_lbfgs.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/cell_block_preconditioner.h"
#include "core/energy.h"
#include "core/energy_settle_rule.h"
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
// cell has omega^2 of order 8 kappa_NN (core/relax_fire.cpp), so the first step is stable.
constexpr double kStiffestMode = 8.0;
// The cell-block preconditioner (core/cell_block_preconditioner.h): its difference step, × l0,
// and the least eigenvalue it keeps, × each block's largest. A floor of 0.1 relaxed the coarse
// preview fastest of 1e-3, 1e-2 and 0.1 (docs/performance-log.md).
constexpr double kBlockStep = 1e-3;
constexpr double kBlockFloor = 0.1;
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

// The largest squared norm of the triples (v[i], v[i+1], v[i+2]) that start in [lo, hi) at lo,
// lo + 3, ...: a cell's position or u part when lo is a multiple of 3.
template <class T>
double chunk_max_cell_norm2(const T* v, std::size_t lo, std::size_t hi) {
  double worst = 0.0;
  for (std::size_t i = lo; i < hi; i += 3) {
    const double a = double(v[i]), b = double(v[i + 1]), c = double(v[i + 2]);
    worst = std::max(worst, a * a + b * b + c * c);
  }
  return worst;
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

// The last m pairs (s_k, y_k) = (z_k+1 - z_k, g_k+1 - g_k), rho_k = 1 / (s_k . y_k) and y_k . y_k,
// in a ring.
struct History {
  std::vector<Pair> s, y;
  std::vector<double> rho, yy;
  std::size_t count = 0;  // pairs held
  std::size_t next = 0;   // the slot the next pair goes to (the oldest when full)
  // The slot of the k-th newest pair (k = 0: the newest).
  std::size_t slot(std::size_t k) const { return (next + s.size() - 1 - k) % s.size(); }
};

// L-BFGS on one state, one object per relaxation: the steps of an iteration are its methods
// (direction, line_search with take_step and evaluate, accept, and the convergence tests in run).
class LbfgsMinimizer {
 public:
  LbfgsMinimizer(const Model& model, const SlotTable& slots, State& state,
                 const RelaxOptions& options);
  RelaxResult run(Progress& progress);

 private:
  double evaluate(std::size_t outside, bool run_kernel);
  template <class V>
  double max_cell_norm(const V& v);
  template <class A, class B>
  double dot(const A& a, const B& b);
  double update_dot(Pair& q, double a, double b, const Pair* v, const Pair* w);
  void steepest_descent();
  void direction();
  std::size_t take_step(double t, Pair& step);
  bool line_search(double& trial_energy);
  void accept(double trial_energy);
  void keep_gradient();
  void mark_inside();

  const Model& model_;
  const Lattice& lattice_;
  const SlotTable& slots_;
  State& state_;
  const RelaxOptions& options_;
  const std::size_t n_;     // cells
  const std::size_t half_;  // 3 n: positions first, then u
  const std::size_t size_;  // 2 half
  const double l0_;
  const std::size_t m_;  // pairs kept
  SweepWorkspace workspace_;
  double* rows_ = nullptr;  // the workspace's packed rows: the current state, then each trial
  std::vector<double> partial_, yy_of_chunk_, cell_energy_, chunk_max_, alpha_;
  std::vector<std::size_t> outside_of_chunk_;
  // Per cell, whether the current state's / the trial state's position is in the working area,
  // so that a trial step looks up the mask once per cell, for where the cell goes.
  std::vector<std::uint8_t> inside_, trial_inside_;
  double gradient_max_ = 0.0;       // max_cell_norm(g_), kept by keep_gradient and accept
  double direction_max_ = 0.0;      // max_cell_norm(d_), kept by direction
  double slope_ = 0.0;              // g_ . d_, kept by direction
  Flat g_trial_;                    // the kernel's gradient of the trial state
  Pair g_, d_;                      // the gradient of the current state, the search direction
  CellBlockPreconditioner blocks_;  // H0 when options.lbfgs_block_interval > 0
  Pair scratch_;                    // B^-1 y of the newest pair
  History h_;
  double energy_ = 0.0;  // E of the current state
};

LbfgsMinimizer::LbfgsMinimizer(const Model& model, const SlotTable& slots, State& state,
                               const RelaxOptions& options)
    : model_(model),
      lattice_(model.lattice),
      slots_(slots),
      state_(state),
      options_(options),
      n_(model.lattice.cells()),
      half_(3 * n_),
      size_(2 * half_),
      l0_(model.lattice.l0),
      m_(static_cast<std::size_t>(options.lbfgs_history)),
      cell_energy_(n_),
      alpha_(m_),
      g_trial_(size_),
      g_(size_),
      d_(size_) {
  h_.s.assign(m_, Pair(size_));
  h_.y.assign(m_, Pair(size_));
  h_.rho.assign(m_, 0.0);
  h_.yy.assign(m_, 0.0);
  inside_.resize(n_);
  trial_inside_.resize(n_);
}

// E and g = dE/dz of the state in the rows into g_trial_, in one kernel pass if run_kernel: dE/dx
// of movable cells, dE/du = (tangent dE/ds) / l0. `outside` cells pay the penalty P (piecewise
// constant: no gradient).
double LbfgsMinimizer::evaluate(std::size_t outside, bool run_kernel) {
  Flat& grad = g_trial_;
  if (run_kernel) {
    kernel_energy_gradient_of_rows(slots_, rows_, grad.data(), grad.data() + half_,
                                   cell_energy_.data());
  }
  const double elastic = chunked_sum(n_, kCellChunk, partial_, [&](std::size_t lo, std::size_t hi) {
    double e = 0.0;
    for (std::size_t c = lo; c < hi; ++c) {
      e += cell_energy_[c];
      const double keep_x = options_.positions && !lattice_.fixed[c] ? 1.0 : 0.0;
      const double u_scale = options_.orientations ? 1.0 / l0_ : 0.0;
      for (std::size_t a = 0; a < 3; ++a) {
        grad[3 * c + a] *= keep_x;
        grad[half_ + 3 * c + a] *= u_scale;
      }
    }
    return e;
  });
  return elastic + model_.penalty * double(outside);
}

// The largest per-cell norm of v's position parts and of its u parts (a maximum: the same for
// any split into chunks).
template <class V>
double LbfgsMinimizer::max_cell_norm(const V& v) {
  chunk_max_.assign(chunks_of(size_, kChunk), 0.0);
  for_chunks(size_, kChunk, [&](std::size_t ch, std::size_t lo, std::size_t hi) {
    chunk_max_[ch] = chunk_max_cell_norm2(v.data(), lo, hi);
  });
  return std::sqrt(*std::max_element(chunk_max_.begin(), chunk_max_.end()));
}

// The sum of a[i] b[i] over [lo, hi) in kLanes interleaved partial sums (element i goes to sum
// (i - lo) % kLanes), added pairwise at the end: the partial sums are independent, so the loop
// runs on vectors and does not wait on one add per element. The order is fixed by lo and hi
// alone, so the result does not depend on the thread count or the instruction set. Floats are
// widened to double exactly, so every product and sum is a double operation as in the scalar
// loop. The vectors are two doubles wide, an SSE2 register of the baseline build that every
// instruction set runs: wider GCC vectors, which SSE2 holds in two registers, were kept on the
// stack between iterations (a store and a load per add).
constexpr std::size_t kLanes = 8;
static_assert(kChunk % kLanes == 0);

using Float2 = float __attribute__((vector_size(8)));
using Double2 = double __attribute__((vector_size(16)));

// Two floats widened to two doubles, and back (rounded to nearest): one SSE2 load and
// conversion each (GCC lowers the generic conversion of a two-float vector to two scalar ones).
Double2 load2(const float* p) {
#if defined(__SSE2__)
  return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
#else
  Float2 f;
  __builtin_memcpy(&f, p, sizeof f);
  return __builtin_convertvector(f, Double2);
#endif
}

void store2(float* p, Double2 v) {
#if defined(__SSE2__)
  _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm_castps_si128(_mm_cvtpd_ps(v)));
#else
  const Float2 f = __builtin_convertvector(v, Float2);
  __builtin_memcpy(p, &f, sizeof f);
#endif
}

double chunk_dot(const float* a, const float* b, std::size_t lo, std::size_t hi) {
  Double2 s0 = {0.0, 0.0}, s1 = s0, s2 = s0, s3 = s0;
  std::size_t i = lo;
  for (; i + kLanes <= hi; i += kLanes) {
    s0 += load2(a + i) * load2(b + i);
    s1 += load2(a + i + 2) * load2(b + i + 2);
    s2 += load2(a + i + 4) * load2(b + i + 4);
    s3 += load2(a + i + 6) * load2(b + i + 6);
  }
  double s[kLanes] = {s0[0], s0[1], s1[0], s1[1], s2[0], s2[1], s3[0], s3[1]};
  for (std::size_t l = 0; i < hi; ++i, ++l) s[l] += double(a[i]) * double(b[i]);
  return ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
}

// q = float(a q + b v) over [lo, hi) (b v left out when v is null).
void chunk_update(float* q, double a, double b, const float* v, std::size_t lo, std::size_t hi) {
  std::size_t i = lo;
  if (v != nullptr) {
    for (; i + 2 <= hi; i += 2) store2(q + i, a * load2(q + i) + b * load2(v + i));
    for (; i < hi; ++i) q[i] = float(a * double(q[i]) + b * double(v[i]));
  } else {
    for (; i + 2 <= hi; i += 2) store2(q + i, a * load2(q + i));
    for (; i < hi; ++i) q[i] = float(a * double(q[i]));
  }
}

// q = float(a q + b v) over [lo, hi) (b v left out without v), then chunk_dot(w, q, lo, hi) of
// the new q, in one pass: the same lanes, the same sums, the same bits as the two calls.
template <bool kWithV>
double chunk_update_dot(float* q, double a, double b, const float* v, const float* w,
                        std::size_t lo, std::size_t hi) {
  const auto updated = [&](std::size_t i) {
    Double2 n = a * load2(q + i);
    if constexpr (kWithV) n += b * load2(v + i);
    store2(q + i, n);
    return load2(q + i);  // the float just stored, widened again
  };
  Double2 s0 = {0.0, 0.0}, s1 = s0, s2 = s0, s3 = s0;
  std::size_t i = lo;
  for (; i + kLanes <= hi; i += kLanes) {
    s0 += load2(w + i) * updated(i);
    s1 += load2(w + i + 2) * updated(i + 2);
    s2 += load2(w + i + 4) * updated(i + 4);
    s3 += load2(w + i + 6) * updated(i + 6);
  }
  double s[kLanes] = {s0[0], s0[1], s1[0], s1[1], s2[0], s2[1], s3[0], s3[1]};
  for (std::size_t l = 0; i < hi; ++i, ++l) {
    double n = a * double(q[i]);
    if constexpr (kWithV) n += b * double(v[i]);
    q[i] = float(n);
    s[l] += double(w[i]) * double(q[i]);
  }
  return ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
}

template <class A, class B>
double LbfgsMinimizer::dot(const A& a, const B& b) {
  return chunked_sum(size_, kChunk, partial_, [&](std::size_t lo, std::size_t hi) {
    return chunk_dot(a.data(), b.data(), lo, hi);
  });
}

// q = a q + b v, then w . q (0 if w is null): one pass per step of the two-loop recursion.
double LbfgsMinimizer::update_dot(Pair& q, double a, double b, const Pair* v, const Pair* w) {
  return chunked_sum(size_, kChunk, partial_, [&](std::size_t lo, std::size_t hi) {
    if (w == nullptr) {
      chunk_update(q.data(), a, b, v != nullptr ? v->data() : nullptr, lo, hi);
      return 0.0;
    }
    return v != nullptr ? chunk_update_dot<true>(q.data(), a, b, v->data(), w->data(), lo, hi)
                        : chunk_update_dot<false>(q.data(), a, b, nullptr, w->data(), lo, hi);
  });
}

// d = -H0 g with H0 = 1 / (kStiffestMode kappa_NN), before any curvature is known.
void LbfgsMinimizer::steepest_descent() {
  if (!blocks_.empty()) {  // d = -B^-1 g
    for_chunks(size_, kChunk, [&](std::size_t, std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i) d_[i] = -g_[i];
    });
    blocks_.apply(d_.data());
    slope_ = dot(g_, d_);
    direction_max_ = max_cell_norm(d_);
    return;
  }
  const double gamma0 = 1.0 / (kStiffestMode * lattice_.kappa_nn);
  for_chunks(size_, kChunk, [&](std::size_t, std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) d_[i] = float(-gamma0 * double(g_[i]));
  });
  slope_ = dot(g_, d_);
  direction_max_ = max_cell_norm(d_);
}

// d = -H g by the two-loop recursion (Nocedal & Wright, Algorithm 7.4), H0 = gamma I with
// gamma = s.y / y.y of the newest pair (their eq. 7.20), or with the cell blocks H0 = gamma B^-1,
// gamma = s.y / y.B^-1 y.
void LbfgsMinimizer::direction() {
  if (h_.count == 0) {
    steepest_descent();
    return;
  }
  const Pair& newest_step = h_.s[h_.slot(0)];
  double s_dot = chunked_sum(size_, kChunk, partial_, [&](std::size_t lo, std::size_t hi) {
    std::copy(g_.begin() + std::ptrdiff_t(lo), g_.begin() + std::ptrdiff_t(hi),
              d_.begin() + std::ptrdiff_t(lo));
    return chunk_dot(newest_step.data(), d_.data(), lo, hi);
  });
  for (std::size_t k = 0; k < h_.count; ++k) {
    const std::size_t i = h_.slot(k);
    alpha_[k] = h_.rho[i] * s_dot;
    const Pair* next = k + 1 < h_.count ? &h_.s[h_.slot(k + 1)] : nullptr;
    s_dot = update_dot(d_, 1.0, -alpha_[k], &h_.y[i], next);
  }
  const std::size_t newest = h_.slot(0);
  double gamma = 1.0 / (h_.rho[newest] * h_.yy[newest]);
  if (!blocks_.empty()) {
    scratch_ = h_.y[newest];
    blocks_.apply(scratch_.data());
    gamma = 1.0 / (h_.rho[newest] * dot(h_.y[newest], scratch_));
    blocks_.apply(d_.data());
  }
  const std::size_t oldest = h_.slot(h_.count - 1);
  double y_dot = update_dot(d_, gamma, 0.0, nullptr, &h_.y[oldest]);
  for (std::size_t k = h_.count; k-- > 0;) {
    const std::size_t i = h_.slot(k);
    const double beta = h_.rho[i] * y_dot;
    const Pair* next = k > 0 ? &h_.y[h_.slot(k - 1)] : nullptr;
    y_dot = update_dot(d_, 1.0, alpha_[k] - beta, &h_.s[i], next);
  }
  // d = -d, with g . d and the largest per-cell norms of d in the same pass.
  chunk_max_.assign(chunks_of(size_, kChunk), 0.0);
  slope_ = chunked_sum(size_, kChunk, partial_, [&](std::size_t lo, std::size_t hi) {
    chunk_update(d_.data(), -1.0, 0.0, nullptr, lo, hi);
    chunk_max_[lo / kChunk] = chunk_max_cell_norm2(d_.data(), lo, hi);
    return chunk_dot(g_.data(), d_.data(), lo, hi);
  });
  direction_max_ = std::sqrt(*std::max_element(chunk_max_.begin(), chunk_max_.end()));
}

// The trial state state + t d into the rows, except that a cell that would leave the working
// area slides along its walls (step_along_walls); the change actually made (u = l0 s) goes to
// `step`. Returns the number of trial cells outside the working area.
std::size_t LbfgsMinimizer::take_step(double t, Pair& step) {
  outside_of_chunk_.assign(chunks_of(n_, kCellChunk), 0);
  const double* positions = state_.positions.data();  // n x 3, row-major
  const double* orientations = state_.orientations.data();
  const WorkingAreaMask& mask = model_.working_area;
  for_chunks(n_, kCellChunk, [&](std::size_t ch, std::size_t lo, std::size_t hi) {
    std::size_t outside = 0;
    for (std::size_t c = lo; c < hi; ++c) {
      // Component by component, in the order of Eigen's x + t dx and normalized() (the sum
      // (v0^2 + v1^2) + v2^2, then v / sqrt), on plain doubles, which stay in registers.
      const double* x = positions + 3 * c;
      const double* s = orientations + 3 * c;
      const float* dx = d_.data() + 3 * c;
      const float* du = d_.data() + half_ + 3 * c;
      const Vec3 x_new(x[0] + t * double(dx[0]), x[1] + t * double(dx[1]),
                       x[2] + t * double(dx[2]));
      const bool was_inside = inside_[c] != 0;
      const bool now_inside = mask.inside(x_new);
      double taken[3] = {x_new[0], x_new[1], x_new[2]};
      if (was_inside && !now_inside) {
        const Vec3 slid = step_along_walls(mask, Vec3(x[0], x[1], x[2]), x_new);
        for (int a = 0; a < 3; ++a) taken[a] = slid[a];
      }
      // A slide along the walls ends inside (step_along_walls), so the trial cell is inside
      // when it was or when it lands there.
      trial_inside_[c] = was_inside || now_inside ? 1 : 0;
      outside += was_inside || now_inside ? 0 : 1;
      double v[3];
      for (int a = 0; a < 3; ++a) v[a] = l0_ * s[a] + t * double(du[a]);
      const double norm2 = (v[0] * v[0] + v[1] * v[1]) + v[2] * v[2];
      if (norm2 > 0.0) {
        const double norm = std::sqrt(norm2);
        for (double& va : v) va = va / norm;
      }
      double* row = rows_ + kRowDoubles * c;
      for (std::size_t a = 0; a < 3; ++a) {
        row[a] = taken[a];
        row[3 + a] = v[a];
        step[3 * c + a] = float(taken[a] - x[a]);
        step[half_ + 3 * c + a] = float(l0_ * (v[a] - s[a]));
      }
    }
    outside_of_chunk_[ch] = outside;
  });
  std::size_t outside = 0;
  for (std::size_t o : outside_of_chunk_) outside += o;
  return outside;
}

// Backtracking along d from the longest step that moves no cell by more than kMaxCellStep l0,
// halving until Armijo's condition holds. The step goes to the history's oldest slot, which the
// direction no longer needs; the trial state stays in the rows and its gradient in g_trial_.
// Returns whether a step was accepted, with its energy in trial_energy.
bool LbfgsMinimizer::line_search(double& trial_energy) {
  Pair& step = h_.s[h_.next];
  const double max_step = kMaxCellStep * l0_;
  const double longest = direction_max_;
  double t = longest > max_step ? max_step / longest : 1.0;
  bool accepted = false;
  trial_energy = energy_;
  for (int b = 0; b < kMaxBacktracks && !accepted; ++b, t *= 0.5) {
    const std::size_t outside = take_step(t, step);
    trial_energy = evaluate(outside, true);
    // Armijo on the step actually taken (blocked cells change it), and strictly downhill.
    const double slope = std::min(0.0, dot(g_, step));
    accepted = std::isfinite(trial_energy) && trial_energy < energy_ &&
               trial_energy <= energy_ + kArmijo * slope;
  }
  return accepted;
}

// The trial state in the rows becomes the state, and its (step, gradient change) the newest
// pair if its curvature is positive (so that H stays positive definite).
void LbfgsMinimizer::accept(double trial_energy) {
  tbb::parallel_for(std::size_t{0}, n_, [&](std::size_t c) {
    const double* row = rows_ + kRowDoubles * c;
    for (Index a = 0; a < 3; ++a) {
      state_.positions(Index(c), a) = row[a];
      state_.orientations(Index(c), a) = row[3 + a];
    }
  });
  inside_.swap(trial_inside_);
  energy_ = trial_energy;
  // One pass: the gradient change, s . y and y . y, then g (single precision) from the kernel's
  // gradient (double) and its largest per-cell norm.
  const Pair& step = h_.s[h_.next];
  Pair& change = h_.y[h_.next];
  const std::size_t chunks = chunks_of(size_, kChunk);
  std::vector<double>& sy_of_chunk = partial_;
  sy_of_chunk.assign(chunks, 0.0);
  yy_of_chunk_.assign(chunks, 0.0);
  chunk_max_.assign(chunks, 0.0);
  for_chunks(size_, kChunk, [&](std::size_t ch, std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) change[i] = float(g_trial_[i] - double(g_[i]));
    sy_of_chunk[ch] = chunk_dot(step.data(), change.data(), lo, hi);
    yy_of_chunk_[ch] = chunk_dot(change.data(), change.data(), lo, hi);
    for (std::size_t i = lo; i < hi; ++i) g_[i] = float(g_trial_[i]);
    chunk_max_[ch] = chunk_max_cell_norm2(g_.data(), lo, hi);
  });
  double sy = 0.0, yy = 0.0;
  for (std::size_t ch = 0; ch < chunks; ++ch) {
    sy += sy_of_chunk[ch];
    yy += yy_of_chunk_[ch];
  }
  gradient_max_ = std::sqrt(*std::max_element(chunk_max_.begin(), chunk_max_.end()));
  if (sy > 0.0) {
    h_.rho[h_.next] = 1.0 / sy;
    h_.yy[h_.next] = yy;
    h_.next = (h_.next + 1) % m_;
    h_.count = std::min(h_.count + 1, m_);
  }
}

// g (single precision) from the kernel's gradient (double), and its largest per-cell norm.
void LbfgsMinimizer::keep_gradient() {
  for_chunks(size_, kChunk, [&](std::size_t, std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) g_[i] = float(g_trial_[i]);
  });
  gradient_max_ = max_cell_norm(g_);
}

// Which cells of the current state are in the working area.
void LbfgsMinimizer::mark_inside() {
  tbb::parallel_for(std::size_t{0}, n_, [&](std::size_t c) {
    inside_[c] = model_.working_area.inside(state_.positions.row(Index(c)).transpose()) ? 1 : 0;
  });
}

RelaxResult LbfgsMinimizer::run(Progress& progress) {
  RelaxResult result;
  if (n_ == 0) {  // nothing to move (and no chunk to take a maximum over)
    result.converged = true;
    result.energy = total_energy(model_, state_);
    return result;
  }
  const double tol = options_.force_tolerance * lattice_.kappa_nn * l0_;
  kernel_energy_gradient(slots_, state_, workspace_, g_trial_.data(), g_trial_.data() + half_,
                         cell_energy_.data());
  rows_ = workspace_rows(workspace_, n_);  // the same storage: same size
  energy_ = evaluate(energy_parts(model_, state_).cells_outside, false);
  keep_gradient();
  mark_inside();
  const int block_interval = options_.lbfgs_block_interval;
  const auto build_blocks = [&] {
    blocks_.build(lattice_, slots_, rows_, options_.positions, options_.orientations,
                  kBlockStep * l0_, kBlockFloor);
  };
  if (block_interval > 0) build_blocks();
  EnergySettleRule settle(kSettleWindow, options_.energy_tolerance, options_.max_iterations,
                          energy_);
  for (int it = 0; it < options_.max_iterations; ++it) {
    if (progress.cancelled()) throw Cancelled("relaxation cancelled");
    result.iterations = it;
    // Convergence: every cell's force below the tolerance, or (every kSettleWindow iterations)
    // the energy settled.
    if (gradient_max_ < tol) {
      result.converged = true;
      break;
    }
    if (settle.due(it) && settle.settled(it, energy_, progress)) {
      result.settled = true;
      break;
    }
    direction();
    if (!(slope_ < 0.0)) {  // not a descent direction: forget the curvature model
      h_.count = 0;
      direction();
    }
    double trial_energy = energy_;
    const bool accepted = line_search(trial_energy);
    if (h_.count == m_) --h_.count;  // the oldest pair's slot now holds the step
    if (!accepted) {
      if (h_.count > 0) {  // the curvature model misled the search: retry from steepest descent
        h_.count = 0;
        continue;
      }
      break;  // no downhill step at rounding level: a minimum as far as doubles can tell
    }
    accept(trial_energy);
    result.iterations = it + 1;
    // The rows hold the accepted state: the blocks are measured again there.
    if (block_interval > 0 && (it + 1) % block_interval == 0) build_blocks();
  }
  result.energy = total_energy(model_, state_);
  return result;
}

}  // namespace

RelaxResult relax_lbfgs(const Model& model, const SlotTable& slots, State& state,
                        const RelaxOptions& options, Progress& progress) {
  return LbfgsMinimizer(model, slots, state, options).run(progress);
}

}  // namespace condor
