// File: world_trainer.h
// TrainWorldModels: offline training of a world file's Z, P and G (world_mlp_v1,
// core/models/world_mlp_model.h) from the world's own simulator (world_data.h), ending in a bundle
// that carries the world file and its map (world_bundle.h). The step is Floor's (mlp_zpg.h: P
// adversarial, DualSMC style; Z against perturbed particles, P's detached proposals and states
// from the training distribution; G a CVAE with a learned output scale), the loop around it
// (checkpoints, exact resume, progress bar, train_log.csv, manifest) train_loop.h's. The manifest's
// "training" records these options, the world's digest (a resume on an edited world file is
// refused) and the wall seconds.
#pragma once

#include <memory>

#include "absl/status/statusor.h"
#include "core/domain/world_spec.h"
#include "core/models/world_mlp_model.h"
#include "core/training/train_loop.h"

namespace vts::training {

struct WorldTrainOptions {
  TrainLoopOptions loop;  // out_dir: models/<world name>/<version>
  std::shared_ptr<const domain::WorldSpec> world;
  int zp_steps = 4000;  // Z/P steps
  int g_steps = 4000;   // G steps, interleaved with Z/P
  int batch = 64;       // true pairs per Z/P step
  int particles = 16;   // K perturbed particles (and proposals, and background states) per pair
  bool uniform_negatives = true;  // the background set (docs/method.md §5)
  double region_share = 0.25;     // share of states drawn in the noise regions (world_data.h)
  double zp_lr = 1e-3;
  double g_lr = 1e-3;
  double g_beta = 1.0;  // weight of G's KL term
  double p_energy = 0.0;  // weight of the energy score in P's loss (mlp_zpg.h)
  double lr_final = 1.0;  // cosine learning-rate decay to this fraction (1: constant)
  int g_states = 16;    // G batch: states × observations per state
  int g_obs_per_state = 8;
  int normalization_samples = 20000;  // observations behind the bundle's normalization
  models::WorldArchitecture arch;     // sized for the world (ForWorld)
};

// The defaults for `world`, sized so that training fits the time limits on two cores
// (docs/worlds.md, "Training"): a range world 4000 + 4000 steps, an image world
// kImageSteps + kImageSteps (each step sees D = pixels²·3 values per observation).
WorldTrainOptions DefaultWorldTrainOptions(std::shared_ptr<const domain::WorldSpec> world);
inline constexpr int kRangeSteps = 4000;
inline constexpr int kImageSteps = 3000;

// The losses TrainResult reports: p_loss, z_loss, g_loss, g_nll, g_kl. INVALID_ARGUMENT for bad
// options (an architecture that does not fit the world's sensor among them); see RunTraining.
absl::StatusOr<TrainResult> TrainWorldModels(const WorldTrainOptions& options);

}  // namespace vts::training
