// File: lightdark_nets.h
// The 3D Light-Dark networks as LibTorch modules, built from the LightDarkArchitecture that the
// torch-free LightDarkModel reads from a bundle, and exported under the bundle's tensor names
// ("conv.0.weight", "z_joint.1.bias", …, "g_log_sigma"). One conv encoder is shared: Z's loss and
// the heading classifier train it; P and G (the shared ProposalNet and CvaeNet in Light-Dark's
// shapes) read its feature detached. Training-only.
#pragma once

#include <torch/torch.h>

#include "core/models/bundle.h"
#include "core/models/lightdark_model.h"
#include "core/training/cvae_net.h"
#include "core/training/mlp_net.h"
#include "core/training/proposal_net.h"

namespace vts::training {

// Image [B, 3, 32, 32] (normalized) → standardized feature [B, F].
class LdEncoderImpl : public torch::nn::Module {
 public:
  explicit LdEncoderImpl(const models::LightDarkArchitecture& arch);
  torch::Tensor forward(torch::Tensor x);
  torch::nn::Conv2d pointwise{nullptr};
  std::vector<torch::nn::Conv2d> convs;
  MlpNet fc{nullptr};
};
TORCH_MODULE(LdEncoder);

// Z (encoder, observation branch, joint head) plus the heading classifier on the same feature.
class LdZNetImpl : public torch::nn::Module {
 public:
  explicit LdZNetImpl(const models::LightDarkArchitecture& arch);
  // m: [..., m], s: [..., 4] (x, y normalized, cos θ, sin θ) → logits [...].
  torch::Tensor Logit(torch::Tensor m, torch::Tensor s);
  LdEncoder encoder{nullptr};
  MlpNet obs{nullptr}, joint{nullptr}, heading{nullptr};
};
TORCH_MODULE(LdZNet);

// G: x = the feature f [N, F] given c = (x, y normalized, cos θ, sin θ); the encoder reads [f, c].
CvaeShape LightDarkCvaeShape(const models::LightDarkArchitecture& arch);

models::TensorMap ExportLightDarkTensors(LdZNet& z, ProposalNet& p, CvaeNet& g);

}  // namespace vts::training
