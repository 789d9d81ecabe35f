// The per-particle / per-cell solid-fraction map.
#include "lbdem/coupling/coverage_map.hpp"

#include <gtest/gtest.h>

#include <array>
#include <numbers>
#include <vector>

namespace {
using lbdem::Vec;
using namespace lbdem::coupling;
using V3 = Vec<double, 3>;

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

TEST(CoverageMap, PerParticleVolumeAndPerCellSumsAgree) {
  CoverageMap<double, 3> map(CellGrid<3>{{24, 20, 22}, {false, false, false}});
  const std::vector<V3> c = {{8.3, 9.7, 10.1}, {12.1, 10.2, 10.4}};  // overlapping spheres
  const std::vector<double> r = {3.0, 2.5};
  map.build(c, r);
  EXPECT_NEAR(map.covered_volume(0), sphere_volume(3.0), 0.3);
  EXPECT_NEAR(map.covered_volume(1), sphere_volume(2.5), 0.3);
  // Summing cell by cell counts every entry once.
  double by_cell = 0;
  int shared = 0;
  for (auto cell : map.covered_cells()) {
    by_cell += map.cell_coverage(cell);
    int n = 0;
    for (auto k = map.first_entry(cell); k >= 0; k = map.next_entry(k)) ++n;
    shared += n > 1 ? 1 : 0;
  }
  EXPECT_NEAR(by_cell, map.covered_volume(0) + map.covered_volume(1), 1e-9);
  EXPECT_GT(shared, 0) << "the spheres overlap, so some cells must list both";
}

TEST(CoverageMap, WrapsAcrossPeriodicAxesAndClipsClosedOnes) {
  const double r = 2.0;
  CoverageMap<double, 3> periodic(CellGrid<3>{{16, 16, 16}, {true, true, true}});
  const std::vector<V3> c = {{-0.3, 15.6, 7.2}};  // straddles two periodic faces
  periodic.build(c, std::vector<double>{r});
  EXPECT_NEAR(periodic.covered_volume(0), sphere_volume(r), 0.3);
  for (const auto& e : periodic.cells_of(0)) {
    ASSERT_GE(e.cell, 0);
    ASSERT_LT(e.cell, 16 * 16 * 16);
  }
  // A closed box keeps only the inside part: a sphere centred on a face keeps about half.
  CoverageMap<double, 3> closed(CellGrid<3>{{16, 16, 16}, {false, false, false}});
  closed.build(std::vector<V3>{{-0.5, 8.0, 8.0}}, std::vector<double>{r});
  EXPECT_NEAR(closed.covered_volume(0), 0.5 * sphere_volume(r), 0.3);
}

// A padded grid (the fluid's ghost layer) shifts every index by the padding and covers no padding
// cell: a sphere straddling two periodic faces and a closed one, against the compact layout.
TEST(CoverageMap, PaddedGridIndexesCellsLikeTheFluidAndCoversNoPadding) {
  const std::array<bool, 3> axes{true, false, true};
  CoverageMap<double, 3> compact(CellGrid<3>{{12, 10, 14}, axes});
  CoverageMap<double, 3> padded(CellGrid<3>{{12, 10, 14}, axes, {1, 1, 1}});
  const std::vector<V3> c = {{0.2, 0.4, 13.1}};
  const std::vector<double> r = {2.6};
  compact.build(c, r);
  padded.build(c, r);
  const auto a = compact.cells_of(0), b = padded.cells_of(0);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 0u);
  for (std::size_t j = 0; j < a.size(); ++j) {
    const auto x = a[j].cell % 12, y = a[j].cell / 12 % 10, z = a[j].cell / 120;
    EXPECT_EQ(b[j].cell, (x + 1) + 14 * ((y + 1) + 12 * (z + 1)));
    EXPECT_EQ(b[j].eps, a[j].eps);
  }
  EXPECT_EQ(padded.covered_cells().size(), compact.covered_cells().size());
  EXPECT_EQ(padded.grid().cell_count(), 14 * 12 * 16);
}

TEST(CoverageMap, RebuildReusesStorageAndForgetsOldCells) {
  CoverageMap<double, 2> map(CellGrid<2>{{32, 32}, {true, true}});
  map.build(std::vector<Vec<double, 2>>{{5.0, 5.0}}, std::vector<double>{2.0});
  const auto old_cell = map.covered_cells()[0];
  map.build(std::vector<Vec<double, 2>>{{20.0, 20.0}}, std::vector<double>{2.0});
  EXPECT_EQ(map.first_entry(old_cell), -1);
  EXPECT_NEAR(map.covered_volume(0), std::numbers::pi * 4.0, 0.3);
}

TEST(CoverageMap, RejectsBadInput) {
  CoverageMap<double, 3> map(CellGrid<3>{{8, 8, 8}, {true, true, true}});
  EXPECT_THROW(
      {
        try {
          map.build(std::vector<V3>{{1, 1, 1}}, std::vector<double>{-1.0});
        } catch (const lbdem::InputError& e) {
          EXPECT_STREQ(e.what(),
                       "lbdem: CoverageMap::build: particle 0 has radius -1 cells, must be "
                       "positive and finite");
          throw;
        }
      },
      lbdem::InputError);
  EXPECT_THROW(map.build(std::vector<V3>{{1, 1, 1}}, std::vector<double>{}), lbdem::InputError);
  EXPECT_THROW((CoverageMap<double, 3>(CellGrid<3>{{8, 0, 8}, {}})), lbdem::InputError);
  using Map3 = CoverageMap<double, 3>;  // no comma inside the macro's argument
  const CellGrid<3> padded_badly{{8, 8, 8}, {}, {1, -1, 1}};
  EXPECT_THROW(
      {
        try {
          const Map3 bad(padded_badly);
        } catch (const lbdem::InputError& e) {
          EXPECT_STREQ(e.what(),
                       "lbdem: CoverageMap: grid padding along axis 1 is -1, must be >= 0");
          throw;
        }
      },
      lbdem::InputError);
}

}  // namespace
