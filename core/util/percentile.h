// File: percentile.h
// Percentile: the one definition every report uses (vts-eval's plan times, vts-client's round
// trips and the service overhead it derives from both, vts-loadgen's latencies, the trainer's
// quick evaluation), so two figures subtracted from each other were measured alike. Linear
// interpolation between the two nearest ranks of the sorted samples (numpy's default).
#pragma once

#include <vector>

namespace vts {

// `p` in [0, 100]; 0 for no samples.
double Percentile(std::vector<double> samples, double p);

}  // namespace vts
