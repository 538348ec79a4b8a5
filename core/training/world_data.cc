#include "core/training/world_data.h"

#include <algorithm>
#include <cmath>

#include "core/domain/world_geometry.h"

namespace vts::training {
namespace {

void PutNormalized(const Eigen::Vector2f& s, const models::WorldNormalization& norm, float* out) {
  for (int c = 0; c < 2; ++c) out[c] = (s[c] - norm.state_mean[c]) / norm.state_scale[c];
}

}  // namespace

WorldSampler::WorldSampler(std::shared_ptr<const domain::WorldSpec> world, double region_share)
    : world_(std::move(world)), sensor_(world_), region_share_(region_share) {
  const domain::WorldSpec& w = *world_;
  const domain::WorldRect& b = w.bounds;
  double total = 0.0;
  for (const domain::NoiseRegion& r : w.noise_regions) {
    const domain::WorldRect clipped{std::max(r.rect.x_min, b.x_min), std::max(r.rect.y_min, b.y_min),
                                    std::min(r.rect.x_max, b.x_max), std::min(r.rect.y_max, b.y_max)};
    if (!(clipped.width() > 0) || !(clipped.height() > 0)) continue;
    regions_.push_back(clipped);
    total += clipped.width() * clipped.height();
    region_cdf_.push_back(total);
  }
  for (double& c : region_cdf_) c /= total;
  constexpr int kGrid = 200;
  for (int j = 0; j <= kGrid; ++j) {
    for (int i = 0; i <= kGrid; ++i) {
      const float x = static_cast<float>(b.x_min + b.width() * i / kGrid);
      const float y = static_cast<float>(b.y_min + b.height() * j / kGrid);
      if (domain::IsFreePoint(w, x, y)) free_grid_.emplace_back(x, y);
    }
  }
  const double diagonal = std::hypot(b.width(), b.height());
  min_sigma_ = 1e-3 * diagonal;
  max_sigma_ = 0.25 * diagonal;
}

std::optional<Eigen::Vector2f> WorldSampler::TryFreeIn(const domain::WorldRect& box, int tries,
                                                      Rng& rng) const {
  for (int t = 0; t < tries; ++t) {
    const float x = static_cast<float>(rng.Uniform(box.x_min, box.x_max));
    const float y = static_cast<float>(rng.Uniform(box.y_min, box.y_max));
    if (domain::IsFreePoint(*world_, x, y)) return Eigen::Vector2f(x, y);
  }
  return std::nullopt;
}

Eigen::Vector2f WorldSampler::SampleFree(Rng& rng) const {
  if (const auto p = TryFreeIn(world_->bounds, 1000, rng)) return *p;
  // Walls fill nearly all of the bounds: a free grid point (World::Create saw free start points).
  return free_grid_.empty() ? Eigen::Vector2f(static_cast<float>(world_->bounds.x_min),
                                              static_cast<float>(world_->bounds.y_min))
                            : free_grid_[rng.UniformInt(static_cast<int>(free_grid_.size()))];
}

Eigen::Vector2f WorldSampler::SampleState(Rng& rng) const {
  if (regions_.empty() || !(region_share_ > 0) || !rng.Bernoulli(region_share_)) {
    return SampleFree(rng);
  }
  const double u = rng.Uniform();
  const size_t r = std::min<size_t>(
      std::lower_bound(region_cdf_.begin(), region_cdf_.end(), u) - region_cdf_.begin(),
      regions_.size() - 1);
  if (const auto p = TryFreeIn(regions_[r], 64, rng)) return *p;
  return SampleFree(rng);
}

double WorldSampler::PerturbSigma(const Eigen::Vector2f& s) const {
  const double resolution = world_->sensor == domain::SensorType::kRange
                                ? sensor_.NoiseAt(s[0], s[1])
                                : world_->image.view / world_->image.pixels;
  return std::clamp(resolution, min_sigma_, max_sigma_);
}

void WorldSampler::SenseNormalized(const Eigen::Vector2f& s, Rng& rng,
                                   const models::WorldNormalization& norm, float* out) const {
  const Features f = sensor_.Encode(sensor_.Sense(s[0], s[1], rng));
  const int groups = static_cast<int>(norm.obs_mean.size());
  for (int k = 0; k < f.size(); ++k) {
    out[k] = (f[k] - norm.obs_mean[k % groups]) / norm.obs_scale[k % groups];
  }
}

ZpBatch SampleWorldZpBatch(const WorldSampler& sampler, Rng& rng, int batch, int k, int noise_dim,
                           const models::WorldNormalization& norm) {
  const int d = sampler.obs_dim();
  ZpBatch b;
  b.states = torch::empty({batch, 2});
  b.obs = torch::empty({batch, d});
  b.perturbed = torch::empty({batch, k, 2});
  b.noise = torch::empty({batch, k, noise_dim});
  b.uniform = torch::empty({batch, k, 2});
  float* s = b.states.data_ptr<float>();
  float* o = b.obs.data_ptr<float>();
  float* p = b.perturbed.data_ptr<float>();
  for (int i = 0; i < batch; ++i) {
    const Eigen::Vector2f state = sampler.SampleState(rng);
    sampler.SenseNormalized(state, rng, norm, o + static_cast<int64_t>(d) * i);
    PutNormalized(state, norm, s + 2 * i);
    const double sigma = sampler.PerturbSigma(state);
    for (int j = 0; j < k; ++j) {
      const Eigen::Vector2f v(state[0] + static_cast<float>(rng.Normal(0.0, sigma)),
                              state[1] + static_cast<float>(rng.Normal(0.0, sigma)));
      PutNormalized(v, norm, p + (i * k + j) * 2);
    }
  }
  FillNormal(rng, b.noise);
  float* u = b.uniform.data_ptr<float>();
  for (int i = 0; i < batch * k; ++i) PutNormalized(sampler.SampleState(rng), norm, u + 2 * i);
  return b;
}

GBatch SampleWorldGBatch(const WorldSampler& sampler, Rng& rng, int states, int obs_per_state,
                         int latent_dim, const models::WorldNormalization& norm) {
  const int n = states * obs_per_state, d = sampler.obs_dim();
  GBatch b;
  b.states = torch::empty({n, 2});
  b.obs = torch::empty({n, d});
  b.noise = torch::empty({n, latent_dim});
  float* s = b.states.data_ptr<float>();
  float* o = b.obs.data_ptr<float>();
  for (int i = 0; i < states; ++i) {
    const Eigen::Vector2f state = sampler.SampleState(rng);
    for (int j = 0; j < obs_per_state; ++j) {
      const int r = i * obs_per_state + j;
      PutNormalized(state, norm, s + 2 * r);
      sampler.SenseNormalized(state, rng, norm, o + static_cast<int64_t>(d) * r);
    }
  }
  FillNormal(rng, b.noise);
  return b;
}

models::WorldNormalization EstimateWorldNormalization(const WorldSampler& sampler, Rng& rng,
                                                      int samples) {
  models::WorldNormalization norm = models::WorldNormalization::ForBounds(sampler.world());
  const int groups = static_cast<int>(norm.obs_mean.size()), d = sampler.obs_dim();
  std::vector<double> sum(groups, 0.0), sq(groups, 0.0);
  std::vector<float> o(d);
  for (int i = 0; i < samples; ++i) {
    sampler.SenseNormalized(sampler.SampleState(rng), rng, norm, o.data());  // identity scales
    for (int k = 0; k < d; ++k) {
      sum[k % groups] += o[k];
      sq[k % groups] += static_cast<double>(o[k]) * o[k];
    }
  }
  const bool range = sampler.world().sensor == domain::SensorType::kRange;
  const double min_scale = range ? 1e-3 * sampler.world().range.max_range : 1.0;
  const double count = static_cast<double>(samples) * (d / groups);
  for (int g = 0; g < groups; ++g) {
    const double mean = sum[g] / count;
    const double sd = std::sqrt(std::max(sq[g] / count - mean * mean, 0.0));
    norm.obs_mean[g] = static_cast<float>(mean);
    norm.obs_scale[g] = static_cast<float>(std::max(sd, min_scale));
  }
  return norm;
}

}  // namespace vts::training
