#pragma once
// Order statistics for reports: medians and the paper's box plots (Sec. III-C).
#include <vector>

namespace ihm::scoring {

// The p-quantile (0 <= p <= 1) by linear interpolation between order statistics (Hyndman & Fan
// type 7, as numpy.percentile and matplotlib's box plots use). Requires a non-empty input.
double Quantile(std::vector<double> values, double p);
double Median(const std::vector<double>& values);

// A box as the paper defines it: the middle line is the median, the box spans the first to third
// quartile, the whiskers end at the most extreme data points within 1.5 IQR of the box, and
// everything beyond is an outlier drawn as a point.
struct BoxStats {
  int count = 0;
  double median = 0.0;
  double q1 = 0.0;
  double q3 = 0.0;
  double whisker_low = 0.0;
  double whisker_high = 0.0;
  std::vector<double> outliers;
};
BoxStats ComputeBox(const std::vector<double>& values);

}  // namespace ihm::scoring
