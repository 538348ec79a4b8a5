#include "core/training/floor_nets.h"

namespace vts::training {

ZNetImpl::ZNetImpl(const models::FloorArchitecture& arch) {
  obs = register_module("obs", MlpNet(arch.z_obs, false));
  joint = register_module("joint", MlpNet(arch.z_joint, false));
}

torch::Tensor ZNetImpl::Logit(torch::Tensor m, torch::Tensor s) {
  return joint->forward(torch::cat({m, s}, -1)).squeeze(-1);
}

CvaeShape FloorCvaeShape(const models::FloorArchitecture& arch) {
  // Start wide (σ = 0.3 normalized) and let the NLL shrink it to the sensor noise.
  return {arch.g_enc, arch.g_dec, arch.latent_dim, 0.3, CvaeShape::EncoderInput::kConditionFirst};
}

models::TensorMap ExportFloorTensors(ZNet& z, ProposalNet& p, CvaeNet& g) {
  models::TensorMap out;
  ExportMlp("z_obs", z->obs, out);
  ExportMlp("z_joint", z->joint, out);
  ExportProposal(p, out);
  ExportCvaeDecoder(g, out);
  return out;
}

}  // namespace vts::training
