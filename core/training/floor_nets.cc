#include "core/training/floor_nets.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"

namespace vts::training {
namespace {

constexpr double kLeakySlope = 0.2;

void ExportMlp(const std::string& net, const MlpNet& mlp, models::TensorMap& out) {
  const auto copy = [](const torch::Tensor& t) {
    const torch::Tensor c = t.detach().to(torch::kCPU).to(torch::kFloat32).contiguous();
    models::Tensor tensor;
    tensor.shape.assign(c.sizes().begin(), c.sizes().end());
    tensor.data.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    return tensor;
  };
  for (size_t i = 0; i < mlp->layers().size(); ++i) {
    out[absl::StrCat(net, ".", i, ".weight")] = copy(mlp->layers()[i]->weight);
    out[absl::StrCat(net, ".", i, ".bias")] = copy(mlp->layers()[i]->bias);
  }
}

}  // namespace

MlpNetImpl::MlpNetImpl(const std::vector<int>& dims, bool leaky) : leaky_(leaky) {
  for (size_t i = 0; i + 1 < dims.size(); ++i) {
    layers_.push_back(register_module(absl::StrCat("l", i), torch::nn::Linear(dims[i], dims[i + 1])));
  }
}

torch::Tensor MlpNetImpl::forward(torch::Tensor x) {
  for (size_t i = 0; i < layers_.size(); ++i) {
    x = layers_[i]->forward(x);
    if (i + 1 < layers_.size()) x = leaky_ ? torch::leaky_relu(x, kLeakySlope) : torch::relu(x);
  }
  return x;
}

ZNetImpl::ZNetImpl(const models::FloorArchitecture& arch) {
  obs = register_module("obs", MlpNet(arch.z_obs, false));
  joint = register_module("joint", MlpNet(arch.z_joint, false));
}

torch::Tensor ZNetImpl::Logit(torch::Tensor m, torch::Tensor s) {
  return joint->forward(torch::cat({m, s}, -1)).squeeze(-1);
}

PNetImpl::PNetImpl(const models::FloorArchitecture& arch) {
  obs = register_module("obs", MlpNet(arch.p_obs, false));
  joint = register_module("joint", MlpNet(arch.p_joint, false));
}

torch::Tensor PNetImpl::forward(torch::Tensor o, torch::Tensor eps) {
  const torch::Tensor e = obs->forward(o).unsqueeze(1).expand({eps.size(0), eps.size(1), -1});
  return joint->forward(torch::cat({e, eps}, -1));
}

GNetImpl::GNetImpl(const models::FloorArchitecture& arch) {
  enc = register_module("enc", MlpNet(arch.g_enc, true));
  dec = register_module("dec", MlpNet(arch.g_dec, true));
  mu = register_module("mu", torch::nn::Linear(arch.g_enc.back(), arch.latent_dim));
  logvar = register_module("logvar", torch::nn::Linear(arch.g_enc.back(), arch.latent_dim));
  // Start wide (σ = 0.3 normalized) and let the NLL shrink it to the sensor noise.
  log_sigma = register_parameter("log_sigma", torch::full({4}, std::log(0.3)));
}

GNetImpl::Loss GNetImpl::Compute(torch::Tensor s, torch::Tensor o, torch::Tensor noise,
                                 double beta) {
  const torch::Tensor h = torch::leaky_relu(enc->forward(torch::cat({s, o}, -1)), kLeakySlope);
  const torch::Tensor m = mu->forward(h), lv = logvar->forward(h).clamp(-12.0, 6.0);
  const torch::Tensor z = m + torch::exp(0.5 * lv) * noise;
  const torch::Tensor mean = dec->forward(torch::cat({s, z}, -1));
  const torch::Tensor nll =
      (0.5 * ((o - mean) * torch::exp(-log_sigma)).pow(2) + log_sigma).sum(-1).mean();
  const torch::Tensor kl = (-0.5 * (1.0 + lv - m.pow(2) - lv.exp())).sum(-1).mean();
  return {nll + beta * kl, nll, kl};
}

models::TensorMap ExportFloorTensors(ZNet& z, PNet& p, GNet& g) {
  models::TensorMap out;
  ExportMlp("z_obs", z->obs, out);
  ExportMlp("z_joint", z->joint, out);
  ExportMlp("p_obs", p->obs, out);
  ExportMlp("p_joint", p->joint, out);
  ExportMlp("g_dec", g->dec, out);
  const torch::Tensor ls = g->log_sigma.detach().contiguous();
  out["g_log_sigma"] = models::Tensor{{4}, {ls.data_ptr<float>(), ls.data_ptr<float>() + 4}};
  return out;
}

}  // namespace vts::training
