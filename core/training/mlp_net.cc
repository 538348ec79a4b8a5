#include "core/training/mlp_net.h"

#include "absl/strings/str_cat.h"

namespace vts::training {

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

models::Tensor ExportTensor(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kCPU).to(torch::kFloat32).contiguous();
  models::Tensor tensor;
  tensor.shape.assign(c.sizes().begin(), c.sizes().end());
  tensor.data.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  return tensor;
}

void ExportMlp(const std::string& name, const MlpNet& mlp, models::TensorMap& out) {
  for (size_t i = 0; i < mlp->layers().size(); ++i) {
    out[absl::StrCat(name, ".", i, ".weight")] = ExportTensor(mlp->layers()[i]->weight);
    out[absl::StrCat(name, ".", i, ".bias")] = ExportTensor(mlp->layers()[i]->bias);
  }
}

}  // namespace vts::training
