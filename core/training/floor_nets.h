// File: floor_nets.h
// The Floor Positioning networks Z, P and G as LibTorch modules, built from the same
// FloorArchitecture the torch-free inference reads from a bundle, and exported to a TensorMap under
// the bundle's tensor names ("z_obs.0.weight", …, "g_log_sigma"). P and G are the shared
// ProposalNet and CvaeNet in Floor's shapes. Training-only: this and the other core/training files
// are the only places that include <torch/…>.
#pragma once

#include <torch/torch.h>

#include "core/models/bundle.h"
#include "core/models/mlp_floor_model.h"
#include "core/training/cvae_net.h"
#include "core/training/mlp_net.h"
#include "core/training/proposal_net.h"

namespace vts::training {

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

// G: x = the observation o [N, 4] given c = the state s [N, 2]; the encoder reads [s, o].
CvaeShape FloorCvaeShape(const models::FloorArchitecture& arch);

// The inference tensors of all three nets (G's encoder is training-only and left out).
models::TensorMap ExportFloorTensors(ZNet& z, ProposalNet& p, CvaeNet& g);

}  // namespace vts::training
