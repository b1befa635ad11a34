// Block-average statistics: exact values on constructed series.
#include "furrow/scenarios/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace furrow::scenarios {
namespace {

TEST(Stats, ConstantSeries) {
  std::vector<double> v(100, 3.0);
  const Stat s = block_stat(v, 10);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.sd, 0.0);
  EXPECT_DOUBLE_EQ(s.standard_error, 0.0);
  EXPECT_EQ(s.blocks, 10);
}

TEST(Stats, BlockMeansGiveStandardError) {
  // Blocks of 10 samples with block means 0, 1, ..., 9: SD of the means = sqrt(55/6).
  std::vector<double> v;
  for (int b = 0; b < 10; ++b)
    for (int i = 0; i < 10; ++i) v.push_back(b + (i % 2 == 0 ? 0.5 : -0.5));
  const Stat s = block_stat(v, 10);
  EXPECT_NEAR(s.mean, 4.5, 1e-12);
  EXPECT_NEAR(s.standard_error, std::sqrt(55.0 / 6.0) / std::sqrt(10.0), 1e-12);
}

TEST(Stats, ShortSeriesFallsBack) {
  const std::vector<double> v{1, 2, 3};
  const Stat s = block_stat(v, 10);
  EXPECT_EQ(s.blocks, 1);
  EXPECT_NEAR(s.standard_error, 1.0 / std::sqrt(3.0), 1e-12);
  EXPECT_EQ(block_stat(std::vector<double>{}, 10).blocks, 0);
}

}  // namespace
}  // namespace furrow::scenarios
