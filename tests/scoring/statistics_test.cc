#include "scoring/statistics.h"

#include <gtest/gtest.h>

namespace ihm::scoring {
namespace {

// Reference values from numpy.percentile (linear interpolation), computed by hand here.
TEST(Quantile, LinearInterpolationBetweenOrderStatistics) {
  const std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(Median(v), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Median({7.0}), 7.0);
}

TEST(ComputeBox, WhiskersStopAtTheExtremeInliersAndOutliersArePoints) {
  const BoxStats box = ComputeBox({1, 2, 3, 4, 100});
  EXPECT_DOUBLE_EQ(box.median, 3);
  EXPECT_DOUBLE_EQ(box.q1, 2);
  EXPECT_DOUBLE_EQ(box.q3, 4);
  // IQR 2: fences at −1 and 7; 100 lies beyond.
  EXPECT_DOUBLE_EQ(box.whisker_low, 1);
  EXPECT_DOUBLE_EQ(box.whisker_high, 4);
  ASSERT_EQ(box.outliers.size(), 1u);
  EXPECT_DOUBLE_EQ(box.outliers[0], 100);
}

TEST(ComputeBox, NoOutliersMeansWhiskersAtMinAndMax) {
  // Q1 0.9, Q3 1.1: fences at 0.6 and 1.4 hold every value.
  const BoxStats box = ComputeBox({0.8, 0.9, 1.0, 1.1, 1.3});
  EXPECT_DOUBLE_EQ(box.whisker_low, 0.8);
  EXPECT_DOUBLE_EQ(box.whisker_high, 1.3);
  EXPECT_TRUE(box.outliers.empty());
  EXPECT_EQ(box.count, 5);
}

}  // namespace
}  // namespace ihm::scoring
