#include "core/sweep.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>

#include "core/error.h"
#include "core/rng.h"
#include "core/spring_evaluator.h"
#include "core/sweep_kernel.h"
#include "core/tetrahedron_evaluator.h"

namespace condor {
namespace {

namespace kernel = sweep_kernel;
static_assert(std::is_same_v<Index, kernel::CellIndex>);
static_assert(kernel::kSlotStride == kSlotsPadded && kernel::kSlots == kMaxNeighbours);
static_assert(kSlotNearest == 0 && kSlotNextNearest == 1 && kSlotEmpty == 2);
constexpr int kSlots = kMaxNeighbours;  // stride of the lattice's neighbour table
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

// The paper's three proposal scales: ranges r, r/10 and r/100, equally likely.
constexpr double kScales[3] = {1.0, 0.1, 0.01};

inline double pick_scale(Rng& rng, bool three_scales) {
  if (!three_scales) return kScales[0];
  const std::uint64_t k = ((rng.next_u64() >> 32) * 3) >> 32;  // 0, 1, 2 equally likely
  return kScales[k];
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

constexpr int kRow = kernel::kRowDoubles;

// The state's packed rows (workspace_rows) filled from the state in parallel (a memory-bound
// copy, ~2% of a sweep at 60k cells).
double* packed_rows(const State& state, SweepWorkspace& w) {
  const std::size_t n = std::size_t(state.positions.rows());
  double* rows = workspace_rows(w, n);
  const double* P = state.positions.data();
  const double* S = state.orientations.data();
  const double* p = state.polarisations.size() > 0 ? state.polarisations.data() : nullptr;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t c = r.begin(); c < r.end(); ++c) {
                        double* row = rows + kRow * c;
                        for (int a = 0; a < 3; ++a) {
                          row[a] = P[3 * c + std::size_t(a)];
                          row[3 + a] = S[3 * c + std::size_t(a)];
                        }
                        row[6] = p != nullptr ? p[c] : 0.0;
                        row[7] = 0.0;
                      }
                    });
  return rows;
}

// Lane ranges for the three scales {r, r/10, r/100} (or r alone) of one move kind.
kernel::ScaledRanges scaled_ranges(double range, double cap) {
  kernel::ScaledRanges s{};
  for (int k = 0; k < 3; ++k) {
    s.range[k] = kScales[k] * range;
    const bool capped = cap > 0.0 && s.range[k] > 0.0;
    s.cauchy_fraction[k] = capped ? 2.0 / std::numbers::pi * std::atan(cap / s.range[k]) : 1.0;
    s.step_half[k] = capped ? std::min(cap, 0.5 * s.range[k]) : 0.5 * s.range[k];
  }
  return s;
}

// The kernels this CPU can run, widest first.
std::vector<const kernel::Entry*> runnable_kernels() {
  std::vector<const kernel::Entry*> out;
#if defined(__x86_64__)
  __builtin_cpu_init();
#if defined(__clang__)
  // Clang 14 knows no level names: the features of the levels the compiler emits (every CPU
  // with AVX2, FMA and BMI2 also has the level's LZCNT, MOVBE and F16C).
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                  __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
#else
  const bool v3 = __builtin_cpu_supports("x86-64-v3");
  const bool v4 = __builtin_cpu_supports("x86-64-v4");
#endif
  if (v4) out.push_back(&kernel::kAvx512);
  if (v3) out.push_back(&kernel::kAvx2);
#endif
  out.push_back(&kernel::kBaseline);
  return out;
}

const kernel::Entry* kernel_named(const std::string& isa) {
  for (const kernel::Entry* e : runnable_kernels()) {
    if (isa == e->isa) return e;
  }
  std::string names;
  for (const kernel::Entry* e : runnable_kernels())
    names += std::string(names.empty() ? "" : ", ") + e->isa;
  throw InvalidInput("sweep kernel '" + isa + "' cannot run on this CPU (it can run: " + names +
                     ")");
}

// The kernel in use, once chosen: by use_sweep_kernel, else on first use from CONDOR_SWEEP_ISA,
// else the widest this CPU runs.
std::atomic<const kernel::Entry*> g_kernel{nullptr};

const kernel::Entry& kernel_in_use() {
  if (const kernel::Entry* k = g_kernel.load()) return *k;
  const kernel::Entry* picked = runnable_kernels().front();
  if (const char* env = std::getenv("CONDOR_SWEEP_ISA"); env != nullptr && *env != '\0') {
    try {
      picked = kernel_named(env);
    } catch (const InvalidInput& e) {
      throw InvalidInput(std::string("environment CONDOR_SWEEP_ISA: ") + e.what());
    }
  }
  const kernel::Entry* expected = nullptr;
  g_kernel.compare_exchange_strong(expected, picked);  // a concurrent first use picks the same
  return *g_kernel.load();
}

// The slot-table fields of a kernel's input.
kernel::Input slot_input(const SlotTable& T) {
  kernel::Input in{};
  in.neighbour = T.neighbour.data();
  in.kind_bits = T.kind_bits.data();
  in.delta = T.uniform() ? nullptr : T.delta.data();
  for (int k = 0; k < 3; ++k) {
    in.half_k[k] = T.half_k[k];
    in.rest_length[k] = T.rest_length[k];
    in.root_half_k[k] = std::sqrt(T.half_k[k]);
    in.root_half_k_l0_delta[k] = in.root_half_k[k] * T.half_l0_delta[k];
  }
  in.uniform_delta = T.uniform_delta;
  in.full_kind_bits = T.full_kind_bits;
  for (int q = 0; q < kernel::kSlots; ++q) {
    const int k = (T.full_kind_bits >> q) & 1u          ? kSlotNearest
                  : (T.full_kind_bits >> (32 + q)) & 1u ? kSlotNextNearest
                                                        : kSlotEmpty;
    in.full_l0[q] = in.rest_length[k];
    in.full_root_k[q] = in.root_half_k[k];
    in.full_b[q] = in.root_half_k_l0_delta[k];
  }
  in.tetrahedron_slots = T.excluded_volume() ? T.tetrahedron_slots.data() : nullptr;
  in.tetrahedron_bits = T.excluded_volume() ? T.tetrahedron_bits.data() : nullptr;
  in.tetrahedron_h = T.tetrahedron_h;
  in.tetrahedron_w = T.tetrahedron_w;
  in.polarisation_cost = T.polarised() ? T.polarisation_cost.data() : nullptr;
  in.polarisation_gamma = T.polarisation_gamma;
  in.cells = T.kind_bits.size();
  return in;
}

// The kernel's view of a plan and parameters, reading the packed rows `rows`; the sweep adds the
// state it writes.
kernel::Input kernel_input(const AnnealPlan& plan, const SweepParams& p, double* rows) {
  const Model& m = *plan.model;
  const WorkingAreaMask& mask = m.working_area;
  kernel::Input in = slot_input(plan.slots);
  in.fixed = m.lattice.fixed.data();
  in.mask_everywhere = mask.is_everywhere();
  // An empty grid (a default-constructed mask) has no words; the kernel reads word 0 for lanes
  // off the grid, so give it a zero word: every cell is outside, as inside() says.
  static const std::uint64_t kNoVoxels = 0;
  in.mask_bits = mask.is_everywhere() ? nullptr
                 : mask.bytes() == 0  ? &kNoVoxels
                                      : mask.voxel_words();
  for (int a = 0; a < 3; ++a) {
    in.mask_origin[a] = mask.origin()[a];
    in.mask_dims[a] = std::uint64_t(mask.dims(a));
    in.mask_extent[a] = double(in.mask_dims[a]);
  }
  in.mask_inv_voxel = mask.inv_voxel();
  in.penalty = m.penalty;
  in.inv_eta = 1.0 / p.eta;
  in.cauchy = p.proposal == Proposal::cauchy;
  in.three_scales = p.three_scales;
  in.max_position_step = p.max_position_step;
  in.position = scaled_ranges(p.position_range, p.max_position_step);
  in.orientation = scaled_ranges(p.orientation_range, 0.0);
  for (int t = 0; t < 3; ++t) in.trials[t] = p.trials[std::size_t(t)];
  in.seed = p.seed;
  in.sweep = p.sweep;
  in.rows = rows;
  return in;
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

// A cell's position or orientation, from a row of #cells by 3 row-major doubles.
spring::Vector<double> flat_vector(const double* v) {
  return {v[0], v[1], v[2]};
}

}  // namespace

// 64-byte aligned, so that a row is one cache line.
double* workspace_rows(SweepWorkspace& w, std::size_t n) {
  constexpr std::size_t kAlign = 64 / sizeof(double);
  w.storage.resize(n * kRow + kAlign);
  const auto misalign =
      (reinterpret_cast<std::uintptr_t>(w.storage.data()) / sizeof(double)) % kAlign;
  return w.storage.data() + (kAlign - misalign) % kAlign;
}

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
  polarisation_trials += o.polarisation_trials;
  polarisation_accepted += o.polarisation_accepted;
  return *this;
}

AnnealPlan make_anneal_plan(const Model& model) {
  const Lattice& L = model.lattice;
  AnnealPlan plan;
  plan.model = &model;
  plan.slots = make_slot_table(model);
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
  SweepWorkspace workspace;
  return sweep(plan, state, params, workspace);
}

SweepStats sweep(const AnnealPlan& plan, State& state, const SweepParams& params,
                 SweepWorkspace& workspace) {
  check_params(params);
  const kernel::Entry& k = kernel_in_use();
  kernel::Input in = kernel_input(plan, params, packed_rows(state, workspace));
  in.positions = state.positions.data();
  in.orientations = state.orientations.data();
  if (plan.slots.polarised()) {
    CONDOR_CHECK_MSG(state.polarisations.size() == state.positions.rows(),
                     "the model has the polarisation option, the state no polarisations");
    in.polarisations = state.polarisations.data();
  }
  SweepStats total;
  for (const auto& cells : plan.colour_cells) {
    total += tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, cells.size(), 256), SweepStats{},
        [&](const tbb::blocked_range<std::size_t>& r, SweepStats s) {
          kernel::Counts c{};
          k.visit_cells(in, cells.data() + r.begin(), r.size(), c);
          for (std::size_t t = 0; t < 3; ++t) {
            s.trials[t] += c.trials[t];
            s.accepted[t] += c.accepted[t];
          }
          s.polarisation_trials += c.trials[3];
          s.polarisation_accepted += c.accepted[3];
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
  // A cell's end under the polarisation option (core/polarisation.h).
  const bool polarised = m.polarisation.enabled;
  const double* pol = state.polarisations.size() > 0 ? state.polarisations.data() : nullptr;
  const auto end_of = [&](std::size_t c) {
    const double p = pol != nullptr ? pol[c] : 1.0;
    return spring::End<double>{p, polarisation_q(p, m.polarisation.gamma)};
  };
  auto pen = [&](const double* x) {
    return m.working_area.inside(Vec3(x[0], x[1], x[2])) ? 0.0 : m.penalty;
  };
  std::array<Index, 1 + 12> members{};
  std::array<std::array<double, 3>, 1 + 12> moved{};
  // The excluded volume's change: each tetrahedron with a cell in the group and one outside it
  // once, from the member that comes first in the group (those inside it are moved rigidly).
  const ExcludedVolume& ev = m.excluded_volume;
  const tetrahedron::Tetrahedron<double> tet{ev.energy_scale(L), ev.inverse_six_volume(L)};
  const auto q_moved = [&](Index c, int q) {
    return q >= 0 ? flat_vector(moved[std::size_t(q)].data()) : flat_vector(P + 3 * std::size_t(c));
  };
  const auto group_tetrahedra_change = [&](const auto& moved_position, const auto& member_of,
                                           int count) {
    double de = 0.0;
    for (int q = 0; q < count; ++q) {
      const auto c = std::size_t(members[std::size_t(q)]);
      for (int k = 0; k < kTetrahedraPerCell; ++k) {
        const std::int32_t t = ev.cell_tetrahedra[c * kTetrahedraPerCell + std::size_t(k)];
        if (t < 0) break;
        const std::array<Index, 4>& v = ev.tetrahedra[std::size_t(t)];
        int at[4], inside = 0;
        bool counted = false;
        for (int a = 0; a < 4; ++a) {
          at[a] = member_of(v[std::size_t(a)]);
          inside += at[a] >= 0 ? 1 : 0;
          counted = counted || (at[a] >= 0 && at[a] < q);
        }
        if (counted || inside == 4) continue;
        const auto old_position = [&](int a) {
          return flat_vector(P + 3 * std::size_t(v[std::size_t(a)]));
        };
        const auto new_position = [&](int a) { return moved_position(v[std::size_t(a)], at[a]); };
        de += tet.energy(new_position(0), new_position(1), new_position(2), new_position(3)) -
              tet.energy(old_position(0), old_position(1), old_position(2), old_position(3));
      }
    }
    return de;
  };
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
    // The position of cell j in the group, or -1.
    auto member_of = [&](Index j) {
      for (int q = 0; q < count; ++q)
        if (members[std::size_t(q)] == j) return q;
      return -1;
    };
    auto in_group = [&](Index j) { return member_of(j) >= 0; };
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
        const spring::Spring<double> evaluator{kk, ll, L.delta[sp]};
        if (polarised) {
          const spring::End<double> ei = end_of(c), ej = end_of(std::size_t(j));
          de += evaluator.energy(flat_vector(xn.data()), flat_vector(xj), flat_vector(si),
                                 flat_vector(sj), ei, ej) -
                evaluator.energy(flat_vector(x), flat_vector(xj), flat_vector(si), flat_vector(sj),
                                 ei, ej);
          continue;
        }
        de += evaluator.energy(flat_vector(xn.data()), flat_vector(xj), flat_vector(si),
                               flat_vector(sj)) -
              evaluator.energy(flat_vector(x), flat_vector(xj), flat_vector(si), flat_vector(sj));
      }
    }
    if (ev.enabled()) de += group_tetrahedra_change(q_moved, member_of, count);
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
  const Lattice& L = plan.model->lattice;
  const std::size_t n = L.cells();
  samples = std::min(samples, n);
  SweepWorkspace workspace;
  const kernel::Input in = kernel_input(plan, params, packed_rows(state, workspace));
  const kernel::Entry& k = kernel_in_use();
  std::vector<Index> cells(samples);
  for (std::size_t i = 0; i < samples; ++i) cells[i] = Index(i * n / samples);
  std::vector<double> changes(3 * samples);
  k.sample(in, cells.data(), samples, params.seed ^ kSampleSalt, changes.data());
  std::vector<double> out;
  out.reserve(3 * samples);
  for (std::size_t i = 0; i < samples; ++i) {
    out.push_back(changes[3 * i]);
    if (L.fixed[std::size_t(cells[i])]) continue;
    out.push_back(changes[3 * i + 1]);
    out.push_back(changes[3 * i + 2]);
  }
  return out;
}

double kernel_energy_change(const AnnealPlan& plan, const State& state, Index cell, const Vec3& x,
                            const Vec3& s) {
  SweepWorkspace workspace;
  const kernel::Input in = kernel_input(plan, SweepParams{}, packed_rows(state, workspace));
  return kernel_in_use().energy_change(in, cell, x.data(), s.data());
}

void kernel_energy_gradient_of_rows(const SlotTable& slots, const double* rows, double* grad_x,
                                    double* grad_s, double* cell_energy) {
  const auto n = static_cast<Index>(slots.kind_bits.size());
  kernel::Input in = slot_input(slots);
  in.rows = const_cast<double*>(rows);  // the gradient reads the rows only
  const kernel::Entry& k = kernel_in_use();
  tbb::parallel_for(tbb::blocked_range<Index>(0, n, 512), [&](const tbb::blocked_range<Index>& r) {
    k.gradient(in, r.begin(), r.end(), grad_x, grad_s, cell_energy);
  });
}

void kernel_energy_gradient(const SlotTable& slots, const State& state, SweepWorkspace& workspace,
                            double* grad_x, double* grad_s, double* cell_energy) {
  const auto n = static_cast<Index>(slots.kind_bits.size());
  CONDOR_CHECK(state.positions.rows() == n && state.orientations.rows() == n);
  kernel_energy_gradient_of_rows(slots, packed_rows(state, workspace), grad_x, grad_s, cell_energy);
}

void kernel_energy_gradient(const SlotTable& slots, const State& state, SweepWorkspace& workspace,
                            Points& grad_x, Points& grad_s) {
  const auto n = static_cast<Index>(slots.kind_bits.size());
  grad_x.resize(n, 3);
  grad_s.resize(n, 3);
  kernel_energy_gradient(slots, state, workspace, grad_x.data(), grad_s.data(), nullptr);
}

std::vector<std::string> runnable_sweep_kernels() {
  std::vector<std::string> out;
  for (const kernel::Entry* e : runnable_kernels()) out.emplace_back(e->isa);
  return out;
}

std::string sweep_kernel_in_use() {
  return kernel_in_use().isa;
}

void use_sweep_kernel(const std::string& isa) {
  g_kernel.store(kernel_named(isa));
}

}  // namespace condor
