#include "core/belief/particle_belief.h"

#include <cmath>

#include "core/util/rng.h"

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

int SampleByWeight(const Eigen::VectorXf& weights, Rng& rng) {
  double u = rng.Uniform();
  const int n = static_cast<int>(weights.size());
  for (int i = 0; i < n; ++i) {
    u -= weights[i];
    if (u < 0.0) return i;
  }
  for (int i = n - 1; i >= 0; --i) {
    if (weights[i] > 0.0f) return i;
  }
  return n - 1;
}

void SystematicResample(const StateMatrix& states, const Eigen::VectorXf& weights, Rng& rng,
                        Eigen::Ref<StateMatrix> out) {
  const int n = static_cast<int>(out.rows());
  const int last = static_cast<int>(states.rows()) - 1;
  const double step = 1.0 / n;
  double u = rng.Uniform() * step;
  double cumulative = weights[0];
  int j = 0;
  for (int i = 0; i < n; ++i) {
    while (u > cumulative && j < last) cumulative += weights[++j];
    out.row(i) = states.row(j);
    u += step;
  }
}

}  // namespace vts::belief
