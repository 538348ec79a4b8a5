// Tests for the torch Floor networks: output shapes, the tensor export matching the bundle's
// expected names and shapes, and the torch-free inference reproducing torch's forward pass.
#include "core/training/floor_nets.h"

#include <gtest/gtest.h>

#include "core/models/mlp_floor_model.h"
#include "tests/testing/status_matchers.h"

namespace vts::training {
namespace {

using ::vts::testing::IsOk;

TEST(FloorNetsTest, Shapes) {
  torch::manual_seed(0);
  const models::FloorArchitecture arch;  // the spec's sizes
  ZNet z(arch);
  ProposalNet p(arch.p_obs, arch.p_joint);
  CvaeNet g(FloorCvaeShape(arch));
  const torch::Tensor o = torch::randn({5, 4});
  const torch::Tensor m = z->Features(o);
  EXPECT_EQ(m.sizes(), (std::vector<int64_t>{5, 16}));
  EXPECT_EQ(z->Logit(m, torch::randn({5, 2})).sizes(), (std::vector<int64_t>{5}));
  EXPECT_EQ(p->forward(o, torch::randn({5, 3, 64})).sizes(), (std::vector<int64_t>{5, 3, 2}));
  const CvaeNetImpl::Loss loss = g->Compute(torch::randn({5, 2}), o, torch::randn({5, 64}), 1.0);
  EXPECT_EQ(loss.total.dim(), 0);
  EXPECT_TRUE(torch::isfinite(loss.total).item<bool>());
}

TEST(FloorNetsTest, ExportMatchesArchitectureAndInference) {
  torch::manual_seed(1);
  const models::FloorArchitecture arch = models::FloorArchitecture::WithHiddenWidth(32);
  ZNet z(arch);
  ProposalNet p(arch.p_obs, arch.p_joint);
  CvaeNet g(FloorCvaeShape(arch));
  const models::TensorMap tensors = ExportMlpZpgTensors(z, p, g);
  const auto expected = arch.InferenceTensors();
  ASSERT_EQ(tensors.size(), expected.size());
  for (const auto& [name, shape] : expected) {
    ASSERT_TRUE(tensors.count(name)) << name;
    EXPECT_EQ(tensors.at(name).shape, shape) << name;
  }
  nlohmann::json manifest{{"domain", "floor"},
                          {"architecture", arch.ToJson()},
                          {"normalization", models::FloorNormalization().ToJson()}};
  auto model = models::MlpFloorModel::FromBundle(models::Bundle{"mem", manifest, tensors});
  ASSERT_THAT(model, IsOk());

  // Torch on normalized inputs vs the Eigen/AVX2 path on raw inputs.
  const models::FloorNormalization norm;
  Observation o;
  o.values = {0.35f, 0.07f, 1.6f, 0.43f};
  torch::Tensor o_norm = torch::empty({1, 4});
  for (int k = 0; k < 4; ++k) o_norm[0][k] = (o.values[k] - norm.obs_mean[k]) / norm.obs_scale[k];
  StateMatrix states(3, 2);
  states << 0.3f, 0.05f, 1.1f, 0.8f, 1.9f, 0.42f;
  torch::Tensor s_norm = torch::empty({3, 2});
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 2; ++c) s_norm[i][c] = (states(i, c) - norm.state_mean[c]) / norm.state_scale[c];
  }
  torch::NoGradGuard no_grad;
  const torch::Tensor logits = z->Logit(z->Features(o_norm).expand({3, -1}), s_norm);
  auto f = (*model)->Encode(o);
  ASSERT_THAT(f, IsOk());
  Eigen::VectorXf out;
  (*model)->Density(*f, states, out);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out[i], logits[i].item<float>(), 1e-4);
}

}  // namespace
}  // namespace vts::training
