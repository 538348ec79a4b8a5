#include "core/training/cvae_net.h"

#include <cmath>

namespace vts::training {

CvaeNetImpl::CvaeNetImpl(const CvaeShape& shape) : encoder_input_(shape.encoder_input) {
  enc = register_module("enc", MlpNet(shape.enc, true));
  dec = register_module("dec", MlpNet(shape.dec, true));
  mu = register_module("mu", torch::nn::Linear(shape.enc.back(), shape.latent_dim));
  logvar = register_module("logvar", torch::nn::Linear(shape.enc.back(), shape.latent_dim));
  log_sigma =
      register_parameter("log_sigma", torch::full({shape.dec.back()}, std::log(shape.initial_sigma)));
}

CvaeNetImpl::Loss CvaeNetImpl::Compute(torch::Tensor c, torch::Tensor x, torch::Tensor noise,
                                       double beta) {
  const torch::Tensor input = encoder_input_ == CvaeShape::EncoderInput::kConditionFirst
                                  ? torch::cat({c, x}, -1)
                                  : torch::cat({x, c}, -1);
  const torch::Tensor h = torch::leaky_relu(enc->forward(input), kLeakySlope);
  const torch::Tensor m = mu->forward(h), lv = logvar->forward(h).clamp(-12.0, 6.0);
  const torch::Tensor z = m + torch::exp(0.5 * lv) * noise;
  const torch::Tensor mean = dec->forward(torch::cat({c, z}, -1));
  const torch::Tensor nll =
      (0.5 * ((x - mean) * torch::exp(-log_sigma)).pow(2) + log_sigma).sum(-1).mean();
  const torch::Tensor kl = (-0.5 * (1.0 + lv - m.pow(2) - lv.exp())).sum(-1).mean();
  return {nll + beta * kl, nll, kl};
}

void ExportCvaeDecoder(const CvaeNet& g, models::TensorMap& out) {
  ExportMlp("g_dec", g->dec, out);
  out["g_log_sigma"] = ExportTensor(g->log_sigma);
}

}  // namespace vts::training
