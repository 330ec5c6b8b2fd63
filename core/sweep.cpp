#include "core/sweep.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/rng.h"

namespace condor {
namespace {

constexpr int kSlots = kMaxNeighbours;  // stride of the lattice's neighbour table
// Slots of a gathered neighbourhood (core/slot_table.h): 18 springs padded to 20 (empty slots
// have k = 0 and add an exact 0), so the per-spring loops are whole AVX2 vectors or SSE2 pairs.
constexpr int kPadded = kSlotsPadded;
constexpr double kTinyLength = 1e-300;  // µm; far below any length a state can have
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

// s' = normalise(s + a w), a the angular variate times the range and w uniform in the unit ball:
// both angles of the paper's update at once, in a frame that has no pole. Large Cauchy steps
// make s' a uniformly random direction.
inline Vec3 orientation_step(Rng& rng, Proposal p, double range, const Vec3& s) {
  const double a = range * variate(rng, p);
  Vec3 w;
  for (;;) {  // three 21-bit coordinates per draw: plenty for a proposal direction
    const std::uint64_t u = rng.next_u64();
    constexpr double kScale = 0x1.0p-20;  // maps [0, 2^21) onto [0, 2)
    w = Vec3(double(u & 0x1fffff) * kScale - 1.0, double((u >> 21) & 0x1fffff) * kScale - 1.0,
             double((u >> 42) & 0x1fffff) * kScale - 1.0);
    if (w.squaredNorm() < 1.0) break;
  }
  const Vec3 t = s + a * w;
  const double norm = t.norm();
  return norm > 0.0 ? Vec3(t / norm) : s;
}

// A cell's springs, gathered into flat arrays once per visit so that its trials run on
// contiguous data. Empty slots have k = 0 and contribute exactly 0.
struct Neighbourhood {
  alignas(64) double x[kPadded], y[kPadded], z[kPadded];
  alignas(64) double sx[kPadded], sy[kPadded], sz[kPadded];
  alignas(64) double l0[kPadded];
  alignas(64) double half_k[kPadded];    // kappa_ij / 2
  alignas(64) double half_l0d[kPadded];  // l0_ij Delta_ij / 2
};

// What does not depend on the cell's own orientation, for its current position. With
// l^ = l / |l| and c = l^ . s, spring_energy's residual is
//   r = |l| - l_u = (|l| - l0 + l0 Delta/2 (2 - c_j^2)) - (l0 Delta / 2) c_i^2 = a - b c_i^2,
// so an orientation-only trial costs a dot product per spring and no sqrt.
struct SpringCache {
  alignas(64) double hx[kPadded], hy[kPadded], hz[kPadded];  // l^
  alignas(64) double a[kPadded];
};

struct Constants {
  double k_nn, k_nnn, l_nn, l_nnn;
};

Constants constants_of(const Lattice& L) {
  return {L.stiffness(SpringKind::nearest), L.stiffness(SpringKind::next_nearest),
          L.rest_length(SpringKind::nearest), L.rest_length(SpringKind::next_nearest)};
}

[[gnu::always_inline]] inline void gather(const SlotTable& T, const State& st, Index c,
                                          Neighbourhood& nb) {
  const std::size_t base = std::size_t(c) * kSlotsPadded;
  const Index* neighbour = T.neighbour.data() + base;
  const std::uint8_t* kind = T.kind.data() + base;
  const double* P = st.positions.data();
  const double* S = st.orientations.data();
  for (int n = 0; n < kPadded; ++n) {
    const auto j = std::size_t(neighbour[n]);
    const int k = kind[n];
    nb.x[n] = P[3 * j];
    nb.y[n] = P[3 * j + 1];
    nb.z[n] = P[3 * j + 2];
    nb.sx[n] = S[3 * j];
    nb.sy[n] = S[3 * j + 1];
    nb.sz[n] = S[3 * j + 2];
    nb.l0[n] = T.rest_length[k];
    nb.half_k[n] = T.half_k[k];
    nb.half_l0d[n] = T.half_l0_delta[k];
  }
  if (!T.uniform()) {
    const double* delta = T.delta.data() + base;
    for (int n = 0; n < kPadded; ++n) nb.half_l0d[n] = 0.5 * nb.l0[n] * delta[n];
  }
}

// Local energy from the cache for the cell's orientation q: the penalty `start` plus the springs.
// Equal to cell_energy_at (core/energy.h) to rounding (~1e-16 relative per spring).
[[gnu::always_inline]] inline double energy_from_cache(const Neighbourhood& __restrict nb,
                                                       const SpringCache& __restrict sc,
                                                       const Vec3& q, double start) {
  const double qx = q.x(), qy = q.y(), qz = q.z();
  // Two partial sums (even and odd slots) so the loop vectorises; the order is fixed, so the
  // result does not depend on anything but the inputs.
  double s0 = 0.0, s1 = 0.0;
  for (int n = 0; n < kPadded; n += 2) {
    const double c0 = sc.hx[n] * qx + sc.hy[n] * qy + sc.hz[n] * qz;
    const double c1 = sc.hx[n + 1] * qx + sc.hy[n + 1] * qy + sc.hz[n + 1] * qz;
    const double r0 = sc.a[n] - nb.half_l0d[n] * (c0 * c0);
    const double r1 = sc.a[n + 1] - nb.half_l0d[n + 1] * (c1 * c1);
    s0 += nb.half_k[n] * (r0 * r0);
    s1 += nb.half_k[n + 1] * (r1 * r1);
  }
  return start + (s0 + s1);
}

[[gnu::always_inline]] inline void fill_cache(const Neighbourhood& __restrict nb, const Vec3& x,
                                              SpringCache& __restrict sc) {
  const double px = x.x(), py = x.y(), pz = x.z();
  for (int n = 0; n < kPadded; ++n) {
    const double lx = nb.x[n] - px, ly = nb.y[n] - py, lz = nb.z[n] - pz;
    const double len = std::sqrt(lx * lx + ly * ly + lz * lz);
    // Branch-free 1/|l| (so the loop vectorises): for any |l| above 1e-284 µm adding 1e-300 is
    // exact, and at |l| = 0, l = 0 gives c_i = c_j = 0 as in spring_energy.
    const double inv = 1.0 / (len + kTinyLength);
    const double hx = lx * inv, hy = ly * inv, hz = lz * inv;
    const double cj = hx * nb.sx[n] + hy * nb.sy[n] + hz * nb.sz[n];
    sc.hx[n] = hx;
    sc.hy[n] = hy;
    sc.hz[n] = hz;
    sc.a[n] = (len - nb.l0[n]) + nb.half_l0d[n] * (2.0 - cj * cj);
  }
}

struct Kernel {
  const Lattice& L;
  const SlotTable& T;
  const WorkingAreaMask& mask;
  double penalty;
  const SweepParams& p;

  double pen(const Vec3& x) const { return mask.inside(x) ? 0.0 : penalty; }

  // Visit one cell: its trials in the fixed order position, orientation, both. Always inlined,
  // so that each clone of visit_cells compiles it for its own instruction set.
  [[gnu::always_inline]] inline void visit(State& st, Index c, SweepStats& stats) const {
    Neighbourhood nb;
    SpringCache cache_a, cache_b;
    SpringCache* cur = &cache_a;
    SpringCache* tmp = &cache_b;
    gather(T, st, c, nb);
    double* xp = st.positions.data() + 3 * std::size_t(c);
    double* sp = st.orientations.data() + 3 * std::size_t(c);
    Vec3 x(xp[0], xp[1], xp[2]);
    Vec3 s(sp[0], sp[1], sp[2]);
    fill_cache(nb, x, *cur);
    double pen_x = pen(x);
    double e = energy_from_cache(nb, *cur, s, pen_x);
    Rng rng(p.seed, stream_id(p.sweep, std::uint64_t(c)));
    const bool fixed = L.fixed[std::size_t(c)] != 0;
    const int n_pos = fixed ? 0 : p.trials[0];
    const int n_ori = fixed ? p.trials[1] + p.trials[2] : p.trials[1];
    const int n_both = fixed ? 0 : p.trials[2];

    for (int t = 0; t < n_pos; ++t) {
      const double scale = pick_scale(rng, p.three_scales);
      const Vec3 x_new =
          x + position_step(rng, p.proposal, scale * p.position_range, p.max_position_step);
      const double pen_new = pen(x_new);
      fill_cache(nb, x_new, *tmp);
      const double e_new = energy_from_cache(nb, *tmp, s, pen_new);
      ++stats.trials[kMovePosition];
      if (metropolis_accept(e_new - e, p.eta, e_new > e ? rng.uniform() : 0.0)) {
        x = x_new;
        pen_x = pen_new;
        e = e_new;
        std::swap(cur, tmp);
        ++stats.accepted[kMovePosition];
      }
    }
    for (int t = 0; t < n_ori; ++t) {
      const double scale = pick_scale(rng, p.three_scales);
      const Vec3 s_new = orientation_step(rng, p.proposal, scale * p.orientation_range, s);
      const double e_new = energy_from_cache(nb, *cur, s_new, pen_x);
      ++stats.trials[kMoveOrientation];
      if (metropolis_accept(e_new - e, p.eta, e_new > e ? rng.uniform() : 0.0)) {
        s = s_new;
        e = e_new;
        ++stats.accepted[kMoveOrientation];
      }
    }
    for (int t = 0; t < n_both; ++t) {
      const double scale = pick_scale(rng, p.three_scales);
      const Vec3 x_new =
          x + position_step(rng, p.proposal, scale * p.position_range, p.max_position_step);
      const Vec3 s_new = orientation_step(rng, p.proposal, scale * p.orientation_range, s);
      const double pen_new = pen(x_new);
      fill_cache(nb, x_new, *tmp);
      const double e_new = energy_from_cache(nb, *tmp, s_new, pen_new);
      ++stats.trials[kMoveBoth];
      if (metropolis_accept(e_new - e, p.eta, e_new > e ? rng.uniform() : 0.0)) {
        x = x_new;
        s = s_new;
        pen_x = pen_new;
        e = e_new;
        std::swap(cur, tmp);
        ++stats.accepted[kMoveBoth];
      }
    }
    xp[0] = x.x();
    xp[1] = x.y();
    xp[2] = x.z();
    sp[0] = s.x();
    sp[1] = s.y();
    sp[2] = s.z();
  }
};

// The kernel for a run of cells, cloned for AVX2 (4 doubles per vector) and for baseline x86-64
// (SSE2), the clone picked once at load time from the CPU (GCC/Clang function multiversioning),
// so a portable build still uses AVX2 where it exists. Neither clone enables FMA, so no
// multiply-add is contracted, and vectorisation never reorders a sum (no -ffast-math): both
// clones round every operation identically and the results are bit-identical across machines.
#if defined(__x86_64__) && !defined(__AVX2__)
[[gnu::target_clones("avx2", "default")]]
#endif
void visit_cells(const Kernel& kernel, State& st, const Index* cells, std::size_t count,
                 SweepStats& stats) {
  for (std::size_t i = 0; i < count; ++i) kernel.visit(st, cells[i], stats);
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
  Neighbourhood nb;
  SpringCache cur, tmp;
  for (std::size_t i = 0; i < samples; ++i) {
    const auto c = Index(i * n / samples);
    gather(plan.slots, state, c, nb);
    const Vec3 x = state.positions.row(c).transpose();
    const Vec3 s = state.orientations.row(c).transpose();
    fill_cache(nb, x, cur);
    const double pen_x = kernel.pen(x);
    const double e = energy_from_cache(nb, cur, s, pen_x);
    Rng rng(params.seed ^ kSampleSalt, std::uint64_t(c));
    const double scale = pick_scale(rng, params.three_scales);
    const Vec3 s_new = orientation_step(rng, params.proposal, scale * params.orientation_range, s);
    out.push_back(energy_from_cache(nb, cur, s_new, pen_x) - e);
    if (L.fixed[std::size_t(c)]) continue;
    const Vec3 x_new = x + position_step(rng, params.proposal, scale * params.position_range,
                                         params.max_position_step);
    fill_cache(nb, x_new, tmp);
    const double pen_new = kernel.pen(x_new);
    out.push_back(energy_from_cache(nb, tmp, s, pen_new) - e);
    out.push_back(energy_from_cache(nb, tmp, s_new, pen_new) - e);
  }
  return out;
}

double kernel_energy_change(const AnnealPlan& plan, const State& state, Index cell, const Vec3& x,
                            const Vec3& s) {
  const Model& m = *plan.model;
  const Lattice& L = m.lattice;
  const SweepParams params;
  const Kernel kernel{L, plan.slots, m.working_area, m.penalty, params};
  Neighbourhood nb;
  SpringCache cur, tmp;
  gather(plan.slots, state, cell, nb);
  const Vec3 x0 = state.positions.row(cell).transpose();
  const Vec3 s0 = state.orientations.row(cell).transpose();
  fill_cache(nb, x0, cur);
  const double pen0 = kernel.pen(x0);
  const double e0 = energy_from_cache(nb, cur, s0, pen0);
  if (x == x0) return energy_from_cache(nb, cur, s, pen0) - e0;
  fill_cache(nb, x, tmp);
  return energy_from_cache(nb, tmp, s, kernel.pen(x)) - e0;
}

}  // namespace condor
