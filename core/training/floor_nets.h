// File: floor_nets.h
// The Floor Positioning networks Z, P and G as LibTorch modules, built from the same
// FloorArchitecture the torch-free inference reads from a bundle, and exported to a TensorMap under
// the bundle's tensor names ("z_obs.0.weight", …, "g_log_sigma"). Training-only: this and the other
// core/training files are the only places that include <torch/…>.
#pragma once

#include <vector>

#include <torch/torch.h>

#include "core/models/bundle.h"
#include "core/models/mlp_floor_model.h"

namespace vts::training {

// A stack of Linear layers with an activation between them (none after the last).
class MlpNetImpl : public torch::nn::Module {
 public:
  MlpNetImpl(const std::vector<int>& dims, bool leaky);
  torch::Tensor forward(torch::Tensor x);
  const std::vector<torch::nn::Linear>& layers() const { return layers_; }

 private:
  std::vector<torch::nn::Linear> layers_;
  bool leaky_;
};
TORCH_MODULE(MlpNet);

// Z: observation branch m = z_obs(o), joint head logit = z_joint([m, s]).
class ZNetImpl : public torch::nn::Module {
 public:
  explicit ZNetImpl(const models::FloorArchitecture& arch);
  torch::Tensor Features(torch::Tensor o) { return obs->forward(o); }
  // m: [..., m_dim], s: [..., 2] with the same leading shape → logits [...].
  torch::Tensor Logit(torch::Tensor m, torch::Tensor s);
  MlpNet obs{nullptr}, joint{nullptr};
};
TORCH_MODULE(ZNet);

// P: e = p_obs(o); ŝ = p_joint([e, ε]) in normalized state units (unclamped during training).
class PNetImpl : public torch::nn::Module {
 public:
  explicit PNetImpl(const models::FloorArchitecture& arch);
  // o: [B, 4], eps: [B, K, noise] → [B, K, 2].
  torch::Tensor forward(torch::Tensor o, torch::Tensor eps);
  MlpNet obs{nullptr}, joint{nullptr};
};
TORCH_MODULE(PNet);

// G: CVAE with a learned per-dimension output scale (log σ, normalized observation units).
class GNetImpl : public torch::nn::Module {
 public:
  explicit GNetImpl(const models::FloorArchitecture& arch);
  struct Loss {
    torch::Tensor total, nll, kl;
  };
  // s: [N, 2], o: [N, 4], noise: [N, latent] (the reparameterization's ε).
  Loss Compute(torch::Tensor s, torch::Tensor o, torch::Tensor noise, double beta);
  MlpNet enc{nullptr}, dec{nullptr};
  torch::nn::Linear mu{nullptr}, logvar{nullptr};
  torch::Tensor log_sigma;
};
TORCH_MODULE(GNet);

// The inference tensors of all three nets (G's encoder is training-only and left out).
models::TensorMap ExportFloorTensors(ZNet& z, PNet& p, GNet& g);

}  // namespace vts::training
