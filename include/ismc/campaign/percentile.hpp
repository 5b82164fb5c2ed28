#pragma once
/// @file
/// The percentile of a set of runs' values, one definition for `ismc sweep`'s summary.json, `ismc tune`'s p90
/// aggregate and the report's DLCC band: linear interpolation between order statistics (numpy.percentile's
/// default). Host-side.

#include <cmath>
#include <cstddef>
#include <vector>

namespace ismc {

/// The p-th percentile (0 <= p <= 100) of `sorted` (ascending, not empty).
inline double percentile_of_sorted(const std::vector<double>& sorted, double p) {
  const double x = p / 100.0 * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(x));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (x - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

}  // namespace ismc
