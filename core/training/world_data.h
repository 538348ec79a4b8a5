// File: world_data.h
// Training data for a world file's networks (world_trainer.h), drawn on the fly from the world's
// own simulator: states from the training distribution π, observations from the world's true
// sensor (WorldSensor::Sense, noise included), normalized as in the bundle. All randomness comes
// from a vts::Rng, so a batch is a pure function of the seed it was drawn with.
//   π: uniform over the free space (inside the bounds, outside every wall), except that a share
//      `region_share` of the states (when the world has noise regions) is uniform over the free
//      part of one noise region, picked in proportion to its area: the file's own statement of
//      where the sensor behaves differently (a lit strip where readings are precise) gets more
//      samples than its area alone would give. Goal interiors are not excluded.
//   Perturbed particles s̃ ~ N(s*, σ²) with σ the sensor's resolution at s*, clamped to
//      [1e-3, 0.25] × the bounds' diagonal: a range sensor's noise there (σ of a reading, in
//      metres), an image's pixel size (view / pixels).
// Nothing else about the world is assumed.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/domain/world_sensor.h"
#include "core/domain/world_spec.h"
#include "core/models/world_mlp_model.h"
#include "core/training/mlp_zpg.h"
#include "core/util/rng.h"

namespace vts::training {

class WorldSampler {
 public:
  WorldSampler(std::shared_ptr<const domain::WorldSpec> world, double region_share);

  const domain::WorldSpec& world() const { return *world_; }
  int obs_dim() const { return sensor_.feature_dim(); }

  // A state of π.
  Eigen::Vector2f SampleState(Rng& rng) const;
  // A state uniform over the free space.
  Eigen::Vector2f SampleFree(Rng& rng) const;
  // σ of the perturbed particles around `s`.
  double PerturbSigma(const Eigen::Vector2f& s) const;
  // A noisy observation at `s`, normalized with `norm`, into out[0..obs_dim).
  void SenseNormalized(const Eigen::Vector2f& s, Rng& rng, const models::WorldNormalization& norm,
                       float* out) const;

 private:
  // Uniform over the free part of `box` by rejection, or nothing when `tries` draws miss.
  std::optional<Eigen::Vector2f> TryFreeIn(const domain::WorldRect& box, int tries, Rng& rng) const;

  std::shared_ptr<const domain::WorldSpec> world_;
  domain::WorldSensor sensor_;
  double region_share_ = 0;
  std::vector<domain::WorldRect> regions_;  // noise regions clipped to the bounds
  std::vector<double> region_cdf_;          // by area
  std::vector<Eigen::Vector2f> free_grid_;  // free points on a grid: rejection's last resort
  double min_sigma_ = 0, max_sigma_ = 0;
};

// B true pairs with K perturbed particles, K proposal noises and K background states from π each.
ZpBatch SampleWorldZpBatch(const WorldSampler& sampler, Rng& rng, int batch, int k, int noise_dim,
                           const models::WorldNormalization& norm);

// `states` states from π with `obs_per_state` noisy observations each.
GBatch SampleWorldGBatch(const WorldSampler& sampler, Rng& rng, int states, int obs_per_state,
                         int latent_dim, const models::WorldNormalization& norm);

// The bundle's normalization: states from the bounds (WorldNormalization::ForBounds), observation
// groups' means and standard deviations over `samples` noisy observations of states from π
// (scales at least 1e-3 × max_range for range readings, 1 for channels).
models::WorldNormalization EstimateWorldNormalization(const WorldSampler& sampler, Rng& rng,
                                                      int samples);

}  // namespace vts::training
