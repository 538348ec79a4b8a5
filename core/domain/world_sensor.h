// File: world_sensor.h
// WorldSensor: a world's true sensor and its exact noise model, in one place, so that the
// simulated robot (World::Sense), the analytic Z (WorldAnalyticModel) and the pictures agree.
//   range: one reading per beam, the distance to the nearest wall face or bound capped at
//          max_range, plus N(0, σ²) with σ the noise of the first noise region holding the robot
//          (else the sensor's noise).
//   image: a pixels×pixels RGB crop of the map picture, `view` metres a side, centred on the
//          robot, axis-aligned, row 0 at the top; each observation pixel is the map pixel that
//          holds its centre (black outside the map). Each pixel is replaced, with probability ρ
//          (the noise, or the region's), by a colour with channels uniform on 0..255; every other
//          pixel gets N(0, pixel_sigma²) per channel, rounded and clipped to 0..255.
// The encoded observation (features) is the observation's values as floats: the readings, or the
// pixels' channels in row-major order.
#pragma once

#include <memory>
#include <vector>

#include "absl/status/status.h"
#include "core/domain/world_spec.h"
#include "core/types.h"
#include "core/util/rng.h"

namespace vts::domain {

class WorldSensor {
 public:
  explicit WorldSensor(std::shared_ptr<const WorldSpec> world);

  // Values per observation: beams, or pixels·pixels·3.
  int feature_dim() const { return feature_dim_; }
  // The noise in force at (x, y): σ in metres (range) or ρ (image).
  double NoiseAt(double x, double y) const;

  // Noise-free readings (range) or the clean crop's channels (image), `feature_dim()` values.
  void Clean(double x, double y, float* out) const;
  // An observation with noise drawn from `rng` (per beam one normal; per pixel a Bernoulli, then
  // three uniform colours or three normals).
  Observation Sense(double x, double y, Rng& rng) const;
  // OK for an observation of this sensor's shape (range: feature_dim() finite readings; image: a
  // pixels×pixels RGB image), else INVALID_ARGUMENT saying what it is and what the world expects.
  absl::Status Validate(const Observation& o) const;
  // The observation's values as features (no check: the caller validated it).
  Features Encode(const Observation& o) const;

  // log p(o | state) for `features` = Encode(o), up to a constant that does not depend on the
  // state. `clean` is scratch of feature_dim() floats.
  double LogLikelihood(const float* features, double x, double y, float* clean) const;

  const WorldSpec& world() const { return *world_; }

 private:
  std::shared_ptr<const WorldSpec> world_;
  int feature_dim_ = 0;
  // Image: log P(observed channel v | clean channel c) without replacement, [c * 256 + v].
  std::vector<double> log_channel_;
  std::vector<double> channel_;  // the same, not logged
};

}  // namespace vts::domain
