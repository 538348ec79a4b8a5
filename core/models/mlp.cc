#include "core/models/mlp.h"

#include <immintrin.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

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
  // Rows past `rows` repeat the last valid row, so the loads stay in bounds; never stored.
  const float* row[R];
  for (int r = 0; r < R; ++r) row[r] = a + static_cast<size_t>(std::min(r, rows - 1)) * lda;
  for (int i = 0; i < k; ++i) {
    __m256 w[V];
    for (int v = 0; v < V; ++v) w[v] = _mm256_loadu_ps(wt + static_cast<size_t>(i) * ldw + 8 * v);
    for (int r = 0; r < R; ++r) {
      const __m256 x = _mm256_broadcast_ss(row[r] + i);
      for (int v = 0; v < V; ++v) acc[r][v] = _mm256_fmadd_ps(x, w[v], acc[r][v]);
    }
  }
  const __m256 zero = _mm256_setzero_ps();
  const __m256 slope = _mm256_set1_ps(kLeakySlope);
  // Fully unrolled with a test per store: a loop that stopped at `rows` would index acc at run
  // time, and GCC then keeps acc in memory, storing every accumulator on every step of the k loop.
#pragma GCC unroll 16
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 4
    for (int v = 0; v < V; ++v) {
      if (r >= rows) continue;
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

// The AVX-512 kernel: the same tiles 16 columns wide. Zen 5 and recent Intel cores execute 512-bit
// FMAs at full width, which doubles the FP32 peak over AVX2 (bench/mlp_kernels_bench.cc measures
// it). Each output still sees bias, then i = 0..k-1, so the results equal the AVX2 kernel's.
// (GCC 12's _mm512_max_ps passes an _mm512_undefined_ps and then warns about it.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
template <int R, int V>
__attribute__((target("avx512f,avx2,fma"))) void TileAvx512(const float* a, int lda,
                                                            const float* wt, int ldw,
                                                            const float* bias, float* c, int ldc,
                                                            int k, int rows, Activation act) {
  __m512 acc[R][V];
  for (int v = 0; v < V; ++v) {
    const __m512 b = _mm512_loadu_ps(bias + 16 * v);
    for (int r = 0; r < R; ++r) acc[r][v] = b;
  }
  const float* row[R];
  for (int r = 0; r < R; ++r) row[r] = a + static_cast<size_t>(std::min(r, rows - 1)) * lda;
  for (int i = 0; i < k; ++i) {
    __m512 w[V];
    for (int v = 0; v < V; ++v) w[v] = _mm512_loadu_ps(wt + static_cast<size_t>(i) * ldw + 16 * v);
    for (int r = 0; r < R; ++r) {
      const __m512 x = _mm512_set1_ps(row[r][i]);
      for (int v = 0; v < V; ++v) acc[r][v] = _mm512_fmadd_ps(x, w[v], acc[r][v]);
    }
  }
  const __m512 zero = _mm512_setzero_ps();
  const __m512 slope = _mm512_set1_ps(kLeakySlope);
#pragma GCC unroll 16
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 4
    for (int v = 0; v < V; ++v) {
      if (r >= rows) continue;  // see TileAvx2
      __m512 y = acc[r][v];
      if (act == Activation::kRelu) {
        y = _mm512_max_ps(y, zero);
      } else if (act == Activation::kLeakyRelu) {
        y = _mm512_max_ps(y, _mm512_mul_ps(y, slope));
      }
      _mm512_storeu_ps(c + static_cast<size_t>(r) * ldc + 16 * v, y);
    }
  }
}

template <int R, int V>
__attribute__((target("avx512f,avx2,fma"))) void PanelAvx512(const float* a, int lda, int n, int k,
                                                             const float* wt, int ldw,
                                                             const float* bias, float* c,
                                                             Activation act) {
  int r = 0;
  for (; r + R <= n; r += R) {
    TileAvx512<R, V>(a + static_cast<size_t>(r) * lda, lda, wt, ldw, bias,
                     c + static_cast<size_t>(r) * ldw, ldw, k, R, act);
  }
  for (; r + 6 <= n; r += 6) {
    TileAvx512<6, V>(a + static_cast<size_t>(r) * lda, lda, wt, ldw, bias,
                     c + static_cast<size_t>(r) * ldw, ldw, k, 6, act);
  }
  a += static_cast<size_t>(r) * lda;
  c += static_cast<size_t>(r) * ldw;
  switch (n - r) {
    case 0: return;
    case 1: return TileAvx512<1, V>(a, lda, wt, ldw, bias, c, ldw, k, 1, act);
    case 2: return TileAvx512<2, V>(a, lda, wt, ldw, bias, c, ldw, k, 2, act);
    case 3: return TileAvx512<3, V>(a, lda, wt, ldw, bias, c, ldw, k, 3, act);
    case 4: return TileAvx512<4, V>(a, lda, wt, ldw, bias, c, ldw, k, 4, act);
    default: return TileAvx512<5, V>(a, lda, wt, ldw, bias, c, ldw, k, 5, act);
  }
}

__attribute__((target("avx512f,avx2,fma"))) void DenseAvx512(const float* a, int lda, int n, int k,
                                                             const float* wt, int ldw,
                                                             const float* bias, float* c,
                                                             Activation act) {
  int col = 0;
  for (; ldw - col >= 16;) {
    if (n == 1 && ldw - col >= 64) {
      PanelAvx512<1, 4>(a, lda, n, k, wt + col, ldw, bias + col, c + col, act);
      col += 64;
    } else if (ldw - col >= 32) {
      PanelAvx512<8, 2>(a, lda, n, k, wt + col, ldw, bias + col, c + col, act);
      col += 32;
    } else {
      PanelAvx512<8, 1>(a, lda, n, k, wt + col, ldw, bias + col, c + col, act);
      col += 16;
    }
  }
  // Widths are padded to 8, not 16: the last 8 columns take the AVX2 tile (same sums).
  if (col < ldw) PanelAvx2<1>(a, lda, n, k, wt + col, ldw, bias + col, c + col, act);
}

// The BF16 kernel: out = act(bias + Σ_p x-pair_p · w-pair_p), each vdpbf16ps adding two products of
// bf16 values to an FP32 accumulator; 16 outputs per register, 2 inputs per step.
uint32_t Bf16(float f) {  // round to nearest even
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return (u + 0x7FFF + ((u >> 16) & 1)) >> 16;
}

template <int R, int V>
__attribute__((target("avx512f,avx512bf16,avx2,fma"))) void TileBf16(
    const uint32_t* x, int ldx, const uint32_t* wt, int ldw, const float* bias, float* c, int ldc,
    int cols, int pairs, int rows, Activation act) {
  __m512 acc[R][V];
  for (int v = 0; v < V; ++v) {
    const __m512 b = _mm512_loadu_ps(bias + 16 * v);
    for (int r = 0; r < R; ++r) acc[r][v] = b;
  }
  const uint32_t* row[R];
  for (int r = 0; r < R; ++r) row[r] = x + static_cast<size_t>(std::min(r, rows - 1)) * ldx;
  for (int p = 0; p < pairs; ++p) {
    __m512bh w[V];
    for (int v = 0; v < V; ++v) {
      w[v] = (__m512bh)_mm512_loadu_si512(wt + static_cast<size_t>(p) * ldw + 16 * v);
    }
    for (int r = 0; r < R; ++r) {
      const __m512bh xr = (__m512bh)_mm512_set1_epi32(static_cast<int>(row[r][p]));
      for (int v = 0; v < V; ++v) acc[r][v] = _mm512_dpbf16_ps(acc[r][v], xr, w[v]);
    }
  }
  const __m512 zero = _mm512_setzero_ps();
  const __m512 slope = _mm512_set1_ps(kLeakySlope);
#pragma GCC unroll 16
  for (int r = 0; r < R; ++r) {
#pragma GCC unroll 4
    for (int v = 0; v < V; ++v) {
      if (r >= rows) continue;  // see TileAvx2
      __m512 y = acc[r][v];
      if (act == Activation::kRelu) {
        y = _mm512_max_ps(y, zero);
      } else if (act == Activation::kLeakyRelu) {
        y = _mm512_max_ps(y, _mm512_mul_ps(y, slope));
      }
      // Rows are padded to 8 floats, the pairs to 16: the last register may hold 8 columns.
      const int left = cols - 16 * v;
      _mm512_mask_storeu_ps(c + static_cast<size_t>(r) * ldc + 16 * v,
                            left >= 16 ? 0xFFFF : 0x00FF, y);
    }
  }
}

template <int R, int V>
__attribute__((target("avx512f,avx512bf16,avx2,fma"))) void PanelBf16(
    const uint32_t* x, int ldx, int n, const uint32_t* wt, int ldw, const float* bias, float* c,
    int ldc, int cols, int pairs, Activation act) {
  int r = 0;
  for (; r + R <= n; r += R) {
    TileBf16<R, V>(x + static_cast<size_t>(r) * ldx, ldx, wt, ldw, bias,
                   c + static_cast<size_t>(r) * ldc, ldc, cols, pairs, R, act);
  }
  if (r < n) {
    TileBf16<4, V>(x + static_cast<size_t>(r) * ldx, ldx, wt, ldw, bias,
                   c + static_cast<size_t>(r) * ldc, ldc, cols, pairs, std::min(4, n - r), act);
    r += 4;
  }
  if (r < n) {
    TileBf16<4, V>(x + static_cast<size_t>(r) * ldx, ldx, wt, ldw, bias,
                   c + static_cast<size_t>(r) * ldc, ldc, cols, pairs, n - r, act);
  }
}

void DenseBf16(const float* a, int lda, int n, int k, const uint32_t* wt, int ld16, int ldc,
               const float* bias, float* c, Activation act, std::vector<uint32_t>& xp) {
  const int pairs = (k + 1) / 2;
  if (xp.size() < static_cast<size_t>(n) * pairs) xp.resize(static_cast<size_t>(n) * pairs);
  for (int r = 0; r < n; ++r) {
    const float* ar = a + static_cast<size_t>(r) * lda;
    for (int p = 0; p < pairs; ++p) {
      const float hi = 2 * p + 1 < k ? ar[2 * p + 1] : 0.0f;
      xp[static_cast<size_t>(r) * pairs + p] = Bf16(ar[2 * p]) | (Bf16(hi) << 16);
    }
  }
  for (int col = 0; col < ldc;) {
    const int left = ldc - col;
    if (n == 1 && ld16 - col >= 64) {
      PanelBf16<1, 4>(xp.data(), pairs, n, wt + col, ld16, bias + col, c + col, ldc, left, pairs,
                      act);
      col += 64;
    } else if (ld16 - col >= 32) {
      PanelBf16<8, 2>(xp.data(), pairs, n, wt + col, ld16, bias + col, c + col, ldc, left, pairs,
                      act);
      col += 32;
    } else {
      PanelBf16<8, 1>(xp.data(), pairs, n, wt + col, ld16, bias + col, c + col, ldc, left, pairs,
                      act);
      col += 16;
    }
  }
}
#pragma GCC diagnostic pop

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

}  // namespace

bool Mlp::Supports(MlpIsa isa) {
  __builtin_cpu_init();
  switch (isa) {
    case MlpIsa::kPortable: return true;
    case MlpIsa::kAvx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case MlpIsa::kAvx512: return Supports(MlpIsa::kAvx2) && __builtin_cpu_supports("avx512f");
    case MlpIsa::kAvx512Bf16:
      return Supports(MlpIsa::kAvx512) && __builtin_cpu_supports("avx512bf16");
  }
  return false;
}

MlpIsa Mlp::BestIsa() {
  const char* bf16 = std::getenv("VTS_MLP_BF16");
  static const MlpIsa best = (bf16 != nullptr && std::string(bf16) == "1" &&
                              Supports(MlpIsa::kAvx512Bf16))
                                 ? MlpIsa::kAvx512Bf16
                             : Supports(MlpIsa::kAvx512) ? MlpIsa::kAvx512
                             : Supports(MlpIsa::kAvx2) ? MlpIsa::kAvx2
                                                       : MlpIsa::kPortable;
  return best;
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
  layer.bias.assign((out + 15) / 16 * 16, 0.0f);  // the BF16 tile reads 16 at a time
  for (int o = 0; o < out; ++o) {
    layer.bias[o] = bias[o];
    for (int i = 0; i < in; ++i) {
      layer.wt[static_cast<size_t>(i) * layer.out_padded + o] = weight[static_cast<size_t>(o) * in + i];
    }
  }
  if (isa_ == MlpIsa::kAvx512Bf16) {
    const int pairs = (in + 1) / 2, ld16 = (out + 15) / 16 * 16;
    layer.wt_pairs.assign(static_cast<size_t>(pairs) * ld16, 0);
    for (int o = 0; o < out; ++o) {
      for (int i = 0; i < in; ++i) {
        layer.wt_pairs[static_cast<size_t>(i / 2) * ld16 + o] |=
            Bf16(weight[static_cast<size_t>(o) * in + i]) << (16 * (i % 2));
      }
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
    if (n > 0 && isa_ == MlpIsa::kAvx512Bf16) {
      DenseBf16(src, src_stride, n, layer.in, layer.wt_pairs.data(), (layer.out + 15) / 16 * 16,
                layer.out_padded, layer.bias.data(), dst, layer.activation, scratch.pairs);
    } else if (n > 0) {
      const auto dense = isa_ == MlpIsa::kAvx512 ? DenseAvx512
                         : isa_ == MlpIsa::kAvx2 ? DenseAvx2
                                                 : DensePortable;
      dense(src, src_stride, n, layer.in, layer.wt.data(), layer.out_padded, layer.bias.data(), dst,
            layer.activation);
    }
    src = dst;
    src_stride = layer.out_padded;
    dst = (dst == scratch.a.data()) ? scratch.b.data() : scratch.a.data();
  }
  return src;
}

}  // namespace vts::models
