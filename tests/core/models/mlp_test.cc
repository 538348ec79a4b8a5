// Tests for Mlp: hand-computed outputs, padding of odd widths, every batch-size remainder of the
// register tiles, activations, and input validation.
#include "core/models/mlp.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tests/testing/status_matchers.h"

namespace vts::models {
namespace {

using ::vts::testing::IsOk;
using ::vts::testing::StatusIs;

TEST(MlpTest, OneLayerByHand) {
  Mlp mlp;
  // W = [[1, 2], [-3, 4], [0.5, 0]], b = [0.5, -1, 0]; ReLU.
  ASSERT_THAT(mlp.AddLayer({1, 2, -3, 4, 0.5f, 0}, {0.5f, -1, 0}, 2, 3, Activation::kRelu), IsOk());
  const float x[2] = {1.0f, -1.0f};
  MlpScratch scratch;
  const float* y = mlp.Forward(x, 2, 1, scratch);
  EXPECT_FLOAT_EQ(y[0], 0.0f);   // 1 - 2 + 0.5 = -0.5 → 0
  EXPECT_FLOAT_EQ(y[1], 0.0f);   // -3 - 4 - 1 = -8 → 0
  EXPECT_FLOAT_EQ(y[2], 0.5f);
  EXPECT_EQ(mlp.output_stride(), 8);
}

TEST(MlpTest, LeakyReluAndLinear) {
  Mlp mlp;
  ASSERT_THAT(mlp.AddLayer({1}, {0}, 1, 1, Activation::kLeakyRelu), IsOk());
  ASSERT_THAT(mlp.AddLayer({2}, {1}, 1, 1, Activation::kNone), IsOk());
  const float x = -5.0f;
  MlpScratch scratch;
  EXPECT_FLOAT_EQ(mlp.Forward(&x, 1, 1, scratch)[0], 2.0f * (-1.0f) + 1.0f);  // 0.2·(-5) = -1
}

TEST(MlpTest, MatchesNaiveForEveryBatchRemainder) {
  const int in = 7, hidden = 37, out = 3;
  std::vector<float> w1(hidden * in), b1(hidden), w2(out * hidden), b2(out);
  for (size_t i = 0; i < w1.size(); ++i) w1[i] = std::sin(0.37f * i);
  for (size_t i = 0; i < b1.size(); ++i) b1[i] = 0.1f * std::cos(1.3f * i);
  for (size_t i = 0; i < w2.size(); ++i) w2[i] = std::cos(0.11f * i);
  for (size_t i = 0; i < b2.size(); ++i) b2[i] = 0.2f * i;
  Mlp mlp;
  ASSERT_THAT(mlp.AddLayer(w1, b1, in, hidden, Activation::kRelu), IsOk());
  ASSERT_THAT(mlp.AddLayer(w2, b2, hidden, out, Activation::kNone), IsOk());
  MlpScratch scratch;
  for (int n = 1; n <= 13; ++n) {
    std::vector<float> x(n * in);
    for (size_t i = 0; i < x.size(); ++i) x[i] = std::sin(0.9f * i + n);
    const float* y = mlp.Forward(x.data(), in, n, scratch);
    for (int r = 0; r < n; ++r) {
      std::vector<double> h(hidden);
      for (int j = 0; j < hidden; ++j) {
        double s = b1[j];
        for (int i = 0; i < in; ++i) s += double{w1[j * in + i]} * x[r * in + i];
        h[j] = std::max(s, 0.0);
      }
      for (int o = 0; o < out; ++o) {
        double s = b2[o];
        for (int j = 0; j < hidden; ++j) s += double{w2[o * hidden + j]} * h[j];
        EXPECT_NEAR(y[r * mlp.output_stride() + o], s, 1e-4) << "n=" << n << " r=" << r;
      }
    }
  }
}

TEST(MlpTest, RejectsMismatchedLayers) {
  Mlp mlp;
  ASSERT_THAT(mlp.AddLayer({1, 2}, {0, 0}, 1, 2, Activation::kRelu), IsOk());
  EXPECT_THAT(mlp.AddLayer({1, 2, 3}, {0}, 3, 1, Activation::kNone),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(mlp.AddLayer({1}, {0}, 2, 1, Activation::kNone),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

}  // namespace
}  // namespace vts::models
