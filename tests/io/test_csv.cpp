#include "lbdem/io/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "test_helpers.hpp"

namespace {

using lbdem::io::CsvWriter;
using lbdem_io_test::scratch_dir;
using lbdem_io_test::slurp;

TEST(CsvWriter, HeaderNumbersAndTextAndParentDirectories) {
  const auto dir = scratch_dir();
  const auto path = dir / "a" / "b" / "series.csv";
  {
    CsvWriter w(path, {"step", "t", "phase"});
    w.row({1, 0.5, "fluid"});
    w.row({2L, 1.0, std::string("solid, dense")});
    const std::string label = "say \"hi\"";
    w.row({std::size_t{3}, -2.5e-300, label});
    EXPECT_EQ(w.rows(), 3U);
  }
  EXPECT_EQ(slurp(path),
            "step,t,phase\n1,0.5,fluid\n2,1,\"solid, dense\"\n3,-2.5e-300,\"say \"\"hi\"\"\"\n");
}

TEST(CsvWriter, DoublesRoundTripBitForBit) {
  const auto path = scratch_dir() / "x.csv";
  const std::vector<double> xs = {0.1,
                                  1.0 / 3.0,
                                  std::nextafter(1.0, 2.0),
                                  6.02214076e23,
                                  std::numeric_limits<double>::denorm_min(),
                                  -0.0};
  {
    CsvWriter w(path, {"x"});
    for (double x : xs) w.row({x});
  }
  const std::string text = slurp(path);
  const char* p = text.c_str() + 2;  // after "x\n"
  for (double x : xs) {
    char* end = nullptr;
    const double back = std::strtod(p, &end);
    EXPECT_EQ(back, x);
    EXPECT_EQ(std::signbit(back), std::signbit(x));
    p = end + 1;
  }
}

TEST(CsvWriter, NonFiniteAsNanAndInf) {
  const auto path = scratch_dir() / "nf.csv";
  {
    CsvWriter w(path, {"a", "b", "c"});
    const double inf = std::numeric_limits<double>::infinity();
    w.row({std::nan(""), inf, -inf});
  }
  EXPECT_EQ(slurp(path), "a,b,c\nnan,inf,-inf\n");
}

TEST(CsvWriter, RuntimeWidthRow) {
  const auto path = scratch_dir() / "span.csv";
  {
    CsvWriter w(path, {"a", "b"});
    const std::vector<double> v = {1.5, 2.5};
    w.row(v);
  }
  EXPECT_EQ(slurp(path), "a,b\n1.5,2.5\n");
}

TEST(CsvWriter, RowWidthMustMatchTheHeader) {
  const auto path = scratch_dir() / "w.csv";
  CsvWriter w(path, {"a", "b"});
  w.row({1.0, 2.0});
  try {
    w.row({1.0, 2.0, 3.0});
    FAIL();
  } catch (const lbdem::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "lbdem: CSV '" + path.string() +
                                         "': row 2 has 3 values but the header has 2 columns");
  }
  EXPECT_THROW(w.row(std::vector<double>{1.0}), lbdem::InputError);
}

TEST(CsvWriter, UnwritablePathIsAnInputError) {
  const auto dir = scratch_dir();
  std::filesystem::create_directories(dir);
  // A directory where the file should be.
  std::filesystem::create_directories(dir / "taken.csv");
  try {
    CsvWriter w(dir / "taken.csv", {"a"});
    FAIL();
  } catch (const lbdem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CsvWriter(dir / "e.csv", {}), lbdem::InputError);
}

// A restarted run continues a file: the header and the rows its checkpoint counted stay, rows
// written after the checkpoint (by the killed run) go, new rows follow.
TEST(CsvWriter, ContinuesAFileAfterItsFirstRows) {
  const auto path = scratch_dir() / "front.csv";
  {
    CsvWriter w(path, {"t", "x"});
    w.row({0.0, 1.5}), w.row({0.1, 2.5}), w.row({0.2, 3.5});
  }
  {
    CsvWriter w(path, {"t", "x"}, 2);
    EXPECT_EQ(w.rows(), 2U);
    w.row({0.2, 4.5});
  }
  EXPECT_EQ(slurp(path), "t,x\n0,1.5\n0.1,2.5\n0.2,4.5\n");
  EXPECT_THROW(CsvWriter(path, {"t", "y"}, 1), lbdem::InputError);  // another header
  EXPECT_THROW(CsvWriter(path, {"t", "x"}, 4), lbdem::InputError);  // fewer rows than kept
  EXPECT_THROW(CsvWriter(path.parent_path() / "none.csv", {"t"}, 0), lbdem::InputError);
}

}  // namespace
