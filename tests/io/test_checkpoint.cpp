#include "lbdem/io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "test_helpers.hpp"

namespace {

using lbdem::InputError;
using lbdem::io::CheckpointReader;
using lbdem::io::CheckpointWriter;

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

struct State {
  std::int64_t step = 0;
  double time = 0;
  std::vector<double> f;
  std::vector<float> x;
  std::vector<std::uint64_t> pair_keys;
  std::string label;
};

State sample() {
  State s;
  s.step = 123456789012;
  s.time = 1.0 / 3.0;
  s.f.resize(1000);
  for (std::size_t k = 0; k < s.f.size(); ++k) s.f[k] = std::sin(0.1 * static_cast<double>(k));
  s.f[7] = std::numeric_limits<double>::quiet_NaN();  // bit patterns survive, NaN included
  s.f[8] = -0.0;
  s.x = {1.5F, -2.25F, 3e-38F};
  s.pair_keys = {0, (std::uint64_t{1} << 63) + 5};
  s.label = "dense packing, run 3";
  return s;
}

void save(const std::filesystem::path& p, const State& s, std::uint64_t version = 2) {
  CheckpointWriter w(p, "test-state", version);
  w.write("step", s.step);
  w.write("time", s.time);
  w.write("f", s.f);
  w.write("x", std::span<const float>(s.x));
  w.write("pair_keys", s.pair_keys);
  w.write("label", s.label);
  w.commit();
}

TEST(Checkpoint, RoundTripIsBitwise) {
  const auto p = lbdem_io_test::scratch_dir() / "sub" / "state.ckp";
  const State s = sample();
  save(p, s);
  EXPECT_FALSE(std::filesystem::exists(p.string() + ".tmp"));
  const CheckpointReader r(p, "test-state");
  EXPECT_EQ(r.version(), 2U);
  EXPECT_EQ(r.kind(), "test-state");
  State b;
  r.read("step", b.step);
  r.read("time", b.time);
  b.f = r.read_vector<double>("f");
  b.x.resize(r.count("x"));
  r.read("x", std::span<float>(b.x));
  b.pair_keys = r.read_vector<std::uint64_t>("pair_keys");
  b.label = r.read_string("label");
  EXPECT_EQ(b.step, s.step);
  EXPECT_EQ(std::memcmp(&b.time, &s.time, sizeof(double)), 0);
  ASSERT_EQ(b.f.size(), s.f.size());
  EXPECT_EQ(std::memcmp(b.f.data(), s.f.data(), s.f.size() * sizeof(double)), 0);
  EXPECT_EQ(b.x, s.x);
  EXPECT_EQ(b.pair_keys, s.pair_keys);
  EXPECT_EQ(b.label, s.label);
  EXPECT_TRUE(r.has("f"));
  EXPECT_FALSE(r.has("g"));
}

TEST(Checkpoint, ReadErrorsNameTheProblem) {
  const auto p = lbdem_io_test::scratch_dir() / "state.ckp";
  save(p, sample());
  const std::string ps = p.string();
  EXPECT_EQ(error_of([&] { CheckpointReader r(p, "fluid"); }),
            "lbdem: checkpoint '" + ps + "' holds 'test-state', expected 'fluid'");
  const CheckpointReader r(p, "test-state");
  std::vector<double> small(10);
  EXPECT_EQ(error_of([&] { r.read("f", std::span<double>(small)); }),
            "lbdem: checkpoint '" + ps + "' record 'f' has 1000 elements, the destination 10");
  std::vector<float> wrong(1000);
  EXPECT_EQ(error_of([&] { r.read("f", std::span<float>(wrong)); }),
            "lbdem: checkpoint '" + ps + "' record 'f' holds float64, read as float32");
  EXPECT_EQ(error_of([&] { (void)r.read_vector<double>("g"); }),
            "lbdem: checkpoint '" + ps + "' has no record 'g'");
  std::int32_t step32 = 0;
  EXPECT_THROW(r.read("step", step32), InputError);
  EXPECT_EQ(error_of([] { CheckpointReader r2("/nonexistent/x.ckp", "k"); }),
            "lbdem: cannot open checkpoint '/nonexistent/x.ckp'");
}

TEST(Checkpoint, CorruptionAndTruncationAreDetected) {
  const auto dir = lbdem_io_test::scratch_dir();
  const auto p = dir / "state.ckp";
  save(p, sample());
  const std::string bytes = lbdem_io_test::slurp(p);
  auto write = [&](const std::string& b) {
    std::ofstream os(p, std::ios::binary | std::ios::trunc);
    os << b;
  };
  // Flip one bit in the middle of the population array: that record's read fails.
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x10);
  write(flipped);
  {
    const CheckpointReader r(p, "test-state");
    EXPECT_NE(error_of([&] { (void)r.read_vector<double>("f"); }).find("is corrupt (checksum"),
              std::string::npos);
    std::int64_t step = 0;
    EXPECT_NO_THROW(r.read("step", step));  // other records are intact
  }
  // A changed schema version in the header.
  std::string header = bytes;
  header[8 + 4 + 1 + 4 + 10] ^= 1;  // first byte of the version after "test-state"
  write(header);
  EXPECT_NE(error_of([&] { CheckpointReader r(p, "test-state"); }).find("header checksum"),
            std::string::npos);
  // Truncated files, anywhere.
  for (std::size_t cut : {std::size_t{4}, std::size_t{30}, bytes.size() / 2, bytes.size() - 1}) {
    write(bytes.substr(0, cut));
    EXPECT_THROW(CheckpointReader(p, "test-state"), InputError) << cut;
  }
  write("not a checkpoint at all");
  EXPECT_NE(error_of([&] { CheckpointReader r(p, "test-state"); }).find("not an lbdem checkpoint"),
            std::string::npos);
}

TEST(Checkpoint, UncommittedWriterKeepsThePreviousFile) {
  const auto p = lbdem_io_test::scratch_dir() / "state.ckp";
  State s = sample();
  save(p, s, 1);
  {
    CheckpointWriter w(p, "test-state", 9);
    w.write("step", std::int64_t{-1});
    // destroyed without commit(), e.g. by an exception mid-write
  }
  EXPECT_FALSE(std::filesystem::exists(p.string() + ".tmp"));
  EXPECT_EQ(CheckpointReader(p, "test-state").version(), 1U);
}

TEST(Checkpoint, WriterMistakes) {
  const auto p = lbdem_io_test::scratch_dir() / "state.ckp";
  CheckpointWriter w(p, "k", 1);
  w.write("a", 1.0);
  EXPECT_EQ(error_of([&] { w.write("a", 2.0); }), "lbdem: checkpoint record 'a' written twice");
  EXPECT_THROW(w.write("", 2.0), InputError);
  w.commit();
  EXPECT_THROW(w.commit(), InputError);
  EXPECT_THROW(w.write("b", 2.0), InputError);
}

}  // namespace

namespace {

// Found by tests/fuzz/fuzz_checkpoint (UBSan: memcpy from a null pointer): reading an empty record
// into an empty vector passed its null data() to memcpy.
TEST(Checkpoint, EmptyRecordsReadBack) {
  const auto path = lbdem_io_test::scratch_dir() / "empty.ckp";
  {
    CheckpointWriter w(path, "test-state", 1);
    w.write("f", std::vector<double>{});
    w.write("label", "");
    w.commit();
  }
  const CheckpointReader r(path, "test-state");
  EXPECT_EQ(r.count("f"), 0U);
  EXPECT_TRUE(r.read_vector<double>("f").empty());
  EXPECT_EQ(r.read_string("label"), "");
  EXPECT_NE(
      error_of([&] { (void)r.read_vector<float>("f"); }).find("holds float64, read as float32"),
      std::string::npos);
}

}  // namespace
