#include "core/models/floor_oracle_model.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace vts::models {
namespace {

constexpr float kInvTwoVariance =
    1.0f / (2.0f * domain::FloorPositioning::kSensorNoise * domain::FloorPositioning::kSensorNoise);

}  // namespace

FloorOracleModel::FloorOracleModel() {
  specs_ = {"oracle", "floor", 2, 4, false};
  const int nx = static_cast<int>(std::lround(domain::FloorPositioning::kWidth / kGridStep));
  const int ny = static_cast<int>(std::lround(domain::FloorPositioning::kHeight / kGridStep));
  grid_distances_.resize(nx * ny, 4);
  grid_centres_.resize(nx * ny, 2);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const int cell = i * ny + j;
      const float x = (i + 0.5f) * kGridStep, y = (j + 0.5f) * kGridStep;
      grid_centres_.row(cell) << x, y;
      const auto d = domain::FloorPositioning::WallDistances(x, y);
      grid_distances_.row(cell) << d[0], d[1], d[2], d[3];
    }
  }
}

absl::StatusOr<Features> FloorOracleModel::Encode(const Observation& o) const {
  if (absl::Status s = floor_.ValidateObservation(o); !s.ok()) return s;
  return Eigen::Map<const Eigen::VectorXf>(o.values.data(), 4);
}

void FloorOracleModel::Density(const Features& features, const StateMatrix& states,
                               Eigen::VectorXf& out) const {
  const int n = static_cast<int>(states.rows());
  out.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto d = domain::FloorPositioning::WallDistances(states(i, 0), states(i, 1));
    float sq = 0.0f;
    for (int k = 0; k < 4; ++k) {
      const float e = features[k] - d[k];
      sq += e * e;
    }
    out[i] = -sq * kInvTwoVariance;
  }
}

void FloorOracleModel::Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const {
  out.resize(n, 2);
  if (n == 0) return;
  // Per-thread scratch: the grid is 80k cells, and fresh buffers of that size per call cost more
  // in page faults than the arithmetic.
  thread_local std::vector<float> exponent;
  thread_local std::vector<double> cumulative;
  const Eigen::Index cells = grid_distances_.rows();
  exponent.resize(cells);
  cumulative.resize(cells);
  float min_exponent = INFINITY;
  for (Eigen::Index c = 0; c < cells; ++c) {
    const float* d = grid_distances_.row(c).data();
    const float e0 = d[0] - features[0], e1 = d[1] - features[1];
    const float e2 = d[2] - features[2], e3 = d[3] - features[3];
    exponent[c] = (e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3) * kInvTwoVariance;
    min_exponent = std::min(min_exponent, exponent[c]);
  }
  // Cells more than e^-40 below the best carry no mass worth an exp().
  double total = 0.0;
  for (Eigen::Index c = 0; c < cells; ++c) {
    const float e = exponent[c] - min_exponent;
    if (e < 40.0f) total += std::exp(-e);
    cumulative[c] = total;
  }
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform() * total;
    const int cell = static_cast<int>(
        std::min<std::ptrdiff_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) -
                                     cumulative.begin(),
                                 static_cast<std::ptrdiff_t>(cumulative.size()) - 1));
    out(i, 0) = grid_centres_(cell, 0) + static_cast<float>(rng.Uniform(-0.5, 0.5)) * kGridStep;
    out(i, 1) = grid_centres_(cell, 1) + static_cast<float>(rng.Uniform(-0.5, 0.5)) * kGridStep;
  }
}

void FloorOracleModel::Generate(StateRow state, Rng& rng, Features& out) const {
  // The real sensor, written straight into `out` so that the tree does not allocate.
  const auto d = domain::FloorPositioning::WallDistances(state[0], state[1]);
  out.resize(4);
  for (int k = 0; k < 4; ++k) {
    out[k] = d[k] + static_cast<float>(rng.Normal(0.0, domain::FloorPositioning::kSensorNoise));
  }
}

}  // namespace vts::models
