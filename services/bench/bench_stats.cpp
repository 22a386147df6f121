#include "bench/bench_stats.hpp"

#include <algorithm>
#include <cmath>

namespace cosim::bench {

Distribution distribution(std::vector<double> values) {
  Distribution d;
  if (values.empty()) return d;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  // Nearest rank: the smallest value with at least p of the samples at or below it.
  const auto rank = [&](double p) {
    const auto r = static_cast<std::size_t>(std::ceil(p * static_cast<double>(n)));
    return values[std::clamp<std::size_t>(r, 1, n) - 1];
  };
  d.count = n;
  d.median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  double sum = 0.0;
  for (const double v : values) sum += v;
  d.mean = sum / static_cast<double>(n);
  d.p99 = rank(0.99);
  d.min = values.front();
  d.max = values.back();
  return d;
}

double median_of(std::vector<double> values) { return distribution(std::move(values)).median; }

}  // namespace cosim::bench
