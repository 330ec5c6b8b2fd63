// The sweep's lane kernel (core/sweep_kernel.h): kWidth cells of one colour at once (8 with
// AVX-512, 4 with AVX2, 2 with SSE2), one per SIMD lane. Compiled once per instruction set;
// CONDOR_KERNEL_ENTRY names this object's Entry.
//
// Every lane operation is an IEEE operation on that lane alone, the build disables multiply-add
// contraction and no sum is reordered, so every instruction set rounds every operation alike:
// results are bit-identical across them (tested:
// SweepOnPillarBox.InstructionSetsAgreeBitForBit).

#include "core/sweep_kernel.h"

#include <cstring>

#include "core/lanes.h"
#include "core/spring_evaluator.h"
#include "core/tetrahedron_evaluator.h"

#ifndef CONDOR_KERNEL_ENTRY
#error "CONDOR_KERNEL_ENTRY names this object's kernel (core/CMakeLists.txt)"
#endif

// Lane vectors pass by value only between always-inlined functions (core/lanes.h), so GCC's
// note that their ABI differs between ISA levels does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

#define CONDOR_STRINGIFY_(x) #x
#define CONDOR_STRINGIFY(x) CONDOR_STRINGIFY_(x)

namespace condor::sweep_kernel {
namespace {

using lanes::Doubles;
using lanes::kWidth;
using lanes::load;
using lanes::Masks;
using lanes::Rngs;
using lanes::store;
using lanes::Words;
using Signed = std::int64_t __attribute__((vector_size(8 * kWidth)));
using LaneVector = spring::Vector<Doubles>;
using LaneSpan = spring::Span<Doubles>;
using LaneSpring = spring::Spring<Doubles>;
using LaneSplitSpring = spring::SplitSpring<Doubles>;
using LaneTetrahedron = tetrahedron::Tetrahedron<Doubles>;
using LaneEnd = spring::End<Doubles>;
// Tetrahedra per cell (core/excluded_volume.h, kTetrahedraPerCell).
constexpr int kTetrahedra = 8;
#define CONDOR_SWEEP_INLINE [[gnu::always_inline]] inline

// The lane kernel vectorises across cells, not slots, so it loops over the kSlots slots a cell
// can fill; slots 18 and 19 of the table are always padding.
static_assert(kSlots % 2 == 0 && kSlots <= kSlotStride);
static_assert(kRowDoubles == 8 && kWidth <= kRowDoubles);
// Slot kinds (core/slot_table.h).
constexpr int kNearest = 0, kNextNearest = 1, kEmpty = 2;
enum { kPosition = 0, kOrientation = 1, kBoth = 2 };

CONDOR_SWEEP_INLINE std::uint64_t stream_id(std::uint64_t sweep, std::uint64_t item) {
  return (sweep << 32) ^ item;
}

// The springs of kWidth cells, one cell per lane, gathered once per visit so that their trials
// run on contiguous data: [slot][lane]. Empty slots have k = 0 and contribute exactly 0.
struct LaneNeighbourhood {
  alignas(64) double x[kSlots][kWidth], y[kSlots][kWidth], z[kSlots][kWidth];
  alignas(64) double sx[kSlots][kWidth], sy[kSlots][kWidth], sz[kSlots][kWidth];
  alignas(64) double l0[kSlots][kWidth];
  alignas(64) double root_k[kSlots][kWidth];  // sqrt(kappa_ij / 2)
  alignas(64) double b[kSlots][kWidth];       // sqrt(kappa_ij / 2) l0_ij Delta_ij / 2
  // With the polarisation option: the neighbours' p and q = p + (1 - p) gamma.
  alignas(64) double p[kSlots][kWidth], q[kSlots][kWidth];
};

// What does not depend on a cell's own orientation, for its current position: l^ and the
// orientation-split spring's a (spring::SplitSpring), so that an orientation-only trial costs a
// dot product and three multiplies per spring and no sqrt.
struct LaneCache {
  alignas(64) double hx[kSlots][kWidth], hy[kSlots][kWidth], hz[kSlots][kWidth];  // l^
  alignas(64) double a[kSlots][kWidth];
};

// The excluded volume's tetrahedra of kWidth cells, one cell per lane, from the gathered
// neighbourhood: [tetrahedron][vertex b, c, d][lane], and which are present.
struct LaneTetrahedra {
  alignas(64) double x[kTetrahedra][3][kWidth], y[kTetrahedra][3][kWidth],
      z[kTetrahedra][3][kWidth];
  Masks present[kTetrahedra];
};

struct LanePoints {
  Doubles x, y, z;
};

CONDOR_SWEEP_INLINE LanePoints select(Masks m, const LanePoints& a, const LanePoints& b) {
  return {lanes::select(m, a.x, b.x), lanes::select(m, a.y, b.y), lanes::select(m, a.z, b.z)};
}

CONDOR_SWEEP_INLINE Masks all_lanes() {
  return Masks(lanes::broadcast(0.0) == 0.0);
}

// v[kind] per lane, for a per-kind constant of the slot table.
CONDOR_SWEEP_INLINE Doubles by_kind(Masks nearest, Masks next_nearest, const double* v) {
  return lanes::select(
      nearest, lanes::broadcast(v[kNearest]),
      lanes::select(next_nearest, lanes::broadcast(v[kNextNearest]), lanes::broadcast(v[kEmpty])));
}

// The kWidth rows r (packed rows, kRowDoubles each) transposed into the lanes: columns 0-5 (x, y,
// z, s_x, s_y, s_z) into out[0..5]. Shuffles only, so exact.
CONDOR_SWEEP_INLINE void transpose_rows(const double* const* row, Doubles (&out)[6]) {
#if CONDOR_LANES_WIDTH == 8
  {
    Doubles r[8];
    for (int l = 0; l < 8; ++l) r[l] = load(row[l]);
    // Rows 2q, 2q + 1 interleaved: columns 0-3 in lo, 4-7 in hi.
    Doubles lo[4], hi[4];
    for (int q = 0; q < 4; ++q) {
      lo[q] = __builtin_shufflevector(r[2 * q], r[2 * q + 1], 0, 8, 1, 9, 2, 10, 3, 11);
      hi[q] = __builtin_shufflevector(r[2 * q], r[2 * q + 1], 4, 12, 5, 13, 6, 14, 7, 15);
    }
    // Rows 4h..4h + 3 of two columns each: (0, 1), (2, 3), (4, 5).
    Doubles c01[2], c23[2], c45[2];
    for (int h = 0; h < 2; ++h) {
      c01[h] = __builtin_shufflevector(lo[2 * h], lo[2 * h + 1], 0, 1, 8, 9, 2, 3, 10, 11);
      c23[h] = __builtin_shufflevector(lo[2 * h], lo[2 * h + 1], 4, 5, 12, 13, 6, 7, 14, 15);
      c45[h] = __builtin_shufflevector(hi[2 * h], hi[2 * h + 1], 0, 1, 8, 9, 2, 3, 10, 11);
    }
    out[0] = __builtin_shufflevector(c01[0], c01[1], 0, 1, 2, 3, 8, 9, 10, 11);
    out[1] = __builtin_shufflevector(c01[0], c01[1], 4, 5, 6, 7, 12, 13, 14, 15);
    out[2] = __builtin_shufflevector(c23[0], c23[1], 0, 1, 2, 3, 8, 9, 10, 11);
    out[3] = __builtin_shufflevector(c23[0], c23[1], 4, 5, 6, 7, 12, 13, 14, 15);
    out[4] = __builtin_shufflevector(c45[0], c45[1], 0, 1, 2, 3, 8, 9, 10, 11);
    out[5] = __builtin_shufflevector(c45[0], c45[1], 4, 5, 6, 7, 12, 13, 14, 15);
  }
#elif CONDOR_LANES_WIDTH == 4
  {
    // Columns 0-3 of each row, then 4-5.
    Doubles a[4], b[4];
    for (int l = 0; l < 4; ++l) {
      a[l] = load(row[l]);
      b[l] = load(row[l] + 4);
    }
    const Doubles t0 = __builtin_shufflevector(a[0], a[1], 0, 4, 2, 6);  // x0 x1 z0 z1
    const Doubles t1 = __builtin_shufflevector(a[0], a[1], 1, 5, 3, 7);  // y0 y1 sx0 sx1
    const Doubles t2 = __builtin_shufflevector(a[2], a[3], 0, 4, 2, 6);
    const Doubles t3 = __builtin_shufflevector(a[2], a[3], 1, 5, 3, 7);
    const Doubles u0 = __builtin_shufflevector(b[0], b[1], 0, 4, 1, 5);  // sy0 sy1 sz0 sz1
    const Doubles u1 = __builtin_shufflevector(b[2], b[3], 0, 4, 1, 5);
    out[0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
    out[1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    out[2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
    out[3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
    out[4] = __builtin_shufflevector(u0, u1, 0, 1, 4, 5);
    out[5] = __builtin_shufflevector(u0, u1, 2, 3, 6, 7);
  }
#else
  static_assert(kWidth == 2);
  for (int q = 0; q < 3; ++q) {
    const Doubles a = load(row[0] + 2 * q), b = load(row[1] + 2 * q);
    out[2 * q] = __builtin_shufflevector(a, b, 0, 2);
    out[2 * q + 1] = __builtin_shufflevector(a, b, 1, 3);
  }
#endif
}

// x and s <- the positions and orientations of cells[0..kWidth), from their packed rows.
CONDOR_SWEEP_INLINE void load_cells(const Input& in, const CellIndex* cells, LanePoints& x,
                                    LanePoints& s) {
  const double* row[kWidth];
  for (int l = 0; l < kWidth; ++l) row[l] = in.rows + kRowDoubles * std::size_t(cells[l]);
  Doubles column[6];
  transpose_rows(row, column);
  x = {column[0], column[1], column[2]};
  s = {column[3], column[4], column[5]};
}

// Every lane's neighbourhood: lane l <- the positions and orientations of the neighbours of
// cells[l], slot by slot, with one aligned row per neighbour transposed into the lanes; then the
// per-slot constants from the cells' kinds (SlotTable::kind_bits), a vector at a time.
template <bool kPolarised>
CONDOR_SWEEP_INLINE void gather(const Input& in, const CellIndex* cells, LaneNeighbourhood& nb) {
  const CellIndex* neighbour[kWidth];
  Words bits;
  for (int l = 0; l < kWidth; ++l) {
    neighbour[l] = in.neighbour + std::size_t(cells[l]) * kSlotStride;
    bits[l] = in.kind_bits[cells[l]];
  }
  for (int n = 0; n < kSlots; ++n) {
    const double* row[kWidth];
    for (int l = 0; l < kWidth; ++l) row[l] = in.rows + kRowDoubles * std::size_t(neighbour[l][n]);
    Doubles column[6];
    transpose_rows(row, column);
    store(nb.x[n], column[0]);
    store(nb.y[n], column[1]);
    store(nb.z[n], column[2]);
    store(nb.sx[n], column[3]);
    store(nb.sy[n], column[4]);
    store(nb.sz[n], column[5]);
    if constexpr (kPolarised) {
      Doubles p;
      for (int l = 0; l < kWidth; ++l) p[l] = row[l][6];
      store(nb.p[n], p);
      store(nb.q[n], p + (1.0 - p) * in.polarisation_gamma);
    }
  }
  bool full = in.delta == nullptr;
  for (int l = 0; l < kWidth; ++l) full &= bits[l] == in.full_kind_bits;
  if (full) {  // the same kinds in every lane: the per-slot constants as they are
    for (int n = 0; n < kSlots; ++n) {
      store(nb.l0[n], lanes::broadcast(in.full_l0[n]));
      store(nb.root_k[n], lanes::broadcast(in.full_root_k[n]));
      store(nb.b[n], lanes::broadcast(in.full_b[n]));
    }
    return;
  }
  if (in.delta != nullptr) {
    for (int l = 0; l < kWidth; ++l) {
      const double* delta = in.delta + std::size_t(cells[l]) * kSlotStride;
      for (int n = 0; n < kSlots; ++n) nb.b[n][l] = delta[n];  // scaled below
    }
  }
  const Words one = lanes::broadcast_word(1);
  for (int n = 0; n < kSlots; ++n) {
    const Masks nearest = ((bits >> n) & one) != 0;
    const Masks next_nearest = ((bits >> (32 + n)) & one) != 0;
    const Doubles l0 = by_kind(nearest, next_nearest, in.rest_length);
    const Doubles root_k = by_kind(nearest, next_nearest, in.root_half_k);
    store(nb.l0[n], l0);
    store(nb.root_k[n], root_k);
    store(nb.b[n], in.delta == nullptr ? by_kind(nearest, next_nearest, in.root_half_k_l0_delta)
                                       : LaneSplitSpring::coefficient(root_k, l0, load(nb.b[n])));
  }
}

CONDOR_SWEEP_INLINE Doubles lane_sqrt(Doubles v) {
  return spring::square_root(v);
}

// Slot n of the neighbourhood: the neighbour's position and orientation and the split spring.
CONDOR_SWEEP_INLINE LaneVector neighbour_position(const LaneNeighbourhood& nb, int n) {
  return {load(nb.x[n]), load(nb.y[n]), load(nb.z[n])};
}
CONDOR_SWEEP_INLINE LaneVector neighbour_orientation(const LaneNeighbourhood& nb, int n) {
  return {load(nb.sx[n]), load(nb.sy[n]), load(nb.sz[n])};
}
CONDOR_SWEEP_INLINE LaneSplitSpring split_spring(const LaneNeighbourhood& nb, int n) {
  return {load(nb.root_k[n]), load(nb.l0[n]), load(nb.b[n])};
}
CONDOR_SWEEP_INLINE LaneVector vector_of(const LanePoints& p) {
  return {p.x, p.y, p.z};
}
CONDOR_SWEEP_INLINE LaneEnd neighbour_end(const LaneNeighbourhood& nb, int n) {
  return {load(nb.p[n]), load(nb.q[n])};
}
// A cell's end from its polarisation p: q = p + (1 - p) gamma (core/polarisation.h).
CONDOR_SWEEP_INLINE LaneEnd end_of(const Input& in, Doubles p) {
  return {p, p + (1.0 - p) * in.polarisation_gamma};
}

// Local energies from the cache for orientations q: the penalties `start` plus the springs, in
// slot order (two partial sums, even and odd slots, for a shorter dependency chain). Equal to
// cell_energy_at (core/energy.h) to rounding (~1e-16 relative per spring).
// With the polarisation option (kPolarised) the cache's a leaves out the cell's own end, which
// comes from `own`.
template <bool kPolarised>
CONDOR_SWEEP_INLINE Doubles energy_from_cache(const LaneNeighbourhood& __restrict nb,
                                              const LaneCache& __restrict sc, const LanePoints& q,
                                              const LaneEnd& own, Doubles start) {
  const LaneVector s = vector_of(q);
  Doubles even = lanes::broadcast(0.0), odd = even;
  for (int n = 0; n < kSlots; n += 2) {
    const LaneVector u0 = {load(sc.hx[n]), load(sc.hy[n]), load(sc.hz[n])};
    const LaneVector u1 = {load(sc.hx[n + 1]), load(sc.hy[n + 1]), load(sc.hz[n + 1])};
    Doubles r0, r1;
    if constexpr (kPolarised) {
      r0 = split_spring(nb, n).scaled_residual(load(sc.a[n]), spring::dot(u0, s), own);
      r1 = split_spring(nb, n + 1).scaled_residual(load(sc.a[n + 1]), spring::dot(u1, s), own);
    } else {
      r0 = split_spring(nb, n).scaled_residual(load(sc.a[n]), spring::dot(u0, s));
      r1 = split_spring(nb, n + 1).scaled_residual(load(sc.a[n + 1]), spring::dot(u1, s));
    }
    even += LaneSplitSpring::energy_of_scaled_residual(r0);
    odd += LaneSplitSpring::energy_of_scaled_residual(r1);
  }
  return start + (even + odd);
}

template <bool kPolarised>
CONDOR_SWEEP_INLINE void fill_cache(const LaneNeighbourhood& __restrict nb, const LanePoints& x,
                                    LaneCache& __restrict sc) {
  const LaneVector xi = vector_of(x);
  for (int n = 0; n < kSlots; ++n) {
    const LaneSpan span(xi, neighbour_position(nb, n));
    const LaneVector u = span.direction();
    store(sc.hx[n], u.x);
    store(sc.hy[n], u.y);
    store(sc.hz[n], u.z);
    const Doubles cj = spring::dot(u, neighbour_orientation(nb, n));
    if constexpr (kPolarised) {
      store(sc.a[n], split_spring(nb, n).rest(span.length, cj, neighbour_end(nb, n)));
    } else {
      store(sc.a[n], split_spring(nb, n).rest(span.length, cj));
    }
  }
}

// Local energies at positions x and orientations q without a cache, for a position trial (no
// trial reads a cache after one): fill_cache and energy_from_cache in one pass, with
// c = (l . s) / |l| (rounds like l^ . s to ~1e-16).
template <bool kPolarised>
CONDOR_SWEEP_INLINE Doubles energy_at(const LaneNeighbourhood& __restrict nb, const LanePoints& x,
                                      const LanePoints& q, const LaneEnd& own, Doubles start) {
  const LaneVector xi = vector_of(x), si = vector_of(q);
  Doubles even = lanes::broadcast(0.0), odd = even;
  for (int n = 0; n < kSlots; ++n) {
    const LaneSpan span(xi, neighbour_position(nb, n));
    const LaneSplitSpring split = split_spring(nb, n);
    Doubles r;
    if constexpr (kPolarised) {
      r = split.scaled_residual(
          split.rest(span.length, span.cosine(neighbour_orientation(nb, n)), neighbour_end(nb, n)),
          span.cosine(si), own);
    } else {
      r = split.scaled_residual(split.rest(span.length, span.cosine(neighbour_orientation(nb, n))),
                                span.cosine(si));
    }
    if (n % 2 == 0) {
      even += LaneSplitSpring::energy_of_scaled_residual(r);
    } else {
      odd += LaneSplitSpring::energy_of_scaled_residual(r);
    }
  }
  return start + (even + odd);
}

// The tetrahedra of the lanes' cells from their gathered neighbourhood (only with the excluded
// volume: in.tetrahedron_slots not null).
CONDOR_SWEEP_INLINE void gather_tetrahedra(const Input& in, const CellIndex* cells,
                                           const LaneNeighbourhood& nb, LaneTetrahedra& th) {
  for (int l = 0; l < kWidth; ++l) {
    const std::uint8_t* slots = in.tetrahedron_slots + std::size_t(cells[l]) * (kTetrahedra * 3);
    const unsigned bits = in.tetrahedron_bits[cells[l]];
    for (int t = 0; t < kTetrahedra; ++t) {
      th.present[t][l] = (bits >> t) & 1u ? -1 : 0;
      for (int v = 0; v < 3; ++v) {
        const int n = slots[3 * t + v];
        th.x[t][v][l] = nb.x[n][l];
        th.y[t][v][l] = nb.y[n][l];
        th.z[t][v][l] = nb.z[n][l];
      }
    }
  }
}

CONDOR_SWEEP_INLINE LaneVector tetrahedron_vertex(const LaneTetrahedra& th, int t, int v) {
  return {load(th.x[t][v]), load(th.y[t][v]), load(th.z[t][v])};
}

// The excluded volume of the lanes' cells at positions x: E_t of their tetrahedra, in order.
CONDOR_SWEEP_INLINE Doubles tetrahedra_energy(const Input& in, const LaneTetrahedra& th,
                                              const LanePoints& x) {
  const LaneTetrahedron tet{lanes::broadcast(in.tetrahedron_h), lanes::broadcast(in.tetrahedron_w)};
  const LaneVector xa = vector_of(x);
  const Doubles zero = lanes::broadcast(0.0);
  Doubles e = zero;
  for (int t = 0; t < kTetrahedra; ++t) {
    const Doubles et = tet.energy(xa, tetrahedron_vertex(th, t, 0), tetrahedron_vertex(th, t, 1),
                                  tetrahedron_vertex(th, t, 2));
    e += lanes::select(th.present[t], et, zero);
  }
  return e;
}

// The proposals of core/sweep.h, a vector of lanes at a time, each lane from its own stream. They
// are drawn by inverse CDF rather than by rejection, so no lane waits for another: a position
// component is r tan(pi (u - 1/2)) (Cauchy) or r (u - 1/2) (step), truncated to |d| <= cap by
// drawing u from the matching sub-interval (the same distribution as redrawing beyond the cap).

// A lane's scale index 0, 1, 2 (equally likely, from the high 32 bits of a draw), as masks.
struct LaneScales {
  Masks first, second;  // index 0, index 1; neither: index 2
  CONDOR_SWEEP_INLINE Doubles pick(const double v[3]) const {
    return lanes::select(first, lanes::broadcast(v[0]),
                         lanes::select(second, lanes::broadcast(v[1]), lanes::broadcast(v[2])));
  }
};

CONDOR_SWEEP_INLINE LaneScales scales_of(Words draw, bool three_scales) {
  if (!three_scales) return {all_lanes(), Masks{}};
  const Words k = ((draw >> 32) * 3) >> 32;
  return {Masks(k == 0), Masks(k == 1)};
}

// One position component from a uniform u in (0, 1), for the lanes' scales.
CONDOR_SWEEP_INLINE Doubles position_component(Doubles u, bool cauchy, const ScaledRanges& r,
                                               const LaneScales& k, double cap) {
  const Doubles v = u - 0.5;  // exact, in (-1/2, 1/2)
  if (!cauchy) return 2.0 * k.pick(r.step_half) * v;
  const Doubles d = k.pick(r.range) * lanes::tan_pi(v * k.pick(r.cauchy_fraction));
  if (!(cap > 0.0)) return d;
  // tan's rounding could step a hair past the cap; the clamp keeps d odd in v.
  const Doubles c = lanes::broadcast(cap);
  return lanes::select(d > c, c, lanes::select(d < -c, -c, d));
}

// The angular variate a of an orientation move from a uniform u in (0, 1).
CONDOR_SWEEP_INLINE Doubles angular_step(Doubles u, bool cauchy, const ScaledRanges& r,
                                         const LaneScales& k) {
  const Doubles v = u - 0.5;
  if (!cauchy) return k.pick(r.range) * v;
  return k.pick(r.range) * lanes::tan_pi(v);
}

// A direction uniform on the unit sphere from one draw, with no rejection loop (one would make
// all lanes wait for the slowest): z uniform in (-1, 1), since the sphere's area is uniform in z
// (Archimedes), and the azimuth phi = 2 pi v, v uniform in (-1/2, 1/2), whose cosine and sine
// come from t = tan(phi / 2) = tan(pi v) as (1 - t^2, 2 t) / (1 + t^2).
CONDOR_SWEEP_INLINE LanePoints unit_direction(Rngs& rng, Masks m) {
  Doubles uz, uv;
  lanes::split_uniforms(rng.next(m), uz, uv);
  const Doubles z = 2.0 * uz - 1.0;  // exact
  const Doubles t = lanes::tan_pi(uv - 0.5);
  const Doubles t2 = t * t;
  const Doubles f = lane_sqrt((1.0 - z) * (1.0 + z)) / (1.0 + t2);  // sqrt(1 - z^2) / (1 + t^2)
  return {f * (1.0 - t2), f * (2.0 * t), z};
}

// s' = normalise(s + a w), w uniform on the unit sphere: both angles of the paper's update at
// once, in a frame that has no pole, and symmetric (the density of s' depends only on its angle
// to s). Large Cauchy steps make s' a uniformly random direction.
CONDOR_SWEEP_INLINE LanePoints turned(const LanePoints& s, Doubles a, const LanePoints& w) {
  const LanePoints t{s.x + a * w.x, s.y + a * w.y, s.z + a * w.z};
  const Doubles norm = lane_sqrt(t.x * t.x + t.y * t.y + t.z * t.z);
  const Doubles inv = 1.0 / norm;  // not read where norm = 0
  return select(norm > 0.0, LanePoints{t.x * inv, t.y * inv, t.z * inv}, s);
}

// x + d for the lanes of m: the lanes' scales and d_x from one draw, d_y and d_z from another.
CONDOR_SWEEP_INLINE LanePoints trial_position(const Input& in, Rngs& rng, Masks m,
                                              const LanePoints& x, LaneScales& k) {
  const Words first = rng.next(m), second = rng.next(m);
  k = scales_of(first, in.three_scales);
  Doubles unused, ux, uy, uz;
  lanes::split_uniforms(first, unused, ux);
  lanes::split_uniforms(second, uy, uz);
  const double cap = in.max_position_step;
  return {x.x + position_component(ux, in.cauchy, in.position, k, cap),
          x.y + position_component(uy, in.cauchy, in.position, k, cap),
          x.z + position_component(uz, in.cauchy, in.position, k, cap)};
}

// s turned by an angular step of the lanes' scales k, drawn from the uniform u.
CONDOR_SWEEP_INLINE LanePoints trial_orientation(const Input& in, Rngs& rng, Masks m,
                                                 const LanePoints& s, Doubles u,
                                                 const LaneScales& k) {
  const Doubles a = angular_step(u, in.cauchy, in.orientation, k);
  return turned(s, a, unit_direction(rng, m));
}

// The orientations of an orientation trial for the lanes of m: the scale and the angular step
// from one draw, then the turn.
CONDOR_SWEEP_INLINE LanePoints orientation_trial(const Input& in, Rngs& rng, Masks m,
                                                 const LanePoints& s) {
  const Words draw = rng.next(m);
  const LaneScales k = scales_of(draw, in.three_scales);
  Doubles unused, u;
  lanes::split_uniforms(draw, unused, u);
  return trial_orientation(in, rng, m, s, u, k);
}

// The penalty of the lanes of m (0 in the others): WorkingAreaMask::inside, with the voxel
// index computed for all lanes at once.
CONDOR_SWEEP_INLINE Doubles pen(const Input& in, const LanePoints& x, Masks m) {
  const Doubles zero = lanes::broadcast(0.0);
  if (in.mask_everywhere) return zero;
  const double* o = in.mask_origin;
  const double inv = in.mask_inv_voxel;
  const Doubles fx = (x.x - o[0]) * inv, fy = (x.y - o[1]) * inv, fz = (x.z - o[2]) * inv;
  // As in inside(): NaN compares false and lands off the grid.
  const Masks on = m & (fx >= 0.0) & (fy >= 0.0) & (fz >= 0.0) & (fx < in.mask_extent[0]) &
                   (fy < in.mask_extent[1]) & (fz < in.mask_extent[2]);
  // On the grid, 0 <= f < dims (far below 2^51), so truncate_small is the cast of inside().
  const Signed i = Signed(lanes::truncate_small(lanes::select(on, fx, zero)));
  const Signed j = Signed(lanes::truncate_small(lanes::select(on, fy, zero)));
  const Signed k = Signed(lanes::truncate_small(lanes::select(on, fz, zero)));
  const Signed bit =
      lanes::opaque((k * std::int64_t(in.mask_dims[1]) + j) * std::int64_t(in.mask_dims[0]) + i);
  Masks inside{};
  for (int l = 0; l < kWidth; ++l) {
    const auto b = std::uint64_t(bit[l]);
    inside[l] = (in.mask_bits[b >> 6] >> (b & 63)) & 1u ? -1 : 0;
  }
  return lanes::select(m & ~(on & inside), lanes::broadcast(in.penalty), zero);
}

// What a cell's local energy adds to its springs at position x: the penalty of the lanes of m
// and, with the excluded volume (kExcluded), its tetrahedra's energy.
template <bool kExcluded>
CONDOR_SWEEP_INLINE Doubles position_energy(const Input& in, const LaneTetrahedra& th,
                                            const LanePoints& x, Masks m) {
  const Doubles p = pen(in, x, m);
  if constexpr (!kExcluded) {
    return p;
  } else {
    return p + tetrahedra_energy(in, th, x);
  }
}

// Metropolis for the lanes of m: accepts when dE <= 0 or u < exp(-dE / eta), with u drawn for
// every lane of m, so that a lane's later draws do not depend on this outcome and the next trial's
// proposal need not wait for it. A NaN dE is rejected.
CONDOR_SWEEP_INLINE Masks accept(const Input& in, Rngs& rng, Masks m, Doubles e_new, Doubles e) {
  const Doubles de = e_new - e;
  const Doubles u = rng.uniform(m);
  const Doubles boltzmann = lanes::exp_nonpositive(-de * in.inv_eta);
  return m & ((de <= 0.0) | (u < boltzmann));
}

// The cells of one kernel call, one per lane: lane l holds cells[l] for l < count; an idle lane
// repeats cells[0] and is never written. Each lane's stream is Rng(seed, stream(cell)).
struct LaneCells {
  CellIndex cells[kWidth];
  Masks all, movable;  // lanes in use; those not tethered
  Rngs rng;
  LanePoints x, s;
  Doubles p, mu;  // with the polarisation option: p_i (row column 6) and its cost mu_i
};

template <class Stream>
CONDOR_SWEEP_INLINE LaneCells take_cells(const Input& in, const CellIndex* cells, int count,
                                         std::uint64_t seed, Stream stream) {
  LaneCells lc;
  Words streams;
  for (int l = 0; l < kWidth; ++l) {
    const CellIndex c = cells[l < count ? l : 0];
    lc.cells[l] = c;
    streams[l] = stream(c);
    lc.all[l] = l < count ? -1 : 0;
    lc.movable[l] = lc.all[l] & (in.fixed[c] != 0 ? 0 : -1);
  }
  lc.rng.seed(seed, streams);
  load_cells(in, lc.cells, lc.x, lc.s);
  if (in.polarisation_cost != nullptr) {
    for (int l = 0; l < kWidth; ++l) {
      lc.p[l] = in.rows[kRowDoubles * std::size_t(lc.cells[l]) + 6];
      lc.mu[l] = in.polarisation_cost[lc.cells[l]];
    }
  } else {
    lc.p = lanes::broadcast(1.0);
    lc.mu = lanes::broadcast(0.0);
  }
  return lc;
}

// Trials and acceptances by kind, per lane, summed over the lanes once per kernel call.
struct LaneCounts {
  Masks trials[4], accepted[4];
};
constexpr int kPolarisation = 3;

// A polarisation trial's p: p + w (u - 1/2) reflected into [0, 1] (a symmetric proposal), with
// w = 1, 1/10, 1/100 by the lanes' scales (1 with one scale).
CONDOR_SWEEP_INLINE Doubles trial_polarisation(Rngs& rng, Masks m, Doubles p, bool three_scales) {
  const Words draw = rng.next(m);
  const LaneScales k = scales_of(draw, three_scales);
  Doubles unused, u;
  lanes::split_uniforms(draw, unused, u);
  static constexpr double kWidths[3] = {1.0, 0.1, 0.01};
  Doubles q = p + k.pick(kWidths) * (u - 0.5);
  q = lanes::select(q < 0.0, -q, q);
  return lanes::select(q > 1.0, 2.0 - q, q);
}

// Visit up to kWidth cells of one colour at once, one per lane, each with its trials in the
// fixed order orientation, position, both: the orientation trials first, while the spring cache
// holds the cell's own position; no trial after a position trial reads it. The cells share no
// spring, so each lane's result is that of a visit of its cell alone; lanes from `count` on are
// idle.
// With the polarisation option (kPolarised) each orientation trial is followed by a polarisation
// trial, on the same lanes and with the same cache; kExcluded: the excluded volume. Both are
// template parameters so that a model without them runs no branch for them.
template <bool kPolarised, bool kExcluded>
CONDOR_SWEEP_INLINE void visit(const Input& in, const CellIndex* cells, int count,
                               LaneCounts& counts) {
  LaneNeighbourhood nb;
  LaneCache cache;
  LaneTetrahedra th;
  LaneCells lc = take_cells(in, cells, count, in.seed,
                            [&](CellIndex c) { return stream_id(in.sweep, std::uint64_t(c)); });
  const CellIndex* lane_cells = lc.cells;
  LanePoints &x = lc.x, &s = lc.s;
  Rngs& rng = lc.rng;
  const Masks all = lc.all, movable = lc.movable;
  const Masks fixed = all & ~movable;
  Doubles& p = lc.p;
  const Doubles mu = lc.mu;
  LaneEnd own = end_of(in, p);
  gather<kPolarised>(in, lane_cells, nb);
  if constexpr (kExcluded) gather_tetrahedra(in, lane_cells, nb, th);
  fill_cache<kPolarised>(nb, x, cache);
  const Doubles pen_x = position_energy<kExcluded>(in, th, x, all);
  // The local energy's terms outside the springs at x: the penalty, the excluded volume and,
  // with the polarisation option, the cost mu p.
  const auto start = [&](Doubles position_part, Doubles pol) __attribute__((always_inline)) {
    if constexpr (kPolarised) {
      return position_part + mu * pol;
    } else {
      return position_part;
    }
  };
  Doubles e = energy_from_cache<kPolarised>(nb, cache, s, own, start(pen_x, p));
  const auto tally = [&](int kind, Masks tried, Masks ok) __attribute__((always_inline)) {
    counts.trials[kind] -= tried;  // a true lane is -1
    counts.accepted[kind] -= ok;
  };

  // Orientation trials: a movable cell's own, and a fixed cell's instead of its both trials.
  for (int t = 0; t < in.trials[1] + in.trials[2]; ++t) {
    const Masks m = t < in.trials[1] ? all : fixed;
    if (!lanes::any(m)) break;
    const LanePoints s_new = orientation_trial(in, rng, m, s);
    const Doubles e_new = energy_from_cache<kPolarised>(nb, cache, s_new, own, start(pen_x, p));
    const Masks ok = accept(in, rng, m, e_new, e);
    tally(kOrientation, m, ok);
    s = select(ok, s_new, s);
    e = lanes::select(ok, e_new, e);
    if constexpr (kPolarised) {
      const Doubles p_new = trial_polarisation(rng, m, p, in.three_scales);
      const LaneEnd own_new = end_of(in, p_new);
      const Doubles e_pol = energy_from_cache<true>(nb, cache, s, own_new, start(pen_x, p_new));
      const Masks taken = accept(in, rng, m, e_pol, e);
      tally(kPolarisation, m, taken);
      p = lanes::select(taken, p_new, p);
      own = {lanes::select(taken, own_new.p, own.p), lanes::select(taken, own_new.q, own.q)};
      e = lanes::select(taken, e_pol, e);
    }
  }
  // A position trial of the movable lanes, with `turn` also an orientation change (a "both"
  // trial): one scale for both changes; its energy needs no cache (energy_at).
  const auto position_trial = [&](bool turn, int kind) __attribute__((always_inline)) {
    LaneScales k;
    const LanePoints x_new = trial_position(in, rng, movable, x, k);
    LanePoints s_new = s;
    if (turn) {
      Doubles unused, u;
      lanes::split_uniforms(rng.next(movable), unused, u);
      s_new = trial_orientation(in, rng, movable, s, u, k);
    }
    const Doubles e_new = energy_at<kPolarised>(
        nb, x_new, s_new, own, start(position_energy<kExcluded>(in, th, x_new, movable), p));
    const Masks ok = accept(in, rng, movable, e_new, e);
    tally(kind, movable, ok);
    x = select(ok, x_new, x);
    s = select(ok, s_new, s);
    e = lanes::select(ok, e_new, e);
  };
  for (int t = 0; t < in.trials[0] && lanes::any(movable); ++t) position_trial(false, kPosition);
  for (int t = 0; t < in.trials[2] && lanes::any(movable); ++t) position_trial(true, kBoth);
  x = {lanes::opaque(x.x), lanes::opaque(x.y), lanes::opaque(x.z)};
  s = {lanes::opaque(s.x), lanes::opaque(s.y), lanes::opaque(s.z)};
  for (int l = 0; l < count; ++l) {
    const std::size_t i = 3 * std::size_t(cells[l]);
    double* row = in.rows + kRowDoubles * std::size_t(cells[l]);
    row[0] = in.positions[i] = x.x[l];
    row[1] = in.positions[i + 1] = x.y[l];
    row[2] = in.positions[i + 2] = x.z[l];
    row[3] = in.orientations[i] = s.x[l];
    row[4] = in.orientations[i + 1] = s.y[l];
    row[5] = in.orientations[i + 2] = s.z[l];
  }
  if constexpr (kPolarised) {
    const Doubles pw = lanes::opaque(p);
    for (int l = 0; l < count; ++l) {
      in.rows[kRowDoubles * std::size_t(cells[l]) + 6] = in.polarisations[cells[l]] = pw[l];
    }
  }
}

// Prefetches of what the visit of cells[0..n) will read: their slot-table entries, and (once
// those are in) their own and their neighbours' packed rows.
CONDOR_SWEEP_INLINE void prefetch_slots(const Input& in, const CellIndex* cells, std::size_t n) {
  for (std::size_t l = 0; l < n; ++l) {
    const CellIndex* nb = in.neighbour + std::size_t(cells[l]) * kSlotStride;
    __builtin_prefetch(nb);
    __builtin_prefetch(nb + kSlotStride - 1);
  }
}
CONDOR_SWEEP_INLINE void prefetch_rows(const Input& in, const CellIndex* cells, std::size_t n) {
  for (std::size_t l = 0; l < n; ++l) {
    const CellIndex* nb = in.neighbour + std::size_t(cells[l]) * kSlotStride;
    __builtin_prefetch(in.rows + kRowDoubles * std::size_t(cells[l]));
    for (int s = 0; s < kSlots; ++s) __builtin_prefetch(in.rows + kRowDoubles * std::size_t(nb[s]));
  }
}

template <bool kPolarised, bool kExcluded>
void visit_cells_of(const Input& in, const CellIndex* cells, std::size_t count, Counts& counts) {
  LaneCounts lane_counts{};
  // The cells of the vector that starts at cells[j]: kWidth, fewer at the end, none past it.
  const auto lanes_at = [&](std::size_t j) {
    return j < count ? (count - j < kWidth ? count - j : std::size_t(kWidth)) : 0;
  };
  for (std::size_t i = 0; i < count; i += kWidth) {
    prefetch_slots(in, cells + i + 2 * kWidth, lanes_at(i + 2 * kWidth));
    prefetch_rows(in, cells + i + kWidth, lanes_at(i + kWidth));
    visit<kPolarised, kExcluded>(in, cells + i, int(lanes_at(i)), lane_counts);
  }
  for (int kind = 0; kind < 4; ++kind) {
    const Masks tried = lanes::opaque(lane_counts.trials[kind]);
    const Masks accepted = lanes::opaque(lane_counts.accepted[kind]);
    for (int l = 0; l < kWidth; ++l) {
      counts.trials[kind] += std::uint64_t(tried[l]);
      counts.accepted[kind] += std::uint64_t(accepted[l]);
    }
  }
}

void visit_cells(const Input& in, const CellIndex* cells, std::size_t count, Counts& counts) {
  const bool polarised = in.polarisation_cost != nullptr;
  const bool excluded = in.tetrahedron_slots != nullptr;
  if (polarised) {
    if (excluded) return visit_cells_of<true, true>(in, cells, count, counts);
    return visit_cells_of<true, false>(in, cells, count, counts);
  }
  if (excluded) return visit_cells_of<false, true>(in, cells, count, counts);
  return visit_cells_of<false, false>(in, cells, count, counts);
}

template <bool kPolarised, bool kExcluded>
CONDOR_SWEEP_INLINE void sample_lanes(const Input& in, const CellIndex* cells, int count,
                                      std::uint64_t seed, double* out) {
  LaneNeighbourhood nb;
  LaneCache cur;
  LaneTetrahedra th;
  LaneCells lc = take_cells(in, cells, count, seed, [](CellIndex c) { return std::uint64_t(c); });
  const CellIndex* lane_cells = lc.cells;
  const LanePoints &x = lc.x, &s = lc.s;
  Rngs& rng = lc.rng;
  const Masks all = lc.all, movable = lc.movable;
  // The polarisation cost mu p is the same in all four states and left out.
  const LaneEnd own = end_of(in, lc.p);
  gather<kPolarised>(in, lane_cells, nb);
  if constexpr (kExcluded) gather_tetrahedra(in, lane_cells, nb, th);
  fill_cache<kPolarised>(nb, x, cur);
  const Doubles pen_x = position_energy<kExcluded>(in, th, x, all);
  const Doubles e = energy_from_cache<kPolarised>(nb, cur, s, own, pen_x);
  const LanePoints s_new = orientation_trial(in, rng, all, s);
  const Doubles e_ori = energy_from_cache<kPolarised>(nb, cur, s_new, own, pen_x);
  // The position sample draws a scale of its own, and the both sample pairs that move with the
  // orientation sample's turn, so its two changes can have different scales (a sweep's both
  // trial uses one). The samples only set the initial eta (find_initial_eta).
  LaneScales move_scales;
  const LanePoints x_new = trial_position(in, rng, movable, x, move_scales);
  const Doubles pen_new = position_energy<kExcluded>(in, th, x_new, movable);
  const Doubles d_ori = lanes::opaque(e_ori - e);
  const Doubles d_pos = lanes::opaque(energy_at<kPolarised>(nb, x_new, s, own, pen_new) - e);
  const Doubles d_both = lanes::opaque(energy_at<kPolarised>(nb, x_new, s_new, own, pen_new) - e);
  for (int l = 0; l < count; ++l) {
    out[3 * l] = d_ori[l];
    out[3 * l + 1] = d_pos[l];
    out[3 * l + 2] = d_both[l];
  }
}

template <bool kPolarised, bool kExcluded>
void sample_of(const Input& in, const CellIndex* cells, std::size_t count, std::uint64_t seed,
               double* out) {
  for (std::size_t i = 0; i < count; i += kWidth) {
    sample_lanes<kPolarised, kExcluded>(in, cells + i,
                                        count - i < std::size_t(kWidth) ? int(count - i) : kWidth,
                                        seed, out + 3 * i);
  }
}

void sample(const Input& in, const CellIndex* cells, std::size_t count, std::uint64_t seed,
            double* out) {
  const bool polarised = in.polarisation_cost != nullptr;
  const bool excluded = in.tetrahedron_slots != nullptr;
  if (polarised) {
    if (excluded) return sample_of<true, true>(in, cells, count, seed, out);
    return sample_of<true, false>(in, cells, count, seed, out);
  }
  if (excluded) return sample_of<false, true>(in, cells, count, seed, out);
  return sample_of<false, false>(in, cells, count, seed, out);
}

template <bool kPolarised, bool kExcluded>
double energy_change_of(const Input& in, CellIndex cell, const double* x_new, const double* s_new) {
  // The cell goes into lane cell mod kWidth and other cells, unmoved, into the other lanes, so that
  // a lane mixed up anywhere in the kernel shows in the result. The cells need not share a colour:
  // nothing is written.
  const int target = int(cell % kWidth);
  const auto n = std::int64_t(in.cells);
  LaneNeighbourhood nb;
  LaneCache cur;
  LaneTetrahedra th;
  LanePoints x0, s0;
  CellIndex cells[kWidth];
  for (int l = 0; l < kWidth; ++l) {
    cells[l] = l == target ? cell : CellIndex((std::int64_t(cell) + 7 * (l + 1)) % n);
  }
  load_cells(in, cells, x0, s0);
  Doubles p0 = lanes::broadcast(1.0);
  if constexpr (kPolarised) {
    for (int l = 0; l < kWidth; ++l) p0[l] = in.rows[kRowDoubles * std::size_t(cells[l]) + 6];
  }
  const LaneEnd own = end_of(in, p0);
  gather<kPolarised>(in, cells, nb);
  if constexpr (kExcluded) gather_tetrahedra(in, cells, nb, th);
  LanePoints x1 = x0, s1 = s0;
  x1.x[target] = x_new[0];
  x1.y[target] = x_new[1];
  x1.z[target] = x_new[2];
  s1.x[target] = s_new[0];
  s1.y[target] = s_new[1];
  s1.z[target] = s_new[2];
  const Masks all = all_lanes();
  fill_cache<kPolarised>(nb, x0, cur);
  const Doubles pen0 = position_energy<kExcluded>(in, th, x0, all);
  const Doubles e0 = energy_from_cache<kPolarised>(nb, cur, s0, own, pen0);
  const bool same_position =
      x_new[0] == x0.x[target] && x_new[1] == x0.y[target] && x_new[2] == x0.z[target];
  if (same_position) {
    return lanes::opaque(energy_from_cache<kPolarised>(nb, cur, s1, own, pen0) - e0)[target];
  }
  return lanes::opaque(
      energy_at<kPolarised>(nb, x1, s1, own, position_energy<kExcluded>(in, th, x1, all)) -
      e0)[target];
}

double energy_change(const Input& in, CellIndex cell, const double* x_new, const double* s_new) {
  const bool polarised = in.polarisation_cost != nullptr;
  const bool excluded = in.tetrahedron_slots != nullptr;
  if (polarised) {
    if (excluded) return energy_change_of<true, true>(in, cell, x_new, s_new);
    return energy_change_of<true, false>(in, cell, x_new, s_new);
  }
  if (excluded) return energy_change_of<false, true>(in, cell, x_new, s_new);
  return energy_change_of<false, false>(in, cell, x_new, s_new);
}

// dE/dx_i and the tangent part of dE/ds_i of kWidth cells, one per lane: spring::Spring's
// gradient per slot, summed in slot order, as energy_gradient (core/energy.h) sums it per cell
// (empty and padding slots have k = 0 and add exact zeros to sums that start at +0).
template <bool kPolarised, bool kExcluded>
CONDOR_SWEEP_INLINE void gradient_lanes(const Input& in, const CellIndex* cells, int count,
                                        double* grad_x, double* grad_s, double* cell_energy) {
  LanePoints p, q;
  load_cells(in, cells, p, q);
  const LaneVector xi = vector_of(p), si = vector_of(q);
  const CellIndex* neighbour[kWidth];
  Words bits;
  for (int l = 0; l < kWidth; ++l) {
    neighbour[l] = in.neighbour + std::size_t(cells[l]) * kSlotStride;
    bits[l] = in.kind_bits[cells[l]];
  }
  const double full_k[3] = {2.0 * in.half_k[0], 2.0 * in.half_k[1], 0.0};
  const double uniform_d[3] = {in.uniform_delta, in.uniform_delta, 0.0};
  const Words one = lanes::broadcast_word(1);
  const Doubles zero = lanes::broadcast(0.0);
  Doubles gx = zero, gy = zero, gz = zero, hx = zero, hy = zero, hz = zero, e = zero;
  Doubles p_own = lanes::broadcast(1.0);
  if constexpr (kPolarised) {
    for (int l = 0; l < kWidth; ++l) p_own[l] = in.rows[kRowDoubles * std::size_t(cells[l]) + 6];
  }
  const LaneEnd own = end_of(in, p_own);
  for (int n = 0; n < kSlots; ++n) {
    const double* row[kWidth];
    for (int l = 0; l < kWidth; ++l) row[l] = in.rows + kRowDoubles * std::size_t(neighbour[l][n]);
    Doubles column[6];
    transpose_rows(row, column);
    const Masks nearest = ((bits >> n) & one) != 0;
    const Masks next_nearest = ((bits >> (32 + n)) & one) != 0;
    const Doubles k = by_kind(nearest, next_nearest, full_k);
    const Doubles l0 = by_kind(nearest, next_nearest, in.rest_length);
    Doubles d = by_kind(nearest, next_nearest, uniform_d);
    if (in.delta != nullptr) {
      for (int l = 0; l < kWidth; ++l) d[l] = in.delta[std::size_t(cells[l]) * kSlotStride + n];
    }
    const LaneSpan span(xi, {column[0], column[1], column[2]});
    const LaneVector u = span.direction();
    spring::SpringGradient<Doubles> g;
    if constexpr (kPolarised) {
      Doubles pj;
      for (int l = 0; l < kWidth; ++l) pj[l] = row[l][6];
      g = LaneSpring{k, l0, d}.gradient(span, u, si, {column[3], column[4], column[5]}, own,
                                        end_of(in, pj));
    } else {
      g = LaneSpring{k, l0, d}.gradient(span, u, si, {column[3], column[4], column[5]});
    }
    e += LaneSpring::half_energy(g);  // the other half is the spring's other cell's
    gx -= g.dx_j.x;                   // dE/dx_i = -dE/dx_j
    gy -= g.dx_j.y;
    gz -= g.dx_j.z;
    hx -= g.w_i * u.x;  // dE/ds_i = -w_i l^
    hy -= g.w_i * u.y;
    hz -= g.w_i * u.z;
  }
  if constexpr (kPolarised) {
    Doubles mu;
    for (int l = 0; l < kWidth; ++l) mu[l] = in.polarisation_cost[cells[l]];
    e += mu * p_own;
  }
  if constexpr (kExcluded) {  // the excluded volume of the cells' tetrahedra
    const LaneTetrahedron tet{lanes::broadcast(in.tetrahedron_h),
                              lanes::broadcast(in.tetrahedron_w)};
    for (int t = 0; t < kTetrahedra; ++t) {
      alignas(64) double v[3][3][kWidth];  // [vertex][axis][lane]
      Masks present;
      for (int l = 0; l < kWidth; ++l) {
        const std::uint8_t* slots =
            in.tetrahedron_slots + (std::size_t(cells[l]) * kTetrahedra + std::size_t(t)) * 3;
        present[l] = (in.tetrahedron_bits[cells[l]] >> t) & 1u ? -1 : 0;
        for (int k = 0; k < 3; ++k) {
          const double* row = in.rows + kRowDoubles * std::size_t(neighbour[l][slots[k]]);
          for (int a = 0; a < 3; ++a) v[k][a][l] = row[a];
        }
      }
      const auto vertex = [&](int k) __attribute__((always_inline)) {
        return LaneVector{load(v[k][0]), load(v[k][1]), load(v[k][2])};
      };
      const tetrahedron::TetrahedronGradient<Doubles> g =
          tet.gradient(xi, vertex(0), vertex(1), vertex(2));
      gx += lanes::select(present, g.dx_a.x, zero);
      gy += lanes::select(present, g.dx_a.y, zero);
      gz += lanes::select(present, g.dx_a.z, zero);
      e += lanes::select(present, 0.25 * g.energy, zero);  // each of its 4 cells holds a quarter
    }
  }
  const Doubles t = hx * q.x + hy * q.y + hz * q.z;  // tangent to the sphere at s_i
  const Doubles out[6] = {lanes::opaque(gx),           lanes::opaque(gy),
                          lanes::opaque(gz),           lanes::opaque(hx - t * q.x),
                          lanes::opaque(hy - t * q.y), lanes::opaque(hz - t * q.z)};
  for (int l = 0; l < count; ++l) {
    double* gxc = grad_x + 3 * std::size_t(cells[l]);
    double* gsc = grad_s + 3 * std::size_t(cells[l]);
    for (int a = 0; a < 3; ++a) {
      gxc[a] = out[a][l];
      gsc[a] = out[3 + a][l];
    }
  }
  if (cell_energy != nullptr) {
    const Doubles energy = lanes::opaque(e);
    for (int l = 0; l < count; ++l) cell_energy[cells[l]] = energy[l];
  }
}

template <bool kPolarised, bool kExcluded>
void gradient_of(const Input& in, CellIndex lo, CellIndex hi, double* grad_x, double* grad_s,
                 double* cell_energy) {
  for (CellIndex c = lo; c < hi; c += kWidth) {
    const int count = hi - c < kWidth ? int(hi - c) : kWidth;
    CellIndex cells[kWidth];
    for (int l = 0; l < kWidth; ++l) cells[l] = c + (l < count ? l : 0);
    gradient_lanes<kPolarised, kExcluded>(in, cells, count, grad_x, grad_s, cell_energy);
  }
}

void gradient(const Input& in, CellIndex lo, CellIndex hi, double* grad_x, double* grad_s,
              double* cell_energy) {
  const bool polarised = in.polarisation_cost != nullptr;
  const bool excluded = in.tetrahedron_slots != nullptr;
  if (polarised) {
    if (excluded) return gradient_of<true, true>(in, lo, hi, grad_x, grad_s, cell_energy);
    return gradient_of<true, false>(in, lo, hi, grad_x, grad_s, cell_energy);
  }
  if (excluded) return gradient_of<false, true>(in, lo, hi, grad_x, grad_s, cell_energy);
  return gradient_of<false, false>(in, lo, hi, grad_x, grad_s, cell_energy);
}

}  // namespace

extern const Entry CONDOR_KERNEL_ENTRY;
const Entry CONDOR_KERNEL_ENTRY = {CONDOR_STRINGIFY(CONDOR_LANES_ISA), visit_cells, sample,
                                   energy_change, gradient};

}  // namespace condor::sweep_kernel
