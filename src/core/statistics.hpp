#pragma once
// The one percentile every figure of stepaside uses (timings, errors): linear interpolation
// between the two closest ranks, so the median of an even count is the mean of the middle two
// (numpy's default, "type 7").

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace stepaside {

/// The q-quantile (q in [0, 1], clamped) of `values`; NaN when there are none.
inline double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace stepaside
