// File: latency_histogram.h
// A PNG of latency histograms, one panel per RPC: log-spaced bins (latencies span decades under
// overload), the count of each, and the p50/p90/p99 marks, so a report can be read at a glance.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"

namespace vts::client {

absl::Status WriteLatencyHistogram(const std::string& path, const std::string& title,
                                   const std::map<std::string, std::vector<double>>& ms_by_rpc);

}  // namespace vts::client
