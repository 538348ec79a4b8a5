// File: floor_trainer.h
// TrainFloorModels: offline training of the Floor Positioning Z, P (adversarial, DualSMC style) and
// G (CVAE with a learned output scale), docs/method.md §5, ending in a model bundle. Every step
// draws its batch from an Rng seeded by (seed, step), so a run is deterministic under --seed and a
// resumed run continues exactly where the checkpoint left off. Losses go to train_log.csv in the
// output folder; a progress line with losses goes to stderr.
#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "core/models/mlp_floor_model.h"

namespace vts::training {

struct FloorTrainOptions {
  std::string out_dir;            // the bundle folder (models/floor/<version>)
  uint64_t seed = 1;
  int zp_steps = 4000;            // Z/P adversarial steps
  int g_steps = 4000;             // G steps (run interleaved with Z/P)
  int batch = 64;                 // true pairs per Z/P step
  int particles = 16;             // K perturbed particles (and proposals) per pair
  double perturb_sigma = 0.01;    // σ of the perturbed particles, map units
  // Decision (measured, docs/learned-models.md): add K states uniform in the map per pair as a
  // third negative set, so that Z's logit is a density ratio against a background that covers the
  // whole map, not only the truth's neighbourhood and wherever P happens to propose.
  bool uniform_negatives = true;
  double zp_lr = 1e-3;
  double g_lr = 1e-3;
  double g_beta = 1.0;            // weight of the KL term
  int g_states = 16;              // G batch: states × observations per state
  int g_obs_per_state = 8;
  int checkpoint_every = 1000;    // 0: only at the end
  int log_every = 10;
  int threads = 1;                // torch intra-op threads (2 measured 5x slower on 2 cores)
  bool resume = false;            // continue from out_dir/checkpoint
  int stop_after = 0;             // > 0: stop (checkpoint + bundle) after this global step
  bool progress = true;           // progress line on stderr
  models::FloorArchitecture arch;
};

struct FloorTrainResult {
  int steps = 0;
  double wall_seconds = 0;
  // Means over the last 100 steps.
  double p_loss = 0, z_loss = 0, g_loss = 0, g_nll = 0, g_kl = 0;
  // Means over the first 100 steps (for tests and the log).
  double first_p_loss = 0, first_z_loss = 0, first_g_loss = 0;
};

// Trains and writes the bundle (manifest.json, weights.bin), train_log.csv and checkpoints into
// options.out_dir. INVALID_ARGUMENT for bad options, INTERNAL for torch or file errors.
absl::StatusOr<FloorTrainResult> TrainFloorModels(const FloorTrainOptions& options);

// The BLAS LibTorch was built with, plus "+openblas" when OpenBLAS serves it in this process.
std::string TorchBlasInfo();
// Sets OpenBLAS's own thread count when OpenBLAS is loaded (no-op otherwise).
void SetBlasThreads(int threads);

}  // namespace vts::training
