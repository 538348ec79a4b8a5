#include "core/models/mlp.h"

#include <immintrin.h>

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace vts::models {
namespace {

constexpr float kLeakySlope = 0.2f;

// One register tile: R rows × V·8 columns of out = act(bias + a·wt). The weights of a column panel
// (k × V·8 floats) stay in L1 while the rows stream past, which is what makes this close to peak for
// the 100×256×256 products of a Density call.
template <int R, int V>
__attribute__((target("avx2,fma"))) void TileAvx2(const float* a, int lda, const float* wt,
                                                   int ldw, const float* bias, float* c, int ldc,
                                                   int k, int rows, Activation act) {
  __m256 acc[R][V];
  for (int v = 0; v < V; ++v) {
    const __m256 b = _mm256_loadu_ps(bias + 8 * v);
    for (int r = 0; r < R; ++r) acc[r][v] = b;
  }
  for (int i = 0; i < k; ++i) {
    __m256 w[V];
    for (int v = 0; v < V; ++v) w[v] = _mm256_loadu_ps(wt + static_cast<size_t>(i) * ldw + 8 * v);
    for (int r = 0; r < R; ++r) {
      // Rows past `rows` repeat the last valid row, so the loads stay in bounds; never stored.
      const __m256 x = _mm256_broadcast_ss(a + static_cast<size_t>(std::min(r, rows - 1)) * lda + i);
      for (int v = 0; v < V; ++v) acc[r][v] = _mm256_fmadd_ps(x, w[v], acc[r][v]);
    }
  }
  const __m256 zero = _mm256_setzero_ps();
  const __m256 slope = _mm256_set1_ps(kLeakySlope);
  for (int r = 0; r < R && r < rows; ++r) {
    for (int v = 0; v < V; ++v) {
      __m256 y = acc[r][v];
      if (act == Activation::kRelu) {
        y = _mm256_max_ps(y, zero);
      } else if (act == Activation::kLeakyRelu) {
        y = _mm256_max_ps(y, _mm256_mul_ps(y, slope));
      }
      _mm256_storeu_ps(c + static_cast<size_t>(r) * ldc + 8 * v, y);
    }
  }
}

// Runs the rows [r, r + rows) of one column panel with a tile of exactly `rows` rows, so that a
// single row (Generate, Encode) does not pay for six.
template <int V>
__attribute__((target("avx2,fma"))) void PanelRemainder(const float* a, int lda, const float* wt,
                                                        int ldw, const float* bias, float* c,
                                                        int k, int rows, Activation act) {
  switch (rows) {
    case 1: return TileAvx2<1, V>(a, lda, wt, ldw, bias, c, ldw, k, 1, act);
    case 2: return TileAvx2<2, V>(a, lda, wt, ldw, bias, c, ldw, k, 2, act);
    case 3: return TileAvx2<3, V>(a, lda, wt, ldw, bias, c, ldw, k, 3, act);
    case 4: return TileAvx2<4, V>(a, lda, wt, ldw, bias, c, ldw, k, 4, act);
    default: return TileAvx2<5, V>(a, lda, wt, ldw, bias, c, ldw, k, rows, act);
  }
}

template <int V>
__attribute__((target("avx2,fma"))) void PanelAvx2(const float* a, int lda, int n, int k,
                                                   const float* wt, int ldw, const float* bias,
                                                   float* c, Activation act) {
  constexpr int kRows = 6;
  int r = 0;
  for (; r + kRows <= n; r += kRows) {
    TileAvx2<kRows, V>(a + static_cast<size_t>(r) * lda, lda, wt, ldw, bias,
                       c + static_cast<size_t>(r) * ldw, ldw, k, kRows, act);
  }
  if (r < n) {
    PanelRemainder<V>(a + static_cast<size_t>(r) * lda, lda, wt, ldw, bias,
                      c + static_cast<size_t>(r) * ldw, k, n - r, act);
  }
}

__attribute__((target("avx2,fma"))) void DenseAvx2(const float* a, int lda, int n, int k,
                                                    const float* wt, int ldw, const float* bias,
                                                    float* c, Activation act) {
  for (int col = 0; col < ldw;) {
    // Single rows are bound by weight loads, not FMAs: wider panels keep more loads in flight.
    if (n == 1 && ldw - col >= 32) {
      PanelAvx2<4>(a, lda, n, k, wt + col, ldw, bias + col, c + col, act);
      col += 32;
    } else if (ldw - col >= 16) {
      PanelAvx2<2>(a, lda, n, k, wt + col, ldw, bias + col, c + col, act);
      col += 16;
    } else {
      PanelAvx2<1>(a, lda, n, k, wt + col, ldw, bias + col, c + col, act);
      col += 8;
    }
  }
}

// Portable fallback with the same summation order per output (bias, then i = 0..k-1), though FMA
// rounding makes it differ from the AVX2 path in the last bits.
void DensePortable(const float* a, int lda, int n, int k, const float* wt, int ldw,
                   const float* bias, float* c, Activation act) {
  for (int r = 0; r < n; ++r) {
    float* out = c + static_cast<size_t>(r) * ldw;
    for (int o = 0; o < ldw; ++o) out[o] = bias[o];
    for (int i = 0; i < k; ++i) {
      const float x = a[static_cast<size_t>(r) * lda + i];
      const float* w = wt + static_cast<size_t>(i) * ldw;
      for (int o = 0; o < ldw; ++o) out[o] += x * w[o];
    }
    for (int o = 0; o < ldw; ++o) {
      if (act == Activation::kRelu) out[o] = std::max(out[o], 0.0f);
      if (act == Activation::kLeakyRelu) out[o] = std::max(out[o], out[o] * kLeakySlope);
    }
  }
}

bool DetectAvx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

}  // namespace

bool Mlp::UsesAvx2() {
  static const bool avx2 = DetectAvx2();
  return avx2;
}

absl::Status Mlp::AddLayer(const std::vector<float>& weight, const std::vector<float>& bias,
                           int in, int out, Activation activation) {
  if (in <= 0 || out <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("layer size ", in, "x", out, " is not positive"));
  }
  if (!layers_.empty() && layers_.back().out != in) {
    return absl::InvalidArgumentError(absl::StrCat("layer input ", in, " does not match previous ",
                                                   "output ", layers_.back().out));
  }
  if (weight.size() != static_cast<size_t>(in) * out || bias.size() != static_cast<size_t>(out)) {
    return absl::InvalidArgumentError(absl::StrCat("layer ", in, "->", out, " got ", weight.size(),
                                                   " weights and ", bias.size(), " biases"));
  }
  Layer layer;
  layer.in = in;
  layer.out = out;
  layer.out_padded = (out + 7) / 8 * 8;
  layer.activation = activation;
  layer.wt.assign(static_cast<size_t>(in) * layer.out_padded, 0.0f);
  layer.bias.assign(layer.out_padded, 0.0f);
  for (int o = 0; o < out; ++o) {
    layer.bias[o] = bias[o];
    for (int i = 0; i < in; ++i) {
      layer.wt[static_cast<size_t>(i) * layer.out_padded + o] = weight[static_cast<size_t>(o) * in + i];
    }
  }
  max_width_ = std::max(max_width_, layer.out_padded);
  layers_.push_back(std::move(layer));
  return absl::OkStatus();
}

float* FillEmbeddingWithNoise(const float* e, int e_dim, int noise_dim, int n, Rng& rng,
                              std::vector<float>& buffer) {
  const int width = e_dim + noise_dim;
  if (buffer.size() < static_cast<size_t>(n) * width) buffer.resize(static_cast<size_t>(n) * width);
  for (int i = 0; i < n; ++i) {
    float* row = buffer.data() + static_cast<size_t>(i) * width;
    std::copy(e, e + e_dim, row);
    for (int k = 0; k < noise_dim; ++k) row[e_dim + k] = static_cast<float>(rng.Normal());
  }
  return buffer.data();
}

const float* Mlp::Forward(const float* input, int input_stride, int n, MlpScratch& scratch) const {
  const size_t needed = static_cast<size_t>(std::max(n, 1)) * max_width_;
  if (scratch.a.size() < needed) scratch.a.resize(needed);
  if (scratch.b.size() < needed) scratch.b.resize(needed);
  const float* src = input;
  int src_stride = input_stride;
  float* dst = scratch.a.data();
  for (const Layer& layer : layers_) {
    if (n > 0) {
      if (UsesAvx2()) {
        DenseAvx2(src, src_stride, n, layer.in, layer.wt.data(), layer.out_padded,
                  layer.bias.data(), dst, layer.activation);
      } else {
        DensePortable(src, src_stride, n, layer.in, layer.wt.data(), layer.out_padded,
                      layer.bias.data(), dst, layer.activation);
      }
    }
    src = dst;
    src_stride = layer.out_padded;
    dst = (dst == scratch.a.data()) ? scratch.b.data() : scratch.a.data();
  }
  return src;
}

}  // namespace vts::models
