// File: lightdark_nets.cc
// LibTorch modules of the Light-Dark Z, P, G and their export to the bundle's tensor names. The
// 1×1 colour-mix conv is linear and the 3×3 convs ReLU, matching LightDarkModel::EncodeFeature.
#include "core/training/lightdark_nets.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"

namespace vts::training {
namespace {

constexpr double kLeakySlope = 0.2;

models::Tensor Copy(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kCPU).to(torch::kFloat32).contiguous();
  models::Tensor tensor;
  tensor.shape.assign(c.sizes().begin(), c.sizes().end());
  tensor.data.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  return tensor;
}

void ExportMlp(const std::string& net, const MlpNet& mlp, models::TensorMap& out) {
  for (size_t i = 0; i < mlp->layers().size(); ++i) {
    out[absl::StrCat(net, ".", i, ".weight")] = Copy(mlp->layers()[i]->weight);
    out[absl::StrCat(net, ".", i, ".bias")] = Copy(mlp->layers()[i]->bias);
  }
}

}  // namespace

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

LdPNetImpl::LdPNetImpl(const models::LightDarkArchitecture& arch) {
  obs = register_module("obs", MlpNet(arch.p_obs, false));
  joint = register_module("joint", MlpNet(arch.p_joint, false));
}

torch::Tensor LdPNetImpl::forward(torch::Tensor f, torch::Tensor eps) {
  const torch::Tensor e = obs->forward(f).unsqueeze(1).expand({eps.size(0), eps.size(1), -1});
  return joint->forward(torch::cat({e, eps}, -1));
}

LdGNetImpl::LdGNetImpl(const models::LightDarkArchitecture& arch) {
  enc = register_module("enc", MlpNet(arch.g_enc, true));
  dec = register_module("dec", MlpNet(arch.g_dec, true));
  mu = register_module("mu", torch::nn::Linear(arch.g_enc.back(), arch.latent_dim));
  logvar = register_module("logvar", torch::nn::Linear(arch.g_enc.back(), arch.latent_dim));
  // Start wide (σ = 0.5 of a unit-variance feature) and let the NLL shrink it.
  log_sigma = register_parameter("log_sigma", torch::full({arch.feature_dim()}, std::log(0.5)));
}

LdGNetImpl::Loss LdGNetImpl::Compute(torch::Tensor c, torch::Tensor f, torch::Tensor noise,
                                     double beta) {
  const torch::Tensor h = torch::leaky_relu(enc->forward(torch::cat({f, c}, -1)), kLeakySlope);
  const torch::Tensor m = mu->forward(h), lv = logvar->forward(h).clamp(-12.0, 6.0);
  const torch::Tensor z = m + torch::exp(0.5 * lv) * noise;
  const torch::Tensor mean = dec->forward(torch::cat({c, z}, -1));
  const torch::Tensor nll =
      (0.5 * ((f - mean) * torch::exp(-log_sigma)).pow(2) + log_sigma).sum(-1).mean();
  const torch::Tensor kl = (-0.5 * (1.0 + lv - m.pow(2) - lv.exp())).sum(-1).mean();
  return {nll + beta * kl, nll, kl};
}

models::TensorMap ExportLightDarkTensors(LdZNet& z, LdPNet& p, LdGNet& g) {
  models::TensorMap out;
  LdEncoder& e = z->encoder;
  if (e->pointwise) {
    out["conv_pw.weight"] = Copy(e->pointwise->weight);
    out["conv_pw.bias"] = Copy(e->pointwise->bias);
  }
  for (size_t i = 0; i < e->convs.size(); ++i) {
    out[absl::StrCat("conv.", i, ".weight")] = Copy(e->convs[i]->weight);
    out[absl::StrCat("conv.", i, ".bias")] = Copy(e->convs[i]->bias);
  }
  ExportMlp("fc", e->fc, out);
  ExportMlp("z_obs", z->obs, out);
  ExportMlp("z_joint", z->joint, out);
  ExportMlp("p_heading", z->heading, out);
  ExportMlp("p_obs", p->obs, out);
  ExportMlp("p_joint", p->joint, out);
  ExportMlp("g_dec", g->dec, out);
  out["g_log_sigma"] = Copy(g->log_sigma);
  return out;
}

}  // namespace vts::training
