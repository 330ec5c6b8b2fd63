#include "core/slot_table.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "core/error.h"

namespace condor {

SlotTable make_slot_table(const Lattice& L) {
  static_assert(kSlotsPadded >= kMaxNeighbours);
  const std::size_t n = L.cells();
  SlotTable t;
  const bool uniform =
      L.delta.empty() ||
      std::all_of(L.delta.begin(), L.delta.end(), [&](double d) { return d == L.delta.front(); });
  t.uniform_delta = L.delta.empty() ? 0.0 : L.delta.front();
  for (const std::uint8_t k : {kSlotNearest, kSlotNextNearest}) {
    const auto kind = static_cast<SpringKind>(k);
    t.half_k[k] = 0.5 * L.stiffness(kind);
    t.rest_length[k] = L.rest_length(kind);
    t.half_l0_delta[k] = uniform ? 0.5 * t.rest_length[k] * t.uniform_delta : 0.0;
  }
  t.rest_length[kSlotEmpty] = L.rest_length(SpringKind::nearest);
  t.neighbour.resize(n * kSlotsPadded);
  t.kind.resize(n * kSlotsPadded);
  t.kind_bits.resize(n);
  if (!uniform) t.delta.resize(n * kSlotsPadded);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t c) {
    const std::size_t in = c * kMaxNeighbours, out = c * kSlotsPadded;
    const int count = L.neighbour_count[c];
    CONDOR_CHECK(count <= kMaxNeighbours);
    std::uint64_t bits = 0;
    for (int q = 0; q < kSlotsPadded; ++q) {
      const std::size_t o = out + std::size_t(q);
      if (q < count) {
        const auto sp = std::size_t(L.neighbour_spring[in + std::size_t(q)]);
        t.neighbour[o] = L.neighbour[in + std::size_t(q)];
        t.kind[o] = static_cast<std::uint8_t>(L.kind[sp]);
        if (!uniform) t.delta[o] = L.delta[sp];
        bits |= std::uint64_t{1} << (t.kind[o] == kSlotNearest ? q : 32 + q);
      } else {
        t.neighbour[o] = Index(c);
        t.kind[o] = kSlotEmpty;
        if (!uniform) t.delta[o] = 0.0;
      }
    }
    t.kind_bits[c] = bits;
  });
  for (std::size_t c = 0; c < n; ++c) {
    if (L.neighbour_count[c] == kMaxNeighbours) {
      t.full_kind_bits = t.kind_bits[c];
      break;
    }
  }
  return t;
}

}  // namespace condor
