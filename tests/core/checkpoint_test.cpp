#include "core/checkpoint.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "core/analytic_region.h"
#include "core/error.h"

#include "test_shapes.h"

namespace condor {
namespace {

TEST(Checkpoint, RoundTripsEveryField) {
  const auto region = testing::small_box(100.0, 2, 2, 2);
  const Model m = make_model(region, testing::params(100.0, 0.3));
  AnnealCheckpoint c;
  c.model_fingerprint = model_fingerprint(m);
  c.cells = m.lattice.cells();
  c.preset = "paper";
  c.seed = 77;
  c.run = 2;
  c.stage = 1;
  c.sweep = 123;
  c.eta0 = 4.5;
  c.position_range = 0.25;
  c.orientation_range = 1e-3;
  c.trial_moves = 1u << 20;
  c.seconds = 3.5;
  c.state = cast_state(m.lattice, 1);
  c.has_best = true;
  c.best_energy = 17.25;
  c.best = cast_state(m.lattice, 2);
  const AnnealCheckpoint d = decode_checkpoint(encode_checkpoint(c));
  EXPECT_EQ(d.model_fingerprint, c.model_fingerprint);
  EXPECT_EQ(d.preset, "paper");
  EXPECT_EQ(d.seed, 77u);
  EXPECT_EQ(d.run, 2u);
  EXPECT_EQ(d.stage, 1u);
  EXPECT_EQ(d.sweep, 123u);
  EXPECT_EQ(d.eta0, 4.5);
  EXPECT_EQ(d.position_range, 0.25);
  EXPECT_EQ(d.orientation_range, 1e-3);
  EXPECT_EQ(d.trial_moves, 1u << 20);
  EXPECT_TRUE(d.state.positions == c.state.positions);
  EXPECT_TRUE(d.state.orientations == c.state.orientations);
  EXPECT_TRUE(d.has_best);
  EXPECT_EQ(d.best_energy, 17.25);
  EXPECT_TRUE(d.best.orientations == c.best.orientations);
}

TEST(Checkpoint, DetectsDamage) {
  const auto region = testing::small_box(100.0, 2, 2, 2);
  const Model m = make_model(region, testing::params(100.0, 0.3));
  AnnealCheckpoint c;
  c.cells = m.lattice.cells();
  c.state = cast_state(m.lattice, 1);
  const std::string bytes = encode_checkpoint(c);
  EXPECT_THROW(decode_checkpoint(""), InvalidInput);
  EXPECT_THROW(decode_checkpoint("not a checkpoint at all"), InvalidInput);
  EXPECT_THROW(decode_checkpoint(bytes.substr(0, bytes.size() - 1)), InvalidInput);
  for (std::size_t i = 12; i < bytes.size(); i += bytes.size() / 17) {
    std::string b = bytes;
    b[i] ^= 0x01;
    EXPECT_THROW(decode_checkpoint(b), InvalidInput) << "byte " << i;
  }
  // A checkpoint of the previous format version is refused by name, before its checksum.
  std::string old = bytes;
  const std::uint32_t previous = kCheckpointVersion - 1;
  std::memcpy(old.data() + 8, &previous, sizeof(previous));
  try {
    decode_checkpoint(old);
    ADD_FAILURE() << "an old format version was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("format version " + std::to_string(previous) +
                                         " is not supported"),
              std::string::npos)
        << e.what();
  }
}

TEST(Checkpoint, FingerprintSeesTheModel) {
  const auto region = testing::small_box(100.0, 2, 2, 2);
  const Model a = make_model(region, testing::params(100.0, 0.3));
  Model b = a;
  EXPECT_EQ(model_fingerprint(a), model_fingerprint(b));
  b.lattice.delta[0] = 0.31;
  EXPECT_NE(model_fingerprint(a), model_fingerprint(b));
  b = a;
  b.penalty *= 2;
  EXPECT_NE(model_fingerprint(a), model_fingerprint(b));
}

}  // namespace
}  // namespace condor
