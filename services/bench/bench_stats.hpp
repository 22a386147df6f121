#pragma once
// Order statistics of the benchmark's samples.
#include <cstddef>
#include <vector>

namespace cosim::bench {

struct Distribution {
  std::size_t count = 0;
  double median = 0.0;
  double mean = 0.0;
  double p99 = 0.0;  ///< nearest rank
  double min = 0.0;
  double max = 0.0;
};

Distribution distribution(std::vector<double> values);

/// The median of `values` (0 when empty): how repetitions are combined.
double median_of(std::vector<double> values);

}  // namespace cosim::bench
