// File: floor_data.h
// Training batches for the Floor Positioning networks, drawn on the fly from the true sensor
// (docs/method.md §5): true pairs (s*, o) with half the states in the wall bands and half
// anywhere, K perturbed particles per pair (each paired with its own pair's observation), and for G
// a few states with many noisy observations each. All randomness comes from a vts::Rng, so a batch
// is a pure function of the seed it was drawn with. Tensors are normalized as in the bundle; the
// batch types are mlp_zpg.h's (D = 4).
#pragma once

#include <torch/torch.h>

#include "core/models/mlp_floor_model.h"
#include "core/training/mlp_zpg.h"
#include "core/util/rng.h"

namespace vts::training {

// A state uniformly in the map (wall_band = false) or uniformly in the wall bands.
Eigen::Vector2f SampleFloorState(Rng& rng, bool wall_band);

ZpBatch SampleZpBatch(Rng& rng, int batch, int k, double perturb_sigma, int noise_dim,
                      const models::FloorNormalization& norm);

// `wall_share`: probability that a state comes from the wall bands (else anywhere).
GBatch SampleGBatch(Rng& rng, int states, int obs_per_state, double wall_share, int latent_dim,
                    const models::FloorNormalization& norm);

// Mean and standard deviation of states and observations under the Z/P sampling mix.
models::FloorNormalization EstimateNormalization(Rng& rng, int samples);

}  // namespace vts::training
