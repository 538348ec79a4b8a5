// File: lightdark_data.cc
// LightDarkPool: pre-rendered clean images, noise applied per draw.
#include "core/training/lightdark_data.h"

#include <cmath>
#include <cstring>

namespace vts::training {

namespace {
constexpr int kPixels = 32 * 32 * 3;
}

LightDarkPool::LightDarkPool(const domain::LightDark& domain, int size, Rng& rng)
    : domain_(domain), states_(size, 3), pixels_(static_cast<size_t>(size) * kPixels) {
  for (int i = 0; i < size; ++i) Render(i, rng);
}

void LightDarkPool::Render(int i, Rng& rng) {
  StateMatrix s;
  domain_.SampleFreeStates(rng, 1, s);
  states_.row(i) = s.row(0);
  const Observation o = domain_.RenderClean(s.row(0));
  std::memcpy(pixels_.data() + static_cast<size_t>(i) * kPixels, o.pixels.data(), kPixels);
}

void LightDarkPool::Refresh(int count, Rng& rng) {
  for (int k = 0; k < count; ++k) {
    Render(next_, rng);
    next_ = (next_ + 1) % size();
  }
}

void LightDarkPool::Statistics(float mean[3], float std[3]) const {
  double sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
  const size_t n = pixels_.size() / 3;
  for (size_t p = 0; p < n; ++p) {
    for (int c = 0; c < 3; ++c) {
      const double v = pixels_[p * 3 + c] / 255.0;
      sum[c] += v;
      sq[c] += v * v;
    }
  }
  for (int c = 0; c < 3; ++c) {
    mean[c] = static_cast<float>(sum[c] / n);
    std[c] = static_cast<float>(std::sqrt(std::max(1e-6, sq[c] / n - mean[c] * mean[c])));
  }
}

torch::Tensor LightDarkPool::Images(const std::vector<int>& index, float noise_fraction,
                                    const models::LightDarkNormalization& norm, Rng& rng) const {
  const int n = static_cast<int>(index.size()), plane = 32 * 32;
  torch::Tensor out = torch::empty({n, 3, 32, 32});
  float* dst = out.data_ptr<float>();
  Observation o;
  o.height = o.width = 32;
  o.channels = 3;
  for (int b = 0; b < n; ++b) {
    const int i = index[b];
    const uint8_t* src = pixels_.data() + static_cast<size_t>(i) * kPixels;
    o.pixels.assign(src, src + kPixels);
    if (noise_fraction > 0 && domain::LightDark::IsDark(states_(i, 1))) {
      domain::LightDark::ApplySaltPepper(o, noise_fraction, rng);
    }
    float* img = dst + static_cast<size_t>(b) * 3 * plane;
    for (int p = 0; p < plane; ++p) {
      for (int c = 0; c < 3; ++c) {
        img[c * plane + p] = (o.pixels[p * 3 + c] / 255.0f - norm.pixel_mean[c]) / norm.pixel_std[c];
      }
    }
  }
  return out;
}

torch::Tensor StateInput(const StateMatrix& s, const models::LightDarkNormalization& norm) {
  const int n = static_cast<int>(s.rows());
  torch::Tensor out = torch::empty({n, 4});
  float* d = out.data_ptr<float>();
  for (int i = 0; i < n; ++i) {
    d[i * 4 + 0] = (s(i, 0) - norm.state_mean[0]) / norm.state_scale[0];
    d[i * 4 + 1] = (s(i, 1) - norm.state_mean[1]) / norm.state_scale[1];
    d[i * 4 + 2] = std::cos(s(i, 2));
    d[i * 4 + 3] = std::sin(s(i, 2));
  }
  return out;
}

int HeadingIndex(float theta) {
  const int k = static_cast<int>(std::lround(theta / (M_PI / 4.0)));
  return ((k % 8) + 8) % 8;
}

}  // namespace vts::training
