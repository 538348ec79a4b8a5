// File: lightdark_trainer.h
// TrainLightDarkModels: offline training of the 3D Light-Dark Z, P (docs/method.md §5: P trained to
// fool Z; Z against uniform free states by default, or the spec's negatives — perturbed particles,
// σ 0.1 in the dark and 0.01 in the light, each paired with its own sample's observation, and P's
// proposals; noise curriculum 0/10/20/40% by quarters) and, afterwards on the frozen encoder, G (a
// CVAE over the encoder feature on 40% noise). The loop around the steps (checkpoints, exact
// resume, manifest, log) is train_loop.h's.
#pragma once

#include "absl/status/statusor.h"
#include "core/models/lightdark_model.h"
#include "core/training/train_loop.h"

namespace vts::training {

struct LightDarkTrainOptions {
  TrainLoopOptions loop;  // out_dir: models/lightdark/<version>
  int zp_steps = 3000;    // Z/P adversarial steps
  int g_steps = 2000;     // G steps, after Z/P
  int batch = 64;         // true pairs per Z/P step
  int particles = 16;     // K perturbed particles (and proposals) per pair
  double sigma_dark = 0.1, sigma_light = 0.01;
  double wrong_heading = 0.25;  // share of perturbed particles also given a wrong heading
  // Z's negatives. The spec's objective is uniform_negatives = 0, proposal_negatives = 0.5: half
  // perturbed particles (σ around the truth), half P's detached proposals. Both sit where the
  // truth is, so Z learns log p(s|o) − log q(s|o) with q peaked at the truth: a flat likelihood.
  // The default replaces them with states uniform over the free space (the states' marginal), so
  // that logit Z estimates log p(o|s) − log p(o), the density ratio the filter and the tree use.
  // Measured in docs/lightdark-learned.md (2000 steps: 100 % / 20.3 steps against 47–94 %).
  // Share of perturbed particles moved to a uniform free position instead.
  double uniform_negatives = 1.0;
  // Weight of the detached proposals P(o) among the negatives; the perturbed or uniform ones get
  // 1 − this weight. P itself is trained against Z either way.
  double proposal_negatives = 0.0;
  double zp_lr = 1e-3;
  double g_lr = 1e-3;
  double g_beta = 1.0;
  int g_states = 32;  // G batch: states × noisy observations per state
  int g_obs_per_state = 4;
  int pool = 16384;  // pre-rendered clean images
  int refresh = 16;  // pool entries re-rendered per step
  models::LightDarkArchitecture arch;
};

// The losses TrainResult reports: p_loss, z_loss, heading_loss (the Z/P phase), g_loss, g_nll,
// g_kl (the G phase). Errors as RunTraining's.
absl::StatusOr<TrainResult> TrainLightDarkModels(const LightDarkTrainOptions& options);

}  // namespace vts::training
