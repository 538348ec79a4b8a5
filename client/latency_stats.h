// File: latency_stats.h
// Percentiles of latency samples (nearest-rank on a sorted copy), shared by vts-client and
// vts-loadgen so both report p50/p90/p99 the same way.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace vts::client {

inline double Percentile(std::vector<double> samples, double q) {
  if (samples.empty()) return 0.0;
  std::sort(samples.begin(), samples.end());
  const double rank = std::ceil(q / 100.0 * static_cast<double>(samples.size()));
  const size_t index = static_cast<size_t>(std::clamp(rank, 1.0, double(samples.size()))) - 1;
  return samples[index];
}

}  // namespace vts::client
