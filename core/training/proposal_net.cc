#include "core/training/proposal_net.h"

namespace vts::training {

ProposalNetImpl::ProposalNetImpl(const std::vector<int>& obs_dims,
                                 const std::vector<int>& joint_dims) {
  obs = register_module("obs", MlpNet(obs_dims, false));
  joint = register_module("joint", MlpNet(joint_dims, false));
}

torch::Tensor ProposalNetImpl::forward(torch::Tensor x, torch::Tensor eps) {
  const torch::Tensor e = obs->forward(x).unsqueeze(1).expand({eps.size(0), eps.size(1), -1});
  return joint->forward(torch::cat({e, eps}, -1));
}

void ExportProposal(const ProposalNet& p, models::TensorMap& out) {
  ExportMlp("p_obs", p->obs, out);
  ExportMlp("p_joint", p->joint, out);
}

}  // namespace vts::training
