#include "core/sweep.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/lanes.h"
#include "core/rng.h"

// Lane vectors pass by value only between always-inlined functions (core/lanes.h), so GCC's
// note that their ABI differs between ISA levels does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace condor {
namespace {

constexpr int kSlots = kMaxNeighbours;  // stride of the lattice's neighbour table
// The lane kernel vectorises across cells, not slots, so it loops over the kMaxNeighbours slots a
// cell can fill; slots 18 and 19 are always padding (an exact 0 in every sum).
constexpr int kLaneSlots = kMaxNeighbours;
static_assert(kLaneSlots % 2 == 0 && kLaneSlots <= kSlotsPadded);
constexpr double kTinyLength = 1e-300;  // µm; far below any length a state can have
using lanes::Doubles;
using lanes::kWidth;
using lanes::load;
using lanes::Masks;
using lanes::Rngs;
using lanes::store;
using lanes::Words;
#define CONDOR_SWEEP_INLINE [[gnu::always_inline]] inline
// Salts that separate the random streams of the sweep kernel, group moves and samples.
constexpr std::uint64_t kGroupSalt = 0x67726f75702d6d76ULL;
constexpr std::uint64_t kSampleSalt = 0x73616d706c652d64ULL;

std::uint64_t stream_id(std::uint64_t sweep, std::uint64_t item) {
  return (sweep << 32) ^ item;
}

// Two uniform variates in [0, 1) with 32 bits each from one draw: enough for a proposal (the
// Metropolis test takes 53 bits, Rng::uniform).
inline std::pair<double, double> two_uniforms(Rng& rng) {
  const std::uint64_t u = rng.next_u64();
  return {double(u >> 32) * 0x1.0p-32, double(u & 0xffffffffULL) * 0x1.0p-32};
}

// Standard Cauchy variate tan(pi (u - 1/2)), drawn as the ratio a / b of a point uniform in the
// unit disc (same distribution, no trigonometry).
inline double cauchy(Rng& rng) {
  for (;;) {
    const auto [u, v] = two_uniforms(rng);
    const double a = 2.0 * u - 1.0, b = 2.0 * v - 1.0;
    if (a * a + b * b < 1.0 && b != 0.0) return a / b;
  }
}

inline double variate(Rng& rng, Proposal p) {
  if (p == Proposal::cauchy) return cauchy(rng);
  return rng.uniform() - 0.5;
}

inline double pick_scale(Rng& rng, bool three_scales) {
  if (!three_scales) return 1.0;
  const std::uint64_t k = ((rng.next_u64() >> 32) * 3) >> 32;  // 0, 1, 2 equally likely
  return k == 0 ? 1.0 : (k == 1 ? 0.1 : 0.01);
}

// One component of a position change, redrawn while beyond `cap` (0 = no cap). The loop ends
// fast: check_params requires cap >= range / 4, so a draw is within the cap with probability
// >= (2 / pi) atan(1 / 4) = 0.16 (Cauchy) or >= 1/2 (step).
inline double position_component(Rng& rng, Proposal p, double range, double cap) {
  for (;;) {
    const double d = range * variate(rng, p);
    if (!(cap > 0.0) || std::abs(d) <= cap) return d;
  }
}

inline Vec3 position_step(Rng& rng, Proposal p, double range, double cap) {
  const double a = position_component(rng, p, range, cap);
  const double b = position_component(rng, p, range, cap);
  const double c = position_component(rng, p, range, cap);
  return Vec3(a, b, c);
}

struct Constants {
  double k_nn, k_nnn, l_nn, l_nnn;
};

Constants constants_of(const Lattice& L) {
  return {L.stiffness(SpringKind::nearest), L.stiffness(SpringKind::next_nearest),
          L.rest_length(SpringKind::nearest), L.rest_length(SpringKind::next_nearest)};
}

// The springs of kWidth cells, one cell per lane, gathered once per visit so that their trials
// run on contiguous data: [slot][lane]. Empty slots have k = 0 and contribute exactly 0.
struct LaneNeighbourhood {
  alignas(64) double x[kLaneSlots][kWidth], y[kLaneSlots][kWidth], z[kLaneSlots][kWidth];
  alignas(64) double sx[kLaneSlots][kWidth], sy[kLaneSlots][kWidth], sz[kLaneSlots][kWidth];
  alignas(64) double l0[kLaneSlots][kWidth];
  alignas(64) double half_k[kLaneSlots][kWidth];      // kappa_ij / 2
  alignas(64) double half_l0d[kLaneSlots][kWidth];    // l0_ij Delta_ij / 2
  alignas(64) std::int64_t kind[kLaneSlots][kWidth];  // kSlotNearest, ...
};

// What does not depend on a cell's own orientation, for its current position. With
// l^ = l / |l| and c = l^ . s, spring_energy's residual is
//   r = |l| - l_u = (|l| - l0 + l0 Delta/2 (2 - c_j^2)) - (l0 Delta / 2) c_i^2 = a - b c_i^2,
// so an orientation-only trial costs a dot product per spring and no sqrt.
struct LaneCache {
  alignas(64) double hx[kLaneSlots][kWidth], hy[kLaneSlots][kWidth], hz[kLaneSlots][kWidth];  // l^
  alignas(64) double a[kLaneSlots][kWidth];
};

struct LanePoints {
  Doubles x, y, z;
};

CONDOR_SWEEP_INLINE LanePoints select(Masks m, const LanePoints& a, const LanePoints& b) {
  return {lanes::select(m, a.x, b.x), lanes::select(m, a.y, b.y), lanes::select(m, a.z, b.z)};
}

// Lane l of p <- the point (x, y, z) at v.
CONDOR_SWEEP_INLINE void set_lane(LanePoints& p, int l, const double* v) {
  p.x[l] = v[0];
  p.y[l] = v[1];
  p.z[l] = v[2];
}

// Lane l of x and s <- cell c's position and orientation.
CONDOR_SWEEP_INLINE void load_cell(const State& st, Index c, int l, LanePoints& x, LanePoints& s) {
  set_lane(x, l, st.positions.data() + 3 * std::size_t(c));
  set_lane(s, l, st.orientations.data() + 3 * std::size_t(c));
}

// Lane l <- cell c's neighbourhood: positions and orientations of its neighbours, and its slot
// kinds (finish_gather turns them into the per-slot constants).
CONDOR_SWEEP_INLINE void gather(const SlotTable& T, const State& st, Index c, int l,
                                LaneNeighbourhood& nb) {
  const std::size_t base = std::size_t(c) * kSlotsPadded;
  const Index* neighbour = T.neighbour.data() + base;
  const std::uint8_t* kind = T.kind.data() + base;
  const double* P = st.positions.data();
  const double* S = st.orientations.data();
  for (int n = 0; n < kLaneSlots; ++n) {
    const auto j = std::size_t(neighbour[n]);
    nb.x[n][l] = P[3 * j];
    nb.y[n][l] = P[3 * j + 1];
    nb.z[n][l] = P[3 * j + 2];
    nb.sx[n][l] = S[3 * j];
    nb.sy[n][l] = S[3 * j + 1];
    nb.sz[n][l] = S[3 * j + 2];
    nb.kind[n][l] = kind[n];
  }
  if (!T.uniform()) {
    const double* delta = T.delta.data() + base;
    for (int n = 0; n < kLaneSlots; ++n) nb.half_l0d[n][l] = delta[n];  // finish_gather scales
  }
}

// v[kind] per lane, for a per-kind constant of the slot table.
CONDOR_SWEEP_INLINE Doubles by_kind(Masks nearest, Masks next_nearest, const double* v) {
  return lanes::select(nearest, lanes::broadcast(v[kSlotNearest]),
                       lanes::select(next_nearest, lanes::broadcast(v[kSlotNextNearest]),
                                     lanes::broadcast(v[kSlotEmpty])));
}

// The per-slot constants of all lanes from their kinds, a vector at a time.
CONDOR_SWEEP_INLINE void finish_gather(const SlotTable& T, LaneNeighbourhood& nb) {
  using Signed = std::int64_t __attribute__((vector_size(8 * kWidth)));
  for (int n = 0; n < kLaneSlots; ++n) {
    Signed kind;
    std::memcpy(&kind, nb.kind[n], sizeof kind);
    const Masks nearest = kind == kSlotNearest, next_nearest = kind == kSlotNextNearest;
    const Doubles l0 = by_kind(nearest, next_nearest, T.rest_length);
    store(nb.l0[n], l0);
    store(nb.half_k[n], by_kind(nearest, next_nearest, T.half_k));
    store(nb.half_l0d[n], T.uniform() ? by_kind(nearest, next_nearest, T.half_l0_delta)
                                      : 0.5 * l0 * load(nb.half_l0d[n]));
  }
}

CONDOR_SWEEP_INLINE Doubles lane_sqrt(Doubles v) {
  Doubles r;
  for (int l = 0; l < kWidth; ++l) r[l] = __builtin_sqrt(v[l]);
  return r;
}

// Local energies from the cache for orientations q: the penalties `start` plus the springs, in
// slot order (two partial sums, even and odd slots, for a shorter dependency chain). Equal to
// cell_energy_at (core/energy.h) to rounding (~1e-16 relative per spring).
CONDOR_SWEEP_INLINE Doubles energy_from_cache(const LaneNeighbourhood& __restrict nb,
                                              const LaneCache& __restrict sc, const LanePoints& q,
                                              Doubles start) {
  Doubles even = lanes::broadcast(0.0), odd = even;
  for (int n = 0; n < kLaneSlots; n += 2) {
    const Doubles c0 = load(sc.hx[n]) * q.x + load(sc.hy[n]) * q.y + load(sc.hz[n]) * q.z;
    const Doubles c1 =
        load(sc.hx[n + 1]) * q.x + load(sc.hy[n + 1]) * q.y + load(sc.hz[n + 1]) * q.z;
    const Doubles r0 = load(sc.a[n]) - load(nb.half_l0d[n]) * (c0 * c0);
    const Doubles r1 = load(sc.a[n + 1]) - load(nb.half_l0d[n + 1]) * (c1 * c1);
    even += load(nb.half_k[n]) * (r0 * r0);
    odd += load(nb.half_k[n + 1]) * (r1 * r1);
  }
  return start + (even + odd);
}

CONDOR_SWEEP_INLINE void fill_cache(const LaneNeighbourhood& __restrict nb, const LanePoints& x,
                                    LaneCache& __restrict sc) {
  for (int n = 0; n < kLaneSlots; ++n) {
    const Doubles lx = load(nb.x[n]) - x.x, ly = load(nb.y[n]) - x.y, lz = load(nb.z[n]) - x.z;
    const Doubles len = lane_sqrt(lx * lx + ly * ly + lz * lz);
    // Branch-free 1/|l|: for any |l| above 1e-284 µm adding 1e-300 is exact, and at |l| = 0,
    // l = 0 gives c_i = c_j = 0 as in spring_energy.
    const Doubles inv = 1.0 / (len + kTinyLength);
    const Doubles hx = lx * inv, hy = ly * inv, hz = lz * inv;
    const Doubles cj = hx * load(nb.sx[n]) + hy * load(nb.sy[n]) + hz * load(nb.sz[n]);
    store(sc.hx[n], hx);
    store(sc.hy[n], hy);
    store(sc.hz[n], hz);
    store(sc.a[n], (len - load(nb.l0[n])) + load(nb.half_l0d[n]) * (2.0 - cj * cj));
  }
}

// cur[slot] <- m ? trial[slot] : cur[slot], after the lanes of m took their trial position.
CONDOR_SWEEP_INLINE void keep_trial_cache(Masks m, const LaneCache& __restrict trial,
                                          LaneCache& __restrict cur) {
  for (int n = 0; n < kLaneSlots; ++n) {
    store(cur.hx[n], lanes::select(m, load(trial.hx[n]), load(cur.hx[n])));
    store(cur.hy[n], lanes::select(m, load(trial.hy[n]), load(cur.hy[n])));
    store(cur.hz[n], lanes::select(m, load(trial.hz[n]), load(cur.hz[n])));
    store(cur.a[n], lanes::select(m, load(trial.a[n]), load(cur.a[n])));
  }
}

// The proposals of core/sweep.h, eight lanes at a time, each lane from its own stream. They are
// drawn by inverse CDF rather than by rejection, so no lane waits for another: a position
// component is r tan(pi (u - 1/2)) (Cauchy) or r (u - 1/2) (step), truncated to |d| <= cap by
// drawing u from the matching sub-interval (the same distribution as redrawing beyond the cap).

// Lane ranges for the three scales {r, r/10, r/100} (or r alone).
struct ScaledRanges {
  double range[3];
  double cauchy_fraction[3];  // (2 / pi) atan(cap / range): the part of (0, 1) that maps inside
  double step_half[3];        // min(cap, range / 2): the half-width of the truncated step
};

ScaledRanges scaled_ranges(double range, double cap) {
  ScaledRanges s{};
  const double scale[3] = {1.0, 0.1, 0.01};
  for (int k = 0; k < 3; ++k) {
    s.range[k] = scale[k] * range;
    const bool capped = cap > 0.0 && s.range[k] > 0.0;
    s.cauchy_fraction[k] = capped ? 2.0 / std::numbers::pi * std::atan(cap / s.range[k]) : 1.0;
    s.step_half[k] = capped ? std::min(cap, 0.5 * s.range[k]) : 0.5 * s.range[k];
  }
  return s;
}

// A lane's scale index 0, 1, 2 (equally likely, from the high 32 bits of a draw), as masks.
struct LaneScales {
  Masks first, second;  // index 0, index 1; neither: index 2
  CONDOR_SWEEP_INLINE Doubles pick(const double v[3]) const {
    return lanes::select(first, lanes::broadcast(v[0]),
                         lanes::select(second, lanes::broadcast(v[1]), lanes::broadcast(v[2])));
  }
};

CONDOR_SWEEP_INLINE LaneScales scales_of(Words draw, bool three_scales) {
  if (!three_scales) return {Masks(lanes::broadcast(0.0) == 0.0), Masks{}};
  const Words k = ((draw >> 32) * 3) >> 32;
  return {Masks(k == 0), Masks(k == 1)};
}

// One position component from a uniform u in (0, 1), for the lanes' scales.
CONDOR_SWEEP_INLINE Doubles position_component(Doubles u, Proposal p, const ScaledRanges& r,
                                               const LaneScales& k, double cap) {
  const Doubles v = u - 0.5;  // exact, in (-1/2, 1/2)
  if (p == Proposal::step) return 2.0 * k.pick(r.step_half) * v;
  const Doubles d = k.pick(r.range) * lanes::tan_pi(v * k.pick(r.cauchy_fraction));
  if (!(cap > 0.0)) return d;
  // tan's rounding could step a hair past the cap; the clamp keeps d odd in v.
  const Doubles c = lanes::broadcast(cap);
  return lanes::select(d > c, c, lanes::select(d < -c, -c, d));
}

// The angular variate a of an orientation move from a uniform u in (0, 1).
CONDOR_SWEEP_INLINE Doubles angular_step(Doubles u, Proposal p, const ScaledRanges& r,
                                         const LaneScales& k) {
  const Doubles v = u - 0.5;
  if (p == Proposal::step) return k.pick(r.range) * v;
  return k.pick(r.range) * lanes::tan_pi(v);
}

// A direction uniform on the unit sphere (Marsaglia 1972: (u, v) uniform in the unit disc,
// S = u^2 + v^2, w = (2u sqrt(1 - S), 2v sqrt(1 - S), 1 - 2S)), two candidates per round, so
// that a lane repeats with probability (1 - pi/4)^2 = 4.6%.
CONDOR_SWEEP_INLINE LanePoints unit_direction(Rngs& rng, Masks m) {
  LanePoints w{lanes::broadcast(0.0), lanes::broadcast(0.0), lanes::broadcast(1.0)};
  Masks need = m;
  while (lanes::any(need)) {
    Doubles u1, v1, u2, v2;
    lanes::split_uniforms(rng.next(need), u1, v1);
    lanes::split_uniforms(rng.next(need), u2, v2);
    u1 = 2.0 * u1 - 1.0, v1 = 2.0 * v1 - 1.0, u2 = 2.0 * u2 - 1.0, v2 = 2.0 * v2 - 1.0;
    const Doubles s1 = u1 * u1 + v1 * v1, s2 = u2 * u2 + v2 * v2;
    const Masks ok1 = s1 < 1.0, ok2 = s2 < 1.0;
    const Doubles u = lanes::select(ok1, u1, u2), v = lanes::select(ok1, v1, v2);
    const Doubles sq = lanes::select(ok1, s1, s2);
    const Doubles f = 2.0 * lane_sqrt(lanes::select(ok1 | ok2, 1.0 - sq, lanes::broadcast(0.0)));
    const Masks done = need & (ok1 | ok2);
    w = select(done, LanePoints{f * u, f * v, 1.0 - 2.0 * sq}, w);
    need &= ~done;
  }
  return w;
}

// s' = normalise(s + a w), w uniform on the unit sphere: both angles of the paper's update at
// once, in a frame that has no pole, and symmetric (the density of s' depends only on its angle
// to s). Large Cauchy steps make s' a uniformly random direction.
CONDOR_SWEEP_INLINE LanePoints turned(const LanePoints& s, Doubles a, const LanePoints& w) {
  const LanePoints t{s.x + a * w.x, s.y + a * w.y, s.z + a * w.z};
  const Doubles norm = lane_sqrt(t.x * t.x + t.y * t.y + t.z * t.z);
  return select(norm > 0.0, LanePoints{t.x / norm, t.y / norm, t.z / norm}, s);
}

struct Kernel {
  const Lattice& L;
  const SlotTable& T;
  const WorkingAreaMask& mask;
  double penalty;
  const SweepParams& p;
  ScaledRanges position = scaled_ranges(p.position_range, p.max_position_step);
  ScaledRanges orientation = scaled_ranges(p.orientation_range, 0.0);

  // x + d for the lanes of m: the lanes' scales and d_x from one draw, d_y and d_z from another.
  CONDOR_SWEEP_INLINE LanePoints trial_position(Rngs& rng, Masks m, const LanePoints& x,
                                                LaneScales& k) const {
    const Words first = rng.next(m), second = rng.next(m);
    k = scales_of(first, p.three_scales);
    Doubles unused, ux, uy, uz;
    lanes::split_uniforms(first, unused, ux);
    lanes::split_uniforms(second, uy, uz);
    const double cap = p.max_position_step;
    return {x.x + position_component(ux, p.proposal, position, k, cap),
            x.y + position_component(uy, p.proposal, position, k, cap),
            x.z + position_component(uz, p.proposal, position, k, cap)};
  }

  // s turned by an angular step of the lanes' scales k, drawn from the uniform u.
  CONDOR_SWEEP_INLINE LanePoints trial_orientation(Rngs& rng, Masks m, const LanePoints& s,
                                                   Doubles u, const LaneScales& k) const {
    const Doubles a = angular_step(u, p.proposal, orientation, k);
    return turned(s, a, unit_direction(rng, m));
  }

  // The penalty of the lanes of m (0 in the others): WorkingAreaMask::inside, with the voxel
  // index computed for all lanes at once.
  CONDOR_SWEEP_INLINE Doubles pen(const LanePoints& x, Masks m) const {
    Doubles out = lanes::broadcast(0.0);
    if (mask.is_everywhere()) return out;
    using Signed = std::int64_t __attribute__((vector_size(8 * kWidth)));
    const Vec3& o = mask.origin();
    const double inv = mask.inv_voxel();
    const Doubles fx = (x.x - o.x()) * inv, fy = (x.y - o.y()) * inv, fz = (x.z - o.z()) * inv;
    // As in inside(): NaN compares false and lands off the grid.
    const Masks on = m & (fx >= 0.0) & (fy >= 0.0) & (fz >= 0.0) & (fx < double(mask.dims(0))) &
                     (fy < double(mask.dims(1))) & (fz < double(mask.dims(2)));
    const Doubles zero = lanes::broadcast(0.0);
    const Signed i = __builtin_convertvector(lanes::select(on, fx, zero), Signed);
    const Signed j = __builtin_convertvector(lanes::select(on, fy, zero), Signed);
    const Signed k = __builtin_convertvector(lanes::select(on, fz, zero), Signed);
    const Signed bit = (k * std::int64_t(mask.dims(1)) + j) * std::int64_t(mask.dims(0)) + i;
    for (int l = 0; l < kWidth; ++l) {
      if (m[l]) out[l] = on[l] && mask.voxel_inside(std::uint64_t(bit[l])) ? 0.0 : penalty;
    }
    return out;
  }

  // Metropolis for the lanes of m: draws u only for a lane whose energy rises (as the scalar
  // rule), accepts when dE <= 0 or u < exp(-dE / eta). A NaN dE is rejected.
  CONDOR_SWEEP_INLINE Masks accept(Rngs& rng, Masks m, Doubles e_new, Doubles e) const {
    const Doubles de = e_new - e;
    const Masks rises = m & (de > 0.0);
    const Doubles u = rng.uniform(rises);
    const Doubles boltzmann = lanes::exp_nonpositive(-de / p.eta);
    return m & ((de <= 0.0) | (rises & (u < boltzmann)));
  }

  // Visit up to kWidth cells of one colour at once, one per lane, each with its trials in the
  // fixed order position, orientation, both. The cells share no spring, so each lane's result
  // is that of a visit of its cell alone; lanes from `count` on are idle.
  CONDOR_SWEEP_INLINE void visit(State& st, const Index* cells, int count,
                                 SweepStats& stats) const {
    LaneNeighbourhood nb;
    LaneCache cur, trial;
    LanePoints x, s;
    Rngs rng;
    Masks movable{}, all{};
    for (int l = 0; l < kWidth; ++l) {
      const Index c = cells[l < count ? l : 0];  // an idle lane repeats lane 0, never written
      gather(T, st, c, l, nb);
      load_cell(st, c, l, x, s);
      rng.state[l] = Rng(p.seed, stream_id(p.sweep, std::uint64_t(c))).state();
      all[l] = l < count ? -1 : 0;
      movable[l] = all[l] & (L.fixed[std::size_t(c)] != 0 ? 0 : -1);
    }
    const Masks fixed = all & ~movable;
    finish_gather(T, nb);
    fill_cache(nb, x, cur);
    Doubles pen_x = pen(x, all);
    Doubles e = energy_from_cache(nb, cur, s, pen_x);

    // A position trial of the movable lanes, with `turn` also an orientation change (a "both"
    // trial): one scale for both changes.
    const auto position_trial = [&](bool turn, int kind) __attribute__((always_inline)) {
      LaneScales k;
      const LanePoints x_new = trial_position(rng, movable, x, k);
      LanePoints s_new = s;
      if (turn) {
        Doubles unused, u;
        lanes::split_uniforms(rng.next(movable), unused, u);
        s_new = trial_orientation(rng, movable, s, u, k);
      }
      const Doubles pen_new = pen(x_new, movable);
      fill_cache(nb, x_new, trial);
      const Doubles e_new = energy_from_cache(nb, trial, s_new, pen_new);
      const Masks ok = accept(rng, movable, e_new, e);
      stats.trials[std::size_t(kind)] += std::uint64_t(lanes::count(movable));
      stats.accepted[std::size_t(kind)] += std::uint64_t(lanes::count(ok));
      x = select(ok, x_new, x);
      s = select(ok, s_new, s);
      pen_x = lanes::select(ok, pen_new, pen_x);
      e = lanes::select(ok, e_new, e);
      keep_trial_cache(ok, trial, cur);
    };
    for (int t = 0; t < p.trials[0] && lanes::any(movable); ++t)
      position_trial(false, kMovePosition);
    // Orientation trials: a movable cell's own, and a fixed cell's instead of its both trials.
    for (int t = 0; t < p.trials[1] + p.trials[2]; ++t) {
      const Masks m = t < p.trials[1] ? all : fixed;
      if (!lanes::any(m)) break;
      const Words draw = rng.next(m);
      const LaneScales k = scales_of(draw, p.three_scales);
      Doubles unused, u;
      lanes::split_uniforms(draw, unused, u);
      const LanePoints s_new = trial_orientation(rng, m, s, u, k);
      const Doubles e_new = energy_from_cache(nb, cur, s_new, pen_x);
      const Masks ok = accept(rng, m, e_new, e);
      stats.trials[kMoveOrientation] += std::uint64_t(lanes::count(m));
      stats.accepted[kMoveOrientation] += std::uint64_t(lanes::count(ok));
      s = select(ok, s_new, s);
      e = lanes::select(ok, e_new, e);
    }
    for (int t = 0; t < p.trials[2] && lanes::any(movable); ++t) position_trial(true, kMoveBoth);
    for (int l = 0; l < count; ++l) {
      const std::size_t i = 3 * std::size_t(cells[l]);
      st.positions.data()[i] = x.x[l];
      st.positions.data()[i + 1] = x.y[l];
      st.positions.data()[i + 2] = x.z[l];
      st.orientations.data()[i] = s.x[l];
      st.orientations.data()[i + 1] = s.y[l];
      st.orientations.data()[i + 2] = s.z[l];
    }
  }
};

// The kernel for a run of cells, eight at a time (Kernel::visit), cloned for AVX-512 (one
// register per lane vector), AVX2 (two) and baseline x86-64 (SSE2, four), the clone picked once at
// load time from the CPU (GCC/Clang function multiversioning), so a portable build still uses the
// widest vectors the machine has. The build disables multiply-add contraction and lane code never
// mixes lanes or reorders a sum, so all clones round every operation identically: results are
// bit-identical across instruction sets, as far as libm (atan of the per-sweep constants, exp of
// group moves) rounds alike on the machines compared (core/lanes.h).
#if defined(__x86_64__) && !defined(__AVX2__)
[[gnu::target_clones("arch=x86-64-v4", "avx2", "default")]]
#endif
void visit_cells(const Kernel& kernel, State& st, const Index* cells, std::size_t count,
                 SweepStats& stats) {
  for (std::size_t i = 0; i < count; i += kWidth) {
    kernel.visit(st, cells + i, int(std::min<std::size_t>(kWidth, count - i)), stats);
  }
}

void check_params(const SweepParams& p) {
  if (!(p.eta > 0.0) || !std::isfinite(p.eta)) {
    throw InvalidInput("anneal eta = " + std::to_string(p.eta) + ": must be a positive number");
  }
  if (!(p.position_range >= 0.0) || !(p.orientation_range >= 0.0)) {
    throw InvalidInput("anneal ranges must be >= 0 (position " + std::to_string(p.position_range) +
                       " µm, orientation " + std::to_string(p.orientation_range) + " rad)");
  }
  // A cap below range / 4 would make the redraw loop of position_component slow.
  if (!(p.max_position_step >= 0.0) ||
      (p.max_position_step > 0.0 && !(p.max_position_step >= 0.25 * p.position_range))) {
    throw InvalidInput("anneal max_position_step = " + std::to_string(p.max_position_step) +
                       " µm: must be 0 (unbounded) or >= position_range / 4 (" +
                       std::to_string(p.position_range) + " / 4)");
  }
  for (int t : p.trials) {
    if (t < 0) throw InvalidInput("anneal trials per cell must be >= 0, got " + std::to_string(t));
  }
}

double ratio(std::uint64_t a, std::uint64_t b) {
  return b > 0 ? double(a) / double(b) : 0.0;
}

inline double spring_energy_flat(double k, double l0, double d, const double* xi, const double* xj,
                                 const double* si, const double* sj) {
  const double lx = xj[0] - xi[0], ly = xj[1] - xi[1], lz = xj[2] - xi[2];
  const double len = std::sqrt(lx * lx + ly * ly + lz * lz);
  const double inv = len > 0.0 ? 1.0 / len : 0.0;
  const double ci = (lx * si[0] + ly * si[1] + lz * si[2]) * inv;
  const double cj = (lx * sj[0] + ly * sj[1] + lz * sj[2]) * inv;
  const double r = len - l0 * (1.0 - 0.5 * d * (2.0 - ci * ci - cj * cj));
  return 0.5 * k * r * r;
}

}  // namespace

double SweepStats::acceptance() const {
  return ratio(total_accepted(), total_trials());
}
double SweepStats::position_acceptance() const {
  return ratio(accepted[kMovePosition] + accepted[kMoveBoth],
               trials[kMovePosition] + trials[kMoveBoth]);
}
double SweepStats::orientation_acceptance() const {
  return ratio(accepted[kMoveOrientation], trials[kMoveOrientation]);
}
SweepStats& SweepStats::operator+=(const SweepStats& o) {
  for (int i = 0; i < 3; ++i) {
    trials[std::size_t(i)] += o.trials[std::size_t(i)];
    accepted[std::size_t(i)] += o.accepted[std::size_t(i)];
  }
  return *this;
}

AnnealPlan make_anneal_plan(const Model& model) {
  const Lattice& L = model.lattice;
  AnnealPlan plan;
  plan.model = &model;
  plan.slots = make_slot_table(L);
  for (std::size_t c = 0; c < L.cells(); ++c) {
    CONDOR_CHECK(L.colour[c] < kColours);
    plan.colour_cells[L.colour[c]].push_back(Index(c));
    plan.movable_cells += L.fixed[c] ? 0 : 1;
  }
  for (std::size_t s = 0; s < L.springs(); ++s) {
    CONDOR_CHECK_MSG(L.colour[std::size_t(L.spring_i[s])] != L.colour[std::size_t(L.spring_j[s])],
                     "spring " << s << " joins two cells of colour "
                               << int(L.colour[std::size_t(L.spring_i[s])]));
  }
  return plan;
}

SweepStats sweep(const AnnealPlan& plan, State& state, const SweepParams& params) {
  check_params(params);
  const Model& m = *plan.model;
  const Kernel kernel{m.lattice, plan.slots, m.working_area, m.penalty, params};
  SweepStats total;
  for (const auto& cells : plan.colour_cells) {
    total += tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, cells.size(), 256), SweepStats{},
        [&](const tbb::blocked_range<std::size_t>& r, SweepStats s) {
          visit_cells(kernel, state, cells.data() + r.begin(), r.size(), s);
          return s;
        },
        [](SweepStats a, const SweepStats& b) { return a += b; });
  }
  return total;
}

SweepStats group_sweep(const AnnealPlan& plan, State& state, const SweepParams& params,
                       std::size_t groups) {
  check_params(params);
  const Model& m = *plan.model;
  const Lattice& L = m.lattice;
  const Constants kc = constants_of(L);
  const std::uint64_t n = L.cells();
  SweepStats stats;
  double* P = state.positions.data();
  const double* S = state.orientations.data();
  auto pen = [&](const double* x) {
    return m.working_area.inside(Vec3(x[0], x[1], x[2])) ? 0.0 : m.penalty;
  };
  std::array<Index, 1 + 12> members{};
  std::array<std::array<double, 3>, 1 + 12> moved{};
  for (std::size_t g = 0; g < groups; ++g) {
    Rng rng(params.seed ^ kGroupSalt, stream_id(params.sweep, g));
    const auto centre = Index((rng.next_u64() >> 11) % n);
    int count = 0;
    bool any_fixed = L.fixed[std::size_t(centre)] != 0;
    members[std::size_t(count++)] = centre;
    const std::size_t base = std::size_t(centre) * kSlots;
    for (int k = 0; k < L.neighbour_count[std::size_t(centre)]; ++k) {
      const auto sp = std::size_t(L.neighbour_spring[base + std::size_t(k)]);
      if (L.kind[sp] != SpringKind::nearest) continue;
      const Index j = L.neighbour[base + std::size_t(k)];
      any_fixed = any_fixed || L.fixed[std::size_t(j)] != 0;
      members[std::size_t(count++)] = j;
    }
    if (any_fixed) continue;
    const double scale = pick_scale(rng, params.three_scales);
    const Vec3 d = position_step(rng, params.proposal, scale * params.position_range,
                                 params.max_position_step);
    auto in_group = [&](Index j) {
      for (int q = 0; q < count; ++q)
        if (members[std::size_t(q)] == j) return true;
      return false;
    };
    double de = 0.0;
    for (int q = 0; q < count; ++q) {
      const auto c = std::size_t(members[std::size_t(q)]);
      const double* x = P + 3 * c;
      auto& xn = moved[std::size_t(q)];
      xn = {x[0] + d.x(), x[1] + d.y(), x[2] + d.z()};
      de += pen(xn.data()) - pen(x);
      const std::size_t b = c * kSlots;
      for (int k = 0; k < L.neighbour_count[c]; ++k) {
        const Index j = L.neighbour[b + std::size_t(k)];
        if (in_group(j)) continue;  // rigid inside the group: unchanged
        const auto sp = std::size_t(L.neighbour_spring[b + std::size_t(k)]);
        const bool nearest = L.kind[sp] == SpringKind::nearest;
        const double kk = nearest ? kc.k_nn : kc.k_nnn, ll = nearest ? kc.l_nn : kc.l_nnn;
        const double* xj = P + 3 * std::size_t(j);
        const double* si = S + 3 * c;
        const double* sj = S + 3 * std::size_t(j);
        de += spring_energy_flat(kk, ll, L.delta[sp], xn.data(), xj, si, sj) -
              spring_energy_flat(kk, ll, L.delta[sp], x, xj, si, sj);
      }
    }
    ++stats.trials[kMovePosition];
    if (metropolis_accept(de, params.eta, de > 0.0 ? rng.uniform() : 0.0)) {
      ++stats.accepted[kMovePosition];
      for (int q = 0; q < count; ++q) {
        double* x = P + 3 * std::size_t(members[std::size_t(q)]);
        for (int a = 0; a < 3; ++a) x[a] = moved[std::size_t(q)][std::size_t(a)];
      }
    }
  }
  return stats;
}

std::vector<double> sample_energy_changes(const AnnealPlan& plan, const State& state,
                                          const SweepParams& params, std::size_t samples) {
  check_params(params);
  const Model& m = *plan.model;
  const Lattice& L = m.lattice;
  const Kernel kernel{L, plan.slots, m.working_area, m.penalty, params};
  const std::size_t n = L.cells();
  samples = std::min(samples, n);
  std::vector<double> out;
  out.reserve(3 * samples);
  LaneNeighbourhood nb;
  LaneCache cur, trial;
  for (std::size_t first = 0; first < samples; first += kWidth) {
    const int count = int(std::min<std::size_t>(kWidth, samples - first));
    Index cells[kWidth];
    LanePoints x, s;
    Rngs rng;
    Masks all{}, movable{};
    for (int l = 0; l < kWidth; ++l) {
      const auto c = Index((first + std::size_t(l < count ? l : 0)) * n / samples);
      cells[l] = c;
      gather(plan.slots, state, c, l, nb);
      load_cell(state, c, l, x, s);
      rng.state[l] = Rng(params.seed ^ kSampleSalt, std::uint64_t(c)).state();
      all[l] = l < count ? -1 : 0;
      movable[l] = all[l] & (L.fixed[std::size_t(c)] != 0 ? 0 : -1);
    }
    finish_gather(plan.slots, nb);
    fill_cache(nb, x, cur);
    const Doubles pen_x = kernel.pen(x, all);
    const Doubles e = energy_from_cache(nb, cur, s, pen_x);
    const Words draw = rng.next(all);
    const LaneScales k = scales_of(draw, params.three_scales);
    Doubles unused, u;
    lanes::split_uniforms(draw, unused, u);
    const LanePoints s_new = kernel.trial_orientation(rng, all, s, u, k);
    const Doubles e_ori = energy_from_cache(nb, cur, s_new, pen_x);
    // The position sample draws a scale of its own, and the both sample pairs that move with the
    // orientation sample's turn, so its two changes can have different scales (a sweep's both
    // trial uses one). The samples only set the initial eta (find_initial_eta).
    LaneScales move_scales;
    const LanePoints x_new = kernel.trial_position(rng, movable, x, move_scales);
    fill_cache(nb, x_new, trial);
    const Doubles pen_new = kernel.pen(x_new, movable);
    const Doubles e_pos = energy_from_cache(nb, trial, s, pen_new);
    const Doubles e_both = energy_from_cache(nb, trial, s_new, pen_new);
    for (int l = 0; l < count; ++l) {
      out.push_back(e_ori[l] - e[l]);
      if (L.fixed[std::size_t(cells[l])]) continue;
      out.push_back(e_pos[l] - e[l]);
      out.push_back(e_both[l] - e[l]);
    }
  }
  return out;
}

double kernel_energy_change(const AnnealPlan& plan, const State& state, Index cell, const Vec3& x,
                            const Vec3& s) {
  const Model& m = *plan.model;
  const SweepParams params;
  const Kernel kernel{m.lattice, plan.slots, m.working_area, m.penalty, params};
  // The cell goes into lane cell mod 8 and other cells, unmoved, into the other lanes, so that a
  // lane mixed up anywhere in the kernel shows in the result.
  const int target = int(cell % kWidth);
  const auto n = std::int64_t(m.lattice.cells());
  LaneNeighbourhood nb;
  LaneCache cur, trial;
  LanePoints x0, s0, x1, s1;
  for (int l = 0; l < kWidth; ++l) {
    const auto c = l == target ? cell : Index((std::int64_t(cell) + 7 * (l + 1)) % n);
    gather(plan.slots, state, c, l, nb);
    load_cell(state, c, l, x0, s0);
  }
  finish_gather(plan.slots, nb);
  x1 = x0;
  s1 = s0;
  set_lane(x1, target, x.data());
  set_lane(s1, target, s.data());
  const Masks all = Masks(lanes::broadcast(0.0) == 0.0);
  fill_cache(nb, x0, cur);
  const Doubles pen0 = kernel.pen(x0, all);
  const Doubles e0 = energy_from_cache(nb, cur, s0, pen0);
  if (x == state.positions.row(cell).transpose()) {
    return (energy_from_cache(nb, cur, s1, pen0) - e0)[target];
  }
  fill_cache(nb, x1, trial);
  return (energy_from_cache(nb, trial, s1, kernel.pen(x1, all)) - e0)[target];
}

}  // namespace condor
