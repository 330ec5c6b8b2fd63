#include "core/slot_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>

#include "core/error.h"
#include "core/model.h"
#include "core/relaxer.h"

#include "test_shapes.h"

namespace condor {
namespace {

constexpr double kL0 = 100.0;

// Every slot row holds the lattice's neighbours in the lattice's order, with their spring kind,
// then padding that points at the cell itself.
void expect_rows_match(const Lattice& L, const SlotTable& t) {
  ASSERT_EQ(t.neighbour.size(), L.cells() * kSlotsPadded);
  ASSERT_EQ(t.kind.size(), L.cells() * kSlotsPadded);
  ASSERT_EQ(t.kind_bits.size(), L.cells());
  for (std::size_t c = 0; c < L.cells(); ++c) {
    const int count = L.neighbour_count[c];
    for (int q = 0; q < kSlotsPadded; ++q) {
      const std::size_t o = c * kSlotsPadded + std::size_t(q);
      if (q < count) {
        const std::size_t in = c * kMaxNeighbours + std::size_t(q);
        const auto sp = std::size_t(L.neighbour_spring[in]);
        EXPECT_EQ(t.neighbour[o], L.neighbour[in]) << "cell " << c << " slot " << q;
        EXPECT_EQ(t.kind[o], std::uint8_t(L.kind[sp])) << "cell " << c << " slot " << q;
        if (!t.uniform()) {
          EXPECT_EQ(t.delta[o], L.delta[sp]);
        }
      } else {
        EXPECT_EQ(t.neighbour[o], Index(c));
        EXPECT_EQ(t.kind[o], kSlotEmpty);
        if (!t.uniform()) {
          EXPECT_EQ(t.delta[o], 0.0);
        }
      }
      // The same kinds as bits: slot q nearest <=> bit q, next-nearest <=> bit 32 + q.
      const std::uint64_t bits = t.kind_bits[c];
      EXPECT_EQ((bits >> q) & 1u, t.kind[o] == kSlotNearest ? 1u : 0u) << "cell " << c;
      EXPECT_EQ((bits >> (32 + q)) & 1u, t.kind[o] == kSlotNextNearest ? 1u : 0u) << "cell " << c;
    }
  }
}

TEST(SlotTable, UniformDeltaKeepsOneValueAndThePerKindConstants) {
  const Model m = make_model(testing::small_box(kL0, 3, 3, 3), testing::params(kL0, 0.6));
  const SlotTable t = make_slot_table(m.lattice);
  EXPECT_TRUE(t.uniform());
  EXPECT_EQ(t.uniform_delta, 0.6);
  expect_rows_match(m.lattice, t);
  const Lattice& L = m.lattice;
  EXPECT_EQ(t.half_k[kSlotNearest], 0.5 * L.stiffness(SpringKind::nearest));
  EXPECT_EQ(t.half_k[kSlotNextNearest], 0.5 * L.stiffness(SpringKind::next_nearest));
  EXPECT_EQ(t.half_k[kSlotEmpty], 0.0);  // padding adds an exact 0
  EXPECT_EQ(t.rest_length[kSlotNextNearest], L.rest_length(SpringKind::next_nearest));
  EXPECT_EQ(t.half_l0_delta[kSlotNearest], 0.5 * L.rest_length(SpringKind::nearest) * 0.6);
  EXPECT_EQ(t.half_l0_delta[kSlotEmpty], 0.0);
  // Boundary cells of a small box have fewer than 18 springs: padding is exercised.
  EXPECT_LT(*std::min_element(L.neighbour_count.begin(), L.neighbour_count.end()), 18);
}

TEST(SlotTable, UnevenDeltaIsStoredPerSlot) {
  Model m = make_model(testing::small_box(kL0, 3, 3, 3), testing::params(kL0, 0.2));
  Eigen::VectorXd cell_delta(Index(m.lattice.cells()));
  for (Index c = 0; c < cell_delta.size(); ++c) cell_delta(c) = 0.1 + 0.8 * double(c % 7) / 7.0;
  set_cell_delta(m.lattice, cell_delta);
  const SlotTable t = make_slot_table(m.lattice);
  EXPECT_FALSE(t.uniform());
  expect_rows_match(m.lattice, t);
}

TEST(SlotTable, EveryCellWithAllItsSpringsHasTheFullKindBits) {
  // The lane kernel's shorter path for vectors of full cells relies on them sharing one pattern
  // of kinds (the slots keep the lattice's order), so check it on a lattice with many.
  const Model m = make_model(testing::small_box(kL0, 5, 4, 4), testing::params(kL0, 0.6));
  const SlotTable t = make_slot_table(m.lattice);
  ASSERT_NE(t.full_kind_bits, 0u);
  EXPECT_EQ(std::popcount(t.full_kind_bits & 0xffffffffu), 12) << "nearest springs";
  EXPECT_EQ(std::popcount(t.full_kind_bits >> 32), 6) << "next-nearest springs";
  std::size_t full = 0;
  for (std::size_t c = 0; c < m.lattice.cells(); ++c) {
    if (m.lattice.neighbour_count[c] != kMaxNeighbours) continue;
    EXPECT_EQ(t.kind_bits[c], t.full_kind_bits) << "cell " << c;
    ++full;
  }
  EXPECT_GT(full, 10u);
  // A lattice too small for any cell to have all its springs has no full pattern.
  const Model tiny = make_model(testing::small_box(kL0, 1, 1, 1), testing::params(kL0, 0.6));
  EXPECT_EQ(make_slot_table(tiny.lattice).full_kind_bits, 0u);
}

TEST(SlotTable, RelaxRefusesATableOfAnotherLattice) {
  const Model small = make_model(testing::small_box(kL0, 2, 2, 2), testing::params(kL0, 0.3));
  const Model large = make_model(testing::small_box(kL0, 3, 2, 2), testing::params(kL0, 0.3));
  State s = cast_state(small.lattice, 1);
  const SlotTable wrong = make_slot_table(large.lattice);
  EXPECT_THROW(relax(small, wrong, s), InvalidInput);
}

}  // namespace
}  // namespace condor
