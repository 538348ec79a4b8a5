#include "core/training/floor_data.h"

#include <cmath>

#include "core/domain/floor_positioning.h"

namespace vts::training {
namespace {

using domain::FloorPositioning;

void SenseNormalized(const Eigen::Vector2f& s, Rng& rng, const models::FloorNormalization& norm,
                     float* out) {
  const auto d = FloorPositioning::WallDistances(s[0], s[1]);
  for (int k = 0; k < 4; ++k) {
    const float o = d[k] + static_cast<float>(rng.Normal(0.0, FloorPositioning::kSensorNoise));
    out[k] = (o - norm.obs_mean[k]) / norm.obs_scale[k];
  }
}

}  // namespace

Eigen::Vector2f SampleFloorState(Rng& rng, bool wall_band) {
  const float x = static_cast<float>(rng.Uniform(0.0, FloorPositioning::kWidth));
  if (!wall_band) return {x, static_cast<float>(rng.Uniform(0.0, FloorPositioning::kHeight))};
  // The four 0.1-high bands [0, .1], [.4, .5], [.5, .6], [.9, 1] laid end to end.
  const double u = rng.Uniform(0.0, 0.4);
  const double y = u < 0.1 ? u : (u < 0.3 ? 0.3 + u : 0.6 + u);
  return {x, static_cast<float>(y)};
}

ZpBatch SampleZpBatch(Rng& rng, int batch, int k, double perturb_sigma, int noise_dim,
                      const models::FloorNormalization& norm) {
  ZpBatch b;
  b.states = torch::empty({batch, 2});
  b.obs = torch::empty({batch, 4});
  b.perturbed = torch::empty({batch, k, 2});
  b.noise = torch::empty({batch, k, noise_dim});
  float* s = b.states.data_ptr<float>();
  float* o = b.obs.data_ptr<float>();
  float* p = b.perturbed.data_ptr<float>();
  for (int i = 0; i < batch; ++i) {
    const Eigen::Vector2f state = SampleFloorState(rng, /*wall_band=*/i < batch / 2);
    SenseNormalized(state, rng, norm, o + 4 * i);
    for (int c = 0; c < 2; ++c) s[2 * i + c] = (state[c] - norm.state_mean[c]) / norm.state_scale[c];
    for (int j = 0; j < k; ++j) {
      for (int c = 0; c < 2; ++c) {
        const float v = state[c] + static_cast<float>(rng.Normal(0.0, perturb_sigma));
        p[(i * k + j) * 2 + c] = (v - norm.state_mean[c]) / norm.state_scale[c];
      }
    }
  }
  FillNormal(rng, b.noise);
  b.uniform = torch::empty({batch, k, 2});
  float* u = b.uniform.data_ptr<float>();
  for (int i = 0; i < batch * k; ++i) {
    const Eigen::Vector2f state = SampleFloorState(rng, false);
    for (int c = 0; c < 2; ++c) u[2 * i + c] = (state[c] - norm.state_mean[c]) / norm.state_scale[c];
  }
  return b;
}

GBatch SampleGBatch(Rng& rng, int states, int obs_per_state, double wall_share, int latent_dim,
                    const models::FloorNormalization& norm) {
  const int n = states * obs_per_state;
  GBatch b;
  b.states = torch::empty({n, 2});
  b.obs = torch::empty({n, 4});
  b.noise = torch::empty({n, latent_dim});
  float* s = b.states.data_ptr<float>();
  float* o = b.obs.data_ptr<float>();
  for (int i = 0; i < states; ++i) {
    const Eigen::Vector2f state = SampleFloorState(rng, rng.Bernoulli(wall_share));
    for (int j = 0; j < obs_per_state; ++j) {
      const int r = i * obs_per_state + j;
      for (int c = 0; c < 2; ++c) s[2 * r + c] = (state[c] - norm.state_mean[c]) / norm.state_scale[c];
      SenseNormalized(state, rng, norm, o + 4 * r);
    }
  }
  FillNormal(rng, b.noise);
  return b;
}

models::FloorNormalization EstimateNormalization(Rng& rng, int samples) {
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero(), sq = sum;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector2f s = SampleFloorState(rng, i % 2 == 0);
    const auto d = FloorPositioning::WallDistances(s[0], s[1]);
    const double v[6] = {s[0], s[1], d[0], d[1], d[2], d[3]};
    for (int k = 0; k < 6; ++k) {
      sum[k] += v[k];
      sq[k] += v[k] * v[k];
    }
  }
  models::FloorNormalization norm;
  for (int k = 0; k < 6; ++k) {
    const double mean = sum[k] / samples;
    const double sd = std::sqrt(std::max(sq[k] / samples - mean * mean, 1e-6));
    if (k < 2) {
      norm.state_mean[k] = static_cast<float>(mean);
      norm.state_scale[k] = static_cast<float>(sd);
    } else {
      norm.obs_mean[k - 2] = static_cast<float>(mean);
      norm.obs_scale[k - 2] = static_cast<float>(sd);
    }
  }
  return norm;
}

}  // namespace vts::training
