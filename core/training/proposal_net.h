// File: proposal_net.h
// ProposalNet: the P network of both domains as a LibTorch module. An observation branch reads the
// observation's input (Floor: the normalized wall distances; Light-Dark: the conv encoder's
// feature), a joint head maps [branch output, ε] to a proposed state in normalized units
// (unclamped during training). Exported as the bundle's p_obs and p_joint. Training-only.
#pragma once

#include <vector>

#include <torch/torch.h>

#include "core/models/bundle.h"
#include "core/training/mlp_net.h"

namespace vts::training {

class ProposalNetImpl : public torch::nn::Module {
 public:
  // The widths of the two MLPs, input first (joint's input: obs's output + the noise width).
  ProposalNetImpl(const std::vector<int>& obs_dims, const std::vector<int>& joint_dims);
  // x: [B, in], eps: [B, K, noise] → [B, K, state].
  torch::Tensor forward(torch::Tensor x, torch::Tensor eps);
  MlpNet obs{nullptr}, joint{nullptr};
};
TORCH_MODULE(ProposalNet);

// P's inference tensors: p_obs.* and p_joint.*.
void ExportProposal(const ProposalNet& p, models::TensorMap& out);

}  // namespace vts::training
