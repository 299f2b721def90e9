#include "idmpc/experiments/statistics.hpp"

#include <algorithm>

#include "idmpc/error.hpp"

namespace idmpc::experiments {

double percentile(std::vector<double> x, double p) {
  if (!(p >= 0.0 && p <= 1.0)) fail("percentile: p must be in [0, 1], got ", p);
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  const double pos = p * static_cast<double>(x.size() - 1);
  const size_t k = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(k);
  return k + 1 < x.size() ? x[k] * (1.0 - f) + x[k + 1] * f : x[k];
}

TimingStats timingStats(const std::vector<double>& x) {
  TimingStats s;
  if (x.empty()) return s;
  double sum = 0.0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(x.size());
  s.median = percentile(x, 0.5);
  s.p99 = percentile(x, 0.99);
  s.max = *std::max_element(x.begin(), x.end());
  return s;
}

}  // namespace idmpc::experiments
