// File: mlp_net.h
// MlpNet: a stack of Linear layers as a LibTorch module, the building block of every trained
// network (Floor's and Light-Dark's Z, P and G), and its export to a bundle's TensorMap under the
// names the torch-free core/models/mlp.h reads ("NAME.0.weight", "NAME.0.bias", …). Training-only.
#pragma once

#include <string>
#include <vector>

#include <torch/torch.h>

#include "core/models/bundle.h"

namespace vts::training {

// The slope of every LeakyReLU in the trained nets (G's), as in the torch-free inference.
inline constexpr double kLeakySlope = 0.2;

// Linear layers dims[0] → dims[1] → …, with ReLU (LeakyReLU with `leaky`) between them and none
// after the last.
class MlpNetImpl : public torch::nn::Module {
 public:
  MlpNetImpl(const std::vector<int>& dims, bool leaky);
  torch::Tensor forward(torch::Tensor x);
  const std::vector<torch::nn::Linear>& layers() const { return layers_; }

 private:
  std::vector<torch::nn::Linear> layers_;
  bool leaky_;
};
TORCH_MODULE(MlpNet);

// A parameter as a bundle tensor: float32, row-major, its shape kept.
models::Tensor ExportTensor(const torch::Tensor& t);

// Every layer of `mlp` into `out` as NAME.i.weight and NAME.i.bias.
void ExportMlp(const std::string& name, const MlpNet& mlp, models::TensorMap& out);

}  // namespace vts::training
