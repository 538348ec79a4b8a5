// File: mlp_zpg.h
// The training of an MLP observation model, shared by Floor Positioning (floor_trainer.h) and
// world files (world_trainer.h), docs/method.md §5: ZNet (Z's observation branch and joint head),
// the batches, and MlpZpgTask, the step both run. Per step: a P step (make Z believe P's
// proposals, Z's features held fixed), then a Z step on true pairs against K perturbed particles,
// P's detached proposals and (by default) K states from the states' own distribution; and a CVAE
// step of G. Z/P and G steps run interleaved. A domain brings only its batches and normalization.
// Training-only: includes torch.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "core/models/bundle.h"
#include "core/training/cvae_net.h"
#include "core/training/mlp_net.h"
#include "core/training/proposal_net.h"
#include "core/training/train_loop.h"
#include "core/training/zpg_nets.h"
#include "core/util/rng.h"

namespace vts::training {

// Z: observation branch m = obs(o), joint head logit = joint([m, s]).
class ZNetImpl : public torch::nn::Module {
 public:
  ZNetImpl(const std::vector<int>& obs_dims, const std::vector<int>& joint_dims);
  // Any architecture with z_obs and z_joint widths (Floor's, a world's).
  template <class Architecture>
  explicit ZNetImpl(const Architecture& arch) : ZNetImpl(arch.z_obs, arch.z_joint) {}
  torch::Tensor Features(torch::Tensor o) { return obs->forward(o); }
  // m: [..., m_dim], s: [..., 2] with the same leading shape → logits [...].
  torch::Tensor Logit(torch::Tensor m, torch::Tensor s);
  MlpNet obs{nullptr}, joint{nullptr};
};
TORCH_MODULE(ZNet);

// One Z/P step's data, normalized as in the bundle (D: the observation's values).
struct ZpBatch {
  torch::Tensor states;     // [B, 2] true states s*
  torch::Tensor obs;        // [B, D] their observations
  torch::Tensor perturbed;  // [B, K, 2] s̃ ~ N(s*, σ²), row b belongs to obs[b]
  torch::Tensor noise;      // [B, K, noise_dim] ε for P
  torch::Tensor uniform;    // [B, K, 2] background negatives, drawn like the true states
};

// One G step's data.
struct GBatch {
  torch::Tensor states;  // [N·M, 2], each state repeated M times
  torch::Tensor obs;     // [N·M, D], M independent observations of it
  torch::Tensor noise;   // [N·M, latent] ε for the reparameterization
};

// Every element of `t` (float, contiguous) a standard normal from `rng`, in order.
void FillNormal(Rng& rng, torch::Tensor& t);

// The inference tensors of all three nets (G's encoder is training-only and left out).
models::TensorMap ExportMlpZpgTensors(ZNet& z, ProposalNet& p, CvaeNet& g);

// The step of Floor's and a world's training; the domain's task derives from it and samples.
class MlpZpgTask : public TrainingTask {
 public:
  struct Schedule {
    int zp_steps = 0, g_steps = 0;
    bool uniform_negatives = true;  // the third negative set of docs/method.md §5
    double zp_lr = 1e-3, g_lr = 1e-3, g_beta = 1.0;
    // Weight of the energy score of P's K proposals against the true state in P's loss (0: the
    // adversarial loss alone). The energy score E‖ŝ − s*‖ − ½E‖ŝ − ŝ'‖ is a strictly proper
    // scoring rule: it is least when the proposals are distributed as the states that produce
    // the observation, every look-alike place included, where the adversarial loss alone lets P
    // settle on one of them.
    double p_energy = 0.0;
    // Cosine decay of every learning rate over its phase's steps, down to this fraction of it
    // (1: constant).
    double lr_final = 1.0;
  };

  // The networks are built here, in the order z, p, g (their initial weights follow torch's
  // seed).
  template <class Architecture>
  MlpZpgTask(const Architecture& arch, const CvaeShape& g_shape, const Schedule& schedule)
      : schedule_(schedule), nets_(arch, g_shape, schedule.zp_lr, schedule.g_lr) {}

  // p_loss, z_loss, g_loss, g_nll, g_kl (p_loss: adversarial + p_energy · energy score).
  std::vector<std::string> loss_names() const override;
  int total_steps() const override;
  StepLosses Step(int step, Rng& rng) override;
  // g_sigma: G's mean output scale.
  std::vector<std::string> log_columns() const override;
  std::vector<std::string> LogValues(int step) const override;
  void SaveState(const std::string& dir) override;
  void LoadState(const std::string& dir) override;
  models::TensorMap ExportTensors() override;

 protected:
  // The domain's batches, drawn from the step's generator (Z/P first, then G).
  virtual ZpBatch SampleZp(Rng& rng) = 0;
  virtual GBatch SampleG(int step, Rng& rng) = 0;

 private:
  void ZpStep(const ZpBatch& b, StepLosses& losses);
  void GStep(const GBatch& b, StepLosses& losses);
  // Sets the learning rates of step `step` (a pure function of it, so a resumed run is exact).
  void SetLearningRates(int step);

  const Schedule schedule_;
  ZpgNets<ZNet> nets_;
};

}  // namespace vts::training
