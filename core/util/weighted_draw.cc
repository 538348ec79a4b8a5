#include "core/util/weighted_draw.h"

namespace vts {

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

}  // namespace vts
