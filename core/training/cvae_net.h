// File: cvae_net.h
// CvaeNet: the G network of both domains as a LibTorch module, a conditional VAE of an output x
// (Floor: the normalized observation; Light-Dark: the encoder's feature) given a condition c (the
// normalized state) with a learned per-dimension output scale log σ. Training reads the encoder
// (x and c → h → μ, log σ²); inference needs only the decoder [c, z] → mean of x and log σ, exported
// as the bundle's g_dec and g_log_sigma. Training-only.
#pragma once

#include <vector>

#include <torch/torch.h>

#include "core/models/bundle.h"
#include "core/training/mlp_net.h"

namespace vts::training {

struct CvaeShape {
  // Which of x and c comes first in the encoder's input. It decides which weights of the encoder's
  // first layer meet which input, so a domain keeps its order to keep its trained weights.
  enum class EncoderInput { kConditionFirst, kOutputFirst };

  std::vector<int> enc;  // encoder widths, input (c and x) first; then the μ and log σ² heads
  std::vector<int> dec;  // decoder widths, [c, z] → mean of x: its output width is x's
  int latent_dim = 0;
  double initial_sigma = 1.0;  // the output scale's start, in x's units
  EncoderInput encoder_input = EncoderInput::kConditionFirst;
};

class CvaeNetImpl : public torch::nn::Module {
 public:
  // The modules register as enc, dec, mu, logvar, log_sigma: that order draws the initial weights
  // from torch's seed.
  explicit CvaeNetImpl(const CvaeShape& shape);
  struct Loss {
    torch::Tensor total, nll, kl;
  };
  // c: [N, condition], x: [N, output], noise: [N, latent] (the reparameterization's ε); total is
  // the Gaussian NLL of x plus beta times the KL to the unit prior.
  Loss Compute(torch::Tensor c, torch::Tensor x, torch::Tensor noise, double beta);
  MlpNet enc{nullptr}, dec{nullptr};
  torch::nn::Linear mu{nullptr}, logvar{nullptr};
  torch::Tensor log_sigma;

 private:
  CvaeShape::EncoderInput encoder_input_;
};
TORCH_MODULE(CvaeNet);

// G's inference tensors: g_dec.* and g_log_sigma (the encoder is training-only and left out).
void ExportCvaeDecoder(const CvaeNet& g, models::TensorMap& out);

}  // namespace vts::training
