#include "core/belief/particle_belief.h"

#include <cmath>

namespace vts::belief {

bool NormalizeLogWeights(Eigen::VectorXf& w) {
  const int n = static_cast<int>(w.size());
  float max_log = -INFINITY;
  for (int i = 0; i < n; ++i) {
    if (w[i] > max_log) max_log = w[i];
  }
  if (!std::isfinite(max_log)) {
    w.setConstant(1.0f / static_cast<float>(n));
    return false;
  }
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    w[i] = std::isnan(w[i]) ? 0.0f : std::exp(w[i] - max_log);
    total += w[i];
  }
  w *= static_cast<float>(1.0 / total);
  return true;
}

}  // namespace vts::belief
