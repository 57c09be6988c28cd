#include "scoring/statistics.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace ihm::scoring {

double Quantile(std::vector<double> values, double p) {
  IHM_DEMAND(!values.empty());
  std::sort(values.begin(), values.end());
  const double position = p * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

double Median(const std::vector<double>& values) { return Quantile(values, 0.5); }

BoxStats ComputeBox(const std::vector<double>& values) {
  BoxStats box;
  box.count = static_cast<int>(values.size());
  if (values.empty()) return box;
  box.median = Median(values);
  box.q1 = Quantile(values, 0.25);
  box.q3 = Quantile(values, 0.75);
  const double iqr = box.q3 - box.q1;
  const double low_fence = box.q1 - 1.5 * iqr, high_fence = box.q3 + 1.5 * iqr;
  box.whisker_low = box.q1;
  box.whisker_high = box.q3;
  bool any_inlier = false;
  for (double v : values) {
    if (v < low_fence || v > high_fence) {
      box.outliers.push_back(v);
      continue;
    }
    box.whisker_low = any_inlier ? std::min(box.whisker_low, v) : v;
    box.whisker_high = any_inlier ? std::max(box.whisker_high, v) : v;
    any_inlier = true;
  }
  // The extreme inliers lie outside the box or on it (the quartiles interpolate between data).
  box.whisker_low = std::min(box.whisker_low, box.q1);
  box.whisker_high = std::max(box.whisker_high, box.q3);
  std::sort(box.outliers.begin(), box.outliers.end());
  return box;
}

}  // namespace ihm::scoring
