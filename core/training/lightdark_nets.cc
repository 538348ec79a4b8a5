// File: lightdark_nets.cc
// LibTorch modules of the Light-Dark Z, P, G and their export to the bundle's tensor names. The
// 1×1 colour-mix conv is linear and the 3×3 convs ReLU, matching LightDarkModel::EncodeFeature.
#include "core/training/lightdark_nets.h"

#include <string>

#include "absl/strings/str_cat.h"

namespace vts::training {

LdEncoderImpl::LdEncoderImpl(const models::LightDarkArchitecture& arch) {
  if (arch.pointwise) {
    pointwise = register_module("pointwise", torch::nn::Conv2d(torch::nn::Conv2dOptions(3, 3, 1)));
  }
  int in = 3;
  for (size_t i = 0; i < arch.conv_channels.size(); ++i) {
    convs.push_back(register_module(
        absl::StrCat("conv", i),
        torch::nn::Conv2d(torch::nn::Conv2dOptions(in, arch.conv_channels[i], 3)
                              .stride(arch.conv_strides[i])
                              .padding(1))));
    in = arch.conv_channels[i];
  }
  fc = register_module("fc", MlpNet(arch.fc, false));
}

torch::Tensor LdEncoderImpl::forward(torch::Tensor x) {
  if (pointwise) x = pointwise->forward(x);
  for (auto& conv : convs) x = torch::relu(conv->forward(x));
  x = fc->forward(x.flatten(1));
  const torch::Tensor mean = x.mean(-1, true);
  const torch::Tensor var = (x - mean).pow(2).mean(-1, true);
  return (x - mean) / torch::sqrt(var + 1e-5);
}

LdZNetImpl::LdZNetImpl(const models::LightDarkArchitecture& arch) {
  encoder = register_module("encoder", LdEncoder(arch));
  obs = register_module("obs", MlpNet(arch.z_obs, false));
  joint = register_module("joint", MlpNet(arch.z_joint, false));
  heading = register_module("heading", MlpNet(arch.p_heading, false));
}

torch::Tensor LdZNetImpl::Logit(torch::Tensor m, torch::Tensor s) {
  return joint->forward(torch::cat({m, s}, -1)).squeeze(-1);
}

CvaeShape LightDarkCvaeShape(const models::LightDarkArchitecture& arch) {
  // Start wide (σ = 0.5 of a unit-variance feature) and let the NLL shrink it.
  return {arch.g_enc, arch.g_dec, arch.latent_dim, 0.5, CvaeShape::EncoderInput::kOutputFirst};
}

models::TensorMap ExportLightDarkTensors(LdZNet& z, ProposalNet& p, CvaeNet& g) {
  models::TensorMap out;
  LdEncoder& e = z->encoder;
  if (e->pointwise) {
    out["conv_pw.weight"] = ExportTensor(e->pointwise->weight);
    out["conv_pw.bias"] = ExportTensor(e->pointwise->bias);
  }
  for (size_t i = 0; i < e->convs.size(); ++i) {
    out[absl::StrCat("conv.", i, ".weight")] = ExportTensor(e->convs[i]->weight);
    out[absl::StrCat("conv.", i, ".bias")] = ExportTensor(e->convs[i]->bias);
  }
  ExportMlp("fc", e->fc, out);
  ExportMlp("z_obs", z->obs, out);
  ExportMlp("z_joint", z->joint, out);
  ExportMlp("p_heading", z->heading, out);
  ExportProposal(p, out);
  ExportCvaeDecoder(g, out);
  return out;
}

}  // namespace vts::training
