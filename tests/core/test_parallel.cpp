#include "lbdem/core/parallel.hpp"

#include <gtest/gtest.h>

#include <vector>

TEST(ParallelFor, VisitsEveryIndexExactlyOnce) {
  std::vector<int> hits(10007, 0);
  lbdem::parallel_for(0, static_cast<lbdem::index_t>(hits.size()),
                      [&](lbdem::index_t i) { hits[static_cast<std::size_t>(i)] += 1; });
  for (int h : hits) ASSERT_EQ(h, 1);
  EXPECT_GE(lbdem::thread_count(), 1);
}

TEST(ParallelForWork, VisitsEveryIndexOnceBelowAndAboveTheSerialThreshold) {
  for (lbdem::index_t work : {lbdem::index_t{1}, 4 * lbdem::serial_work_threshold}) {
    std::vector<int> hits(5003, 0);
    lbdem::parallel_for_work(static_cast<lbdem::index_t>(hits.size()), work,
                             [&](lbdem::index_t i) { hits[static_cast<std::size_t>(i)] += 1; });
    for (int h : hits) ASSERT_EQ(h, 1) << "work " << work;
  }
}
