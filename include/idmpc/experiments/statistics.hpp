#pragma once

#include <vector>

namespace idmpc::experiments {

/// The p-quantile (0 <= p <= 1) of x by linear interpolation between order statistics (the
/// sorted sample's positions 0 .. n-1, at p (n - 1)); 0 for an empty sample. The one
/// definition every experiment reports its median and p99 with.
double percentile(std::vector<double> x, double p);

/// Mean, median, p99 and max of a sample of update times (all 0 for an empty sample).
struct TimingStats {
  double mean = 0.0, median = 0.0, p99 = 0.0, max = 0.0;
};
TimingStats timingStats(const std::vector<double>& x);

}  // namespace idmpc::experiments
