// Numeric CSV tables as the reference data ships them, and reference profiles: round trip with
// CsvWriter, the shipped Zick & Homsy table (tests/data/zick_homsy_drag_dilute.csv, its values
// as printed in J. Fluid Mech. 115:13, Table 2), interpolation and deviation, and the errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "lbdem/io/csv.hpp"
#include "lbdem/io/csv_reader.hpp"
#include "lbdem/io/reference_profile.hpp"
#include "test_helpers.hpp"

namespace {
using namespace lbdem;
using lbdem_io_test::scratch_dir;

TEST(CsvTable, RoundTripWithTheWriterBitForBit) {
  const auto path = scratch_dir() / "t.csv";
  const std::vector<double> xs{0.1, -2.5e-300, 1.0 / 3.0, 6.02214076e23};
  {
    io::CsvWriter w(path, {"i", "x"});
    for (std::size_t k = 0; k < xs.size(); ++k) w.row({double(k), xs[k]});
  }
  const io::CsvTable t = io::read_csv_table(path);
  ASSERT_EQ(t.rows(), xs.size());
  for (std::size_t k = 0; k < xs.size(); ++k) EXPECT_EQ(t.at(k, "x"), xs[k]);
  EXPECT_EQ(t.column("i")[3], 3.0);
}

TEST(CsvTable, ReadsTheShippedReferenceTable) {
  const io::CsvTable t =
      io::read_csv_table(std::string(LBDEM_TEST_DATA_DIR) + "/zick_homsy_drag_dilute.csv");
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.names(), (std::vector<std::string>{"phi", "chi", "K"}));
  EXPECT_DOUBLE_EQ(t.at(0, "K"), 2.008);
  EXPECT_DOUBLE_EQ(t.at(2, "phi"), 0.125);
}

TEST(CsvTable, ClearErrors) {
  const auto dir = scratch_dir();
  std::filesystem::create_directories(dir);
  auto write = [&](const char* name, const char* text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const auto bad = write("bad.csv", "# cite\na,b\n1,2\n3,x\n");
  try {
    (void)io::read_csv_table(bad);
    FAIL() << "no error for a non-numeric cell";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 4: 'x' in column 'b' is not a finite number"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)io::read_csv_table(write("short.csv", "a,b\n1\n")), InputError);
  EXPECT_THROW((void)io::read_csv_table(dir / "missing.csv"), InputError);
  const io::CsvTable t = io::read_csv_table(write("ok.csv", "a,b\n1,2\n"));
  try {
    (void)t.column("c");
    FAIL() << "no error for an unknown column";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'c' (columns: a, b)"), std::string::npos)
        << e.what();
  }
}

// Found by tests/fuzz/fuzz_csv_table (a table must hold finite numbers): from_chars reads "inf"
// and "nan", which the reader passed on as values.
TEST(CsvTable, NonFiniteCellsAreErrors) {
  const auto dir = scratch_dir();
  std::filesystem::create_directories(dir);
  for (const char* cell : {"inf", "-inf", "nan", "infinity"}) {
    const auto path = dir / "t.csv";
    std::ofstream(path) << "a,b\n1,2\n3," << cell << "\n";
    try {
      (void)io::read_csv_table(path);
      FAIL() << "no error for " << cell;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("line 3: '") + cell +
                                           "' in column 'b' is not a finite number"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(ReferenceProfile, InterpolatesAndSkipsListedPoints) {
  const std::vector<double> x{0, 0.5, 1}, y{0, 1, 4};
  EXPECT_DOUBLE_EQ(io::interpolate(x, y, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(io::interpolate(x, y, 0.75), 2.5);
  EXPECT_DOUBLE_EQ(io::interpolate(x, y, 2.0), 4.0);  // held beyond the ends
  const io::Profile ref{{0.25, 0.75}, {0.6, 2.0}};
  EXPECT_DOUBLE_EQ(io::max_deviation(x, y, ref), 0.5);
  EXPECT_DOUBLE_EQ(io::max_deviation(x, y, ref, {0.75}), 0.1);
}
}  // namespace
