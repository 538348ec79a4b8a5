// File: floor_trainer.h
// TrainFloorModels: offline training of the Floor Positioning Z, P (adversarial, DualSMC style) and
// G (CVAE with a learned output scale), docs/method.md §5, ending in a model bundle. Z/P and G
// steps run interleaved; the loop around them (checkpoints, resume, manifest, log) is
// train_loop.h's.
#pragma once

#include "absl/status/statusor.h"
#include "core/models/mlp_floor_model.h"
#include "core/training/train_loop.h"

namespace vts::training {

struct FloorTrainOptions {
  TrainLoopOptions loop;        // out_dir: models/floor/<version>
  int zp_steps = 4000;          // Z/P adversarial steps
  int g_steps = 4000;           // G steps (run interleaved with Z/P)
  int batch = 64;               // true pairs per Z/P step
  int particles = 16;           // K perturbed particles (and proposals) per pair
  double perturb_sigma = 0.01;  // σ of the perturbed particles, map units
  // Decision (measured, docs/learned-models.md): add K states uniform in the map per pair as a
  // third negative set, so that Z's logit is a density ratio against a background that covers the
  // whole map, not only the truth's neighbourhood and wherever P happens to propose.
  bool uniform_negatives = true;
  double zp_lr = 1e-3;
  double g_lr = 1e-3;
  double g_beta = 1.0;  // weight of the KL term
  int g_states = 16;    // G batch: states × observations per state
  int g_obs_per_state = 8;
  models::FloorArchitecture arch;
};

// The losses TrainResult reports: p_loss, z_loss, g_loss, g_nll, g_kl.
// INVALID_ARGUMENT for bad options or a checkpoint of other options; see RunTraining.
absl::StatusOr<TrainResult> TrainFloorModels(const FloorTrainOptions& options);

}  // namespace vts::training
