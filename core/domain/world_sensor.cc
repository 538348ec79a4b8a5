#include "core/domain/world_sensor.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/domain/world_geometry.h"

namespace vts::domain {
namespace {

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

WorldSensor::WorldSensor(std::shared_ptr<const WorldSpec> world) : world_(std::move(world)) {
  if (world_->sensor == SensorType::kRange) {
    feature_dim_ = static_cast<int>(world_->range.angles.size());
    return;
  }
  feature_dim_ = world_->image.pixels * world_->image.pixels * 3;
  const double sigma = world_->image.pixel_sigma;
  channel_.resize(256 * 256);
  log_channel_.resize(256 * 256);
  for (int c = 0; c < 256; ++c) {
    for (int v = 0; v < 256; ++v) {
      const double upper = v == 255 ? 1.0 : NormalCdf((v + 0.5 - c) / sigma);
      const double lower = v == 0 ? 0.0 : NormalCdf((v - 0.5 - c) / sigma);
      const double p = std::max(upper - lower, 1e-300);
      channel_[c * 256 + v] = p;
      log_channel_[c * 256 + v] = std::log(p);
    }
  }
}

double WorldSensor::NoiseAt(double x, double y) const {
  for (const NoiseRegion& region : world_->noise_regions) {
    if (region.rect.Contains(x, y)) return region.noise;
  }
  return world_->sensor == SensorType::kRange ? world_->range.noise : world_->image.noise;
}

void WorldSensor::Clean(double x, double y, float* out) const {
  const WorldSpec& w = *world_;
  if (w.sensor == SensorType::kRange) {
    for (size_t k = 0; k < w.range.angles.size(); ++k) {
      out[k] = static_cast<float>(RayDistance(w, x, y, w.range.angles[k], w.range.max_range));
    }
    return;
  }
  const ImageSensorSpec& image = w.image;
  const int n = image.pixels;
  const double cell = image.view / n;
  const double sx = image.map_width / w.bounds.width(), sy = image.map_height / w.bounds.height();
  for (int r = 0; r < n; ++r) {
    const double py = y + 0.5 * image.view - (r + 0.5) * cell;
    const double row = std::floor((w.bounds.y_max - py) * sy);
    for (int c = 0; c < n; ++c) {
      const double px = x - 0.5 * image.view + (c + 0.5) * cell;
      const double column = std::floor((px - w.bounds.x_min) * sx);
      float* pixel = out + (static_cast<size_t>(r) * n + c) * 3;
      if (row < 0 || row >= image.map_height || column < 0 || column >= image.map_width) {
        pixel[0] = pixel[1] = pixel[2] = 0.0f;
        continue;
      }
      const uint8_t* map =
          &image.map_rgb[(static_cast<size_t>(row) * image.map_width + static_cast<size_t>(column)) *
                         3];
      pixel[0] = map[0];
      pixel[1] = map[1];
      pixel[2] = map[2];
    }
  }
}

Observation WorldSensor::Sense(double x, double y, Rng& rng) const {
  const WorldSpec& w = *world_;
  std::vector<float> clean(feature_dim_);
  Clean(x, y, clean.data());
  const double noise = NoiseAt(x, y);
  Observation o;
  if (w.sensor == SensorType::kRange) {
    o.values.resize(feature_dim_);
    for (int k = 0; k < feature_dim_; ++k) {
      o.values[k] = static_cast<float>(clean[k] + rng.Normal(0.0, noise));
    }
    return o;
  }
  o.height = o.width = w.image.pixels;
  o.channels = 3;
  o.pixels.resize(feature_dim_);
  for (int p = 0; p < feature_dim_; p += 3) {
    if (rng.Bernoulli(noise)) {
      for (int ch = 0; ch < 3; ++ch) o.pixels[p + ch] = static_cast<uint8_t>(rng.UniformInt(256));
      continue;
    }
    for (int ch = 0; ch < 3; ++ch) {
      const double v = std::round(clean[p + ch] + rng.Normal(0.0, w.image.pixel_sigma));
      o.pixels[p + ch] = static_cast<uint8_t>(std::clamp(v, 0.0, 255.0));
    }
  }
  return o;
}

absl::Status WorldSensor::Validate(const Observation& o) const {
  if (world_->sensor == SensorType::kRange) {
    if (o.is_image()) {
      return absl::InvalidArgumentError(absl::StrCat("observation is a ", o.height, "x", o.width,
                                                     " image; world '", world_->name, "' expects ",
                                                     feature_dim_, " range readings"));
    }
    if (static_cast<int>(o.values.size()) != feature_dim_) {
      return absl::InvalidArgumentError(absl::StrCat("observation has ", o.values.size(),
                                                     " values, world '", world_->name,
                                                     "' expects ", feature_dim_));
    }
    for (size_t k = 0; k < o.values.size(); ++k) {
      if (!std::isfinite(o.values[k])) {
        return absl::InvalidArgumentError(
            absl::StrCat("observation value ", k, " is not finite (", o.values[k], ")"));
      }
    }
    return absl::OkStatus();
  }
  const int side = world_->image.pixels;
  if (!o.is_image() || o.height != side || o.width != side || o.channels != 3 ||
      o.pixels.size() != static_cast<size_t>(side) * side * 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "observation is ", o.is_image() ? absl::StrCat(o.height, "x", o.width, "x", o.channels)
                                        : absl::StrCat(o.values.size(), " values"),
        "; world '", world_->name, "' expects a ", side, "x", side, " RGB image"));
  }
  return absl::OkStatus();
}

Features WorldSensor::Encode(const Observation& o) const {
  Features f(feature_dim_);
  if (world_->sensor == SensorType::kRange) {
    for (int k = 0; k < feature_dim_; ++k) f[k] = o.values[k];
  } else {
    for (int k = 0; k < feature_dim_; ++k) f[k] = o.pixels[k];
  }
  return f;
}

double WorldSensor::LogLikelihood(const float* features, double x, double y, float* clean) const {
  Clean(x, y, clean);
  const double noise = NoiseAt(x, y);
  if (world_->sensor == SensorType::kRange) {
    double sum = 0.0;
    for (int k = 0; k < feature_dim_; ++k) {
      const double z = (features[k] - clean[k]) / noise;
      sum += z * z;
    }
    return -0.5 * sum - feature_dim_ * std::log(noise);
  }
  // Per pixel: ρ / 256³ (replaced by a uniform colour) + (1 − ρ) Π_ch P(v_ch | c_ch).
  const double replaced = noise / (256.0 * 256.0 * 256.0);
  double sum = 0.0;
  for (int p = 0; p < feature_dim_; p += 3) {
    const auto v = [&](int ch) { return static_cast<int>(features[p + ch]); };
    const auto c = [&](int ch) { return static_cast<int>(clean[p + ch]); };
    if (noise == 0.0) {
      sum += log_channel_[c(0) * 256 + v(0)] + log_channel_[c(1) * 256 + v(1)] +
             log_channel_[c(2) * 256 + v(2)];
      continue;
    }
    const double kept = channel_[c(0) * 256 + v(0)] * channel_[c(1) * 256 + v(1)] *
                        channel_[c(2) * 256 + v(2)];
    sum += std::log(replaced + (1.0 - noise) * kept);
  }
  return sum;
}

}  // namespace vts::domain
