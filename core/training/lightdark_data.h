// File: lightdark_data.h
// Training data for the Light-Dark models: a pool of clean renders of random free states
// (LightDark::SampleFreeStates, θ from the 8 headings), partly re-rendered every step, from which
// batches are drawn with the dark-region salt-and-pepper noise applied on the fly at the
// curriculum's fraction. Rendering dominates a naive loop (~0.2 ms an image); the pool makes a
// batch of 64 cost ~0.5 ms of copying and noise instead of ~13 ms of rendering.
#pragma once

#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include "core/domain/light_dark.h"
#include "core/models/lightdark_model.h"

namespace vts::training {

class LightDarkPool {
 public:
  LightDarkPool(const domain::LightDark& domain, int size, Rng& rng);
  // Re-renders `count` entries (round robin) from fresh random free states.
  void Refresh(int count, Rng& rng);
  int size() const { return static_cast<int>(states_.rows()); }
  const StateMatrix& states() const { return states_; }
  // Per-channel mean and std of the pool's pixels in [0, 1].
  void Statistics(float mean[3], float std[3]) const;

  // Images of the given entries, [n, 3, 32, 32] normalized; an entry in the dark gets
  // salt-and-pepper at `noise_fraction` (0 = clean) drawn from `rng`.
  torch::Tensor Images(const std::vector<int>& index, float noise_fraction,
                       const models::LightDarkNormalization& norm, Rng& rng) const;

 private:
  void Render(int i, Rng& rng);
  const domain::LightDark& domain_;
  StateMatrix states_;
  std::vector<uint8_t> pixels_;  // size × 32·32·3
  int next_ = 0;
};

// (x, y) normalized and (cos θ, sin θ): the state input of Z and the condition of G, [n, 4].
torch::Tensor StateInput(const StateMatrix& s, const models::LightDarkNormalization& norm);
// The heading index k of θ = kπ/4.
int HeadingIndex(float theta);

}  // namespace vts::training
