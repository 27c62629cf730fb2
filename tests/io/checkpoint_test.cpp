// Checkpoint files: exact round trip, and every kind of damage refused whole.
#include <gtest/gtest.h>

#include "sim/init/init.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/physics/world.hpp"

using namespace magbeads::sim;

namespace {

Params small_params() {
  Params p;
  p.cell.lx = p.cell.ly = 12e-3;
  p.init.n = 60;
  p.field.points = {{0.0, 0.03}};
  return p;
}

State running_state() {
  const Params p = small_params();
  World w(p, make_initial_state(p));
  EXPECT_TRUE(w.advance(500).ok());
  return w.state();
}

RunCursor cursor() {
  RunCursor c;
  c.csv_bytes = 12345;
  c.snapshots = 3;
  c.row_t = {0.0, 0.01, 0.02};
  c.row_ek = {1e-9, 2e-9, 3e-9};
  c.row_em = {4e-7, 5e-7, 6e-7};
  return c;
}

TEST(Checkpoint, RoundTripIsExact) {
  const State s = running_state();
  const RunCursor c = cursor();
  State s2;
  RunCursor c2;
  decode_checkpoint(encode_checkpoint(s, c), "ck", s2, c2);
  EXPECT_EQ(state_hash(s), state_hash(s2));
  EXPECT_EQ(s2.has_reference, s.has_reference);
  EXPECT_EQ(s2.ref_x, s.ref_x);
  EXPECT_EQ(c2.csv_bytes, c.csv_bytes);
  EXPECT_EQ(c2.snapshots, c.snapshots);
  EXPECT_EQ(c2.row_t, c.row_t);
  EXPECT_EQ(c2.row_ek, c.row_ek);
  EXPECT_EQ(c2.row_em, c.row_em);
}

TEST(Checkpoint, ContinuesBitForBit) {
  const Params p = small_params();
  World a(p, make_initial_state(p));
  ASSERT_TRUE(a.advance(700).ok());
  State restored;
  RunCursor c;
  decode_checkpoint(encode_checkpoint(a.state(), {}), "ck", restored, c);
  World b(p, restored);
  ASSERT_TRUE(a.advance(700).ok());
  ASSERT_TRUE(b.advance(700).ok());
  EXPECT_EQ(state_hash(a.state()), state_hash(b.state()));
}

TEST(Checkpoint, DamageIsRefused) {
  const std::string good = encode_checkpoint(running_state(), cursor());
  State s;
  RunCursor c;
  auto refused = [&](const std::string& bytes, const std::string& why) {
    try {
      decode_checkpoint(bytes, "ck.bin", s, c);
      ADD_FAILURE() << "accepted: " << why;
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find("ck.bin"), std::string::npos) << e.what();
    }
  };
  refused("", "empty");
  refused("hello world, not a checkpoint at all", "foreign");
  refused(good.substr(0, good.size() / 2), "truncated");
  for (const std::size_t at : {std::size_t{9}, good.size() / 3, good.size() - 5}) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    refused(bad, "flipped byte at " + std::to_string(at));
  }
  std::string extended = good;
  extended.insert(good.size() - 4, "xx");
  refused(extended, "bytes inserted");
}

}  // namespace
