// Checkpoint files: the state writer and reader round-trip every kind of field (a random stream
// continues exactly), and a truncated, corrupt or foreign file is refused with an error naming it.
#include "facl/checkpoint.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace tdswitch::facl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

Checkpoint sample() {
  StateWriter w;
  w.put(std::int32_t{42});
  w.put(3.25);
  w.put(true);
  w.put_string("diana");
  Eigen::VectorXd v(3);
  v << 1.0, -2.5, 1e-300;
  w.put_vector(v);
  w.put_doubles({0.5, 0.25});
  w.put_bytes({1, 0, 1});
  Rng rng = make_rng(7, "llp/diana");
  for (int i = 0; i < 1000; ++i) rng();
  w.put_rng(rng);
  Checkpoint c;
  c.add("state", w.bytes());
  c.add("empty", "");
  return c;
}

TEST(Checkpoint, FieldsAndRandomStreamsRoundTrip) {
  const Checkpoint c = parse_checkpoint(checkpoint_bytes(sample()), "test");
  ASSERT_TRUE(c.has("state"));
  ASSERT_TRUE(c.has("empty"));
  StateReader r(c.section("state", "test"), "test");
  EXPECT_EQ(r.get<std::int32_t>(), 42);
  EXPECT_EQ(r.get<double>(), 3.25);
  EXPECT_TRUE(r.get<bool>());
  EXPECT_EQ(r.get_string(), "diana");
  const Eigen::VectorXd v = r.get_vector(3);
  EXPECT_EQ(v[2], 1e-300);
  EXPECT_EQ(r.get_doubles(), (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(r.get_bytes(), (std::vector<std::uint8_t>{1, 0, 1}));
  Rng loaded;
  r.get_rng(loaded);
  r.expect_end();
  Rng expected = make_rng(7, "llp/diana");
  for (int i = 0; i < 1000; ++i) expected();
  for (int i = 0; i < 100; ++i) ASSERT_EQ(loaded(), expected());  // the stream goes on where it was saved
}

TEST(Checkpoint, AVectorOfAnotherSizeIsRefused) {
  const Checkpoint c = parse_checkpoint(checkpoint_bytes(sample()), "test");
  StateReader r(c.section("state", "test"), "test");
  r.get<std::int32_t>();
  r.get<double>();
  r.get<bool>();
  r.get_string();
  EXPECT_THAT([&] { r.get_vector(4); }, ::testing::ThrowsMessage<CheckpointError>(HasSubstr("another rule base")));
}

TEST(Checkpoint, TruncatedCorruptAndForeignFilesAreRefused) {
  const std::string good = checkpoint_bytes(sample());
  for (const size_t cut : {size_t{0}, size_t{10}, good.size() / 2, good.size() - 1})
    EXPECT_THAT([&] { parse_checkpoint(good.substr(0, cut), "f.ckpt"); },
                ::testing::ThrowsMessage<CheckpointError>(HasSubstr("checkpoint f.ckpt:")))
        << "cut at " << cut;
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  EXPECT_THAT([&] { parse_checkpoint(flipped, "f.ckpt"); },
              ::testing::ThrowsMessage<CheckpointError>(HasSubstr("checksum mismatch")));
  EXPECT_THAT([&] { parse_checkpoint(good.substr(0, good.size() - 3), "f.ckpt"); },
              ::testing::ThrowsMessage<CheckpointError>(HasSubstr("truncated")));
  std::string policy = good;
  policy.replace(0, 8, "TDSWPOL\n");
  EXPECT_THAT([&] { parse_checkpoint(policy, "f.ckpt"); },
              ::testing::ThrowsMessage<CheckpointError>(HasSubstr("not a tdswitch checkpoint")));
  const Checkpoint c = parse_checkpoint(good, "f.ckpt");
  EXPECT_THAT([&] { c.section("driver", "f.ckpt"); }, ::testing::ThrowsMessage<CheckpointError>(HasSubstr("no section 'driver'")));
  StateReader r(c.section("empty", "f.ckpt"), "f.ckpt (empty)");
  EXPECT_THAT([&] { r.get<double>(); }, ::testing::ThrowsMessage<CheckpointError>(HasSubstr("ends early")));
}

TEST(Checkpoint, WrittenAtomicallyAndReadBack) {
  const fs::path dir = fs::temp_directory_path() / ("tdswitch-checkpoint-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_checkpoint(dir / "a.ckpt", sample());
  EXPECT_EQ(read_checkpoint(dir / "a.ckpt").sections, sample().sections);
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);  // no temporary left behind
  EXPECT_THAT([&] { read_checkpoint(dir); }, ::testing::ThrowsMessage<CheckpointError>(HasSubstr("not a regular file")));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tdswitch::facl
