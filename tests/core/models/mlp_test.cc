// Tests for Mlp: hand-computed outputs, padding of odd widths, every batch-size remainder of the
// register tiles on every ISA this CPU has, bit-equality of the SIMD kernels, activations, and
// input validation.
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

TEST(MlpTest, MatchesNaiveForEveryBatchRemainderOnEveryIsa) {
  const int in = 7, hidden = 77, out = 3;
  std::vector<float> w1(hidden * in), b1(hidden), w2(out * hidden), b2(out);
  for (size_t i = 0; i < w1.size(); ++i) w1[i] = std::sin(0.37f * i);
  for (size_t i = 0; i < b1.size(); ++i) b1[i] = 0.1f * std::cos(1.3f * i);
  for (size_t i = 0; i < w2.size(); ++i) w2[i] = std::cos(0.11f * i);
  for (size_t i = 0; i < b2.size(); ++i) b2[i] = 0.2f * i;
  for (MlpIsa isa : {MlpIsa::kPortable, MlpIsa::kAvx2, MlpIsa::kAvx512}) {
    if (!Mlp::Supports(isa)) continue;
    Mlp mlp(isa);
    ASSERT_THAT(mlp.AddLayer(w1, b1, in, hidden, Activation::kRelu), IsOk());
    ASSERT_THAT(mlp.AddLayer(w2, b2, hidden, out, Activation::kNone), IsOk());
    MlpScratch scratch;
    for (int n = 1; n <= 19; ++n) {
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
          EXPECT_NEAR(y[r * mlp.output_stride() + o], s, 1e-4)
              << "isa=" << static_cast<int>(isa) << " n=" << n << " r=" << r;
        }
      }
    }
  }
}

// The planner's actions must not depend on the machine's ISA: every SIMD kernel sums each output in
// the same order, so they agree to the bit, over every tile and panel remainder.
TEST(MlpTest, SimdKernelsAgreeToTheBit) {
  if (!Mlp::Supports(MlpIsa::kAvx512)) GTEST_SKIP() << "no AVX-512 on this CPU";
  const std::vector<int> dims = {19, 120, 37, 4};
  Mlp avx2(MlpIsa::kAvx2), avx512(MlpIsa::kAvx512);
  for (size_t l = 0; l + 1 < dims.size(); ++l) {
    std::vector<float> w(dims[l] * dims[l + 1]), b(dims[l + 1]);
    for (size_t i = 0; i < w.size(); ++i) w[i] = std::sin(0.37f * i + l) / 3;
    for (size_t i = 0; i < b.size(); ++i) b[i] = 0.1f * std::cos(1.3f * i + l);
    const Activation act = l == 0   ? Activation::kRelu
                           : l == 1 ? Activation::kLeakyRelu
                                    : Activation::kNone;
    ASSERT_THAT(avx2.AddLayer(w, b, dims[l], dims[l + 1], act), IsOk());
    ASSERT_THAT(avx512.AddLayer(w, b, dims[l], dims[l + 1], act), IsOk());
  }
  MlpScratch s2, s512;
  for (int n = 1; n <= 27; ++n) {
    std::vector<float> x(n * dims[0]);
    for (size_t i = 0; i < x.size(); ++i) x[i] = std::sin(0.9f * i + n);
    const float* y2 = avx2.Forward(x.data(), dims[0], n, s2);
    const float* y512 = avx512.Forward(x.data(), dims[0], n, s512);
    for (int i = 0; i < n * avx2.output_stride(); ++i) {
      ASSERT_EQ(y2[i], y512[i]) << "n=" << n << " i=" << i;
    }
  }
}

TEST(MlpTest, BestIsaIsSupported) {
  EXPECT_TRUE(Mlp::Supports(Mlp::BestIsa()));
  EXPECT_EQ(Mlp().isa(), Mlp::BestIsa());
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
