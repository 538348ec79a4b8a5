// File: mlp.h
// Mlp: torch-free inference for the small fully connected networks of the learned observation
// models. Weights are exported from training in torch's [out, in] layout and stored transposed and
// zero-padded to a multiple of 8 outputs, so that an AVX-512 or AVX2/FMA kernel (the best this CPU
// has, picked at run time; a portable loop otherwise) can compute a whole batch of rows with bias
// and activation fused. Activations are row-major (one sample per row), like StateMatrix. An Mlp is
// immutable after construction and thread safe; each call brings its own MlpScratch, so
// steady-state calls do not allocate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/util/rng.h"

namespace vts::models {

enum class Activation { kNone, kRelu, kLeakyRelu };  // LeakyReLU slope 0.2 (the CVAE's)

// The kernels Forward can run. Both SIMD kernels sum every output in the same order with FMAs
// (bias, then inputs 0..in-1), so kAvx512 and kAvx2 agree to the bit and a plan does not depend on
// which one the machine has; kPortable (no FMA) rounds differently.
// kAvx512Bf16 rounds weights and layer inputs to bf16 and sums pairs (vdpbf16ps) in FP32: faster,
// not bit-equal, never picked by BestIsa (VTS_MLP_BF16=1 in the environment turns it on where the
// CPU has AVX512_BF16, an experiment: docs/learned-models.md).
enum class MlpIsa { kPortable, kAvx2, kAvx512, kAvx512Bf16 };

// Ping-pong activation buffers of one forward pass; grows once, then reused.
struct MlpScratch {
  std::vector<float> a, b;
  std::vector<uint32_t> pairs;  // kAvx512Bf16: the layer input as bf16 pairs
};

// The proposers' input batch: `n` rows of [e (e_dim values), ε ~ N(0, I_noise_dim)], written to
// `buffer` (grown as needed), noise drawn row by row from `rng`. Returns the first row.
float* FillEmbeddingWithNoise(const float* e, int e_dim, int noise_dim, int n, Rng& rng,
                              std::vector<float>& buffer);

class Mlp {
 public:
  // Runs on `isa`, which must be supported by this CPU (BestIsa() is; benchmarks and tests pick
  // others).
  explicit Mlp(MlpIsa isa = BestIsa()) : isa_(isa) {}

  // The fastest kernel this CPU runs: kAvx512 with AVX-512F, kAvx2 with AVX2 and FMA.
  static MlpIsa BestIsa();
  static bool Supports(MlpIsa isa);

  // Appends a layer. `weight` is [out, in] row-major (torch's nn.Linear layout), `bias` [out].
  // INVALID_ARGUMENT when `in` does not match the previous layer's output or sizes disagree.
  absl::Status AddLayer(const std::vector<float>& weight, const std::vector<float>& bias, int in,
                        int out, Activation activation);

  int input_dim() const { return layers_.empty() ? 0 : layers_.front().in; }
  int output_dim() const { return layers_.empty() ? 0 : layers_.back().out; }
  // Row stride of the output returned by Forward (output_dim rounded up to a multiple of 8).
  int output_stride() const { return layers_.empty() ? 0 : layers_.back().out_padded; }
  int num_layers() const { return static_cast<int>(layers_.size()); }

  // Runs `n` rows of `input` (row i at input + i·input_stride, input_dim values) through the net.
  // Returns the first output row inside `scratch` (stride output_stride()); valid until the next
  // call with the same scratch.
  const float* Forward(const float* input, int input_stride, int n, MlpScratch& scratch) const;
  MlpIsa isa() const { return isa_; }

 private:
  struct Layer {
    int in = 0, out = 0, out_padded = 0;
    std::vector<float> wt;    // [in, out_padded] row-major: wt[i·out_padded + o] = W[o, i]
    std::vector<float> bias;  // [out_padded], zero beyond `out`
    // kAvx512Bf16: [ceil(in/2), out rounded up to 16] pairs (W[o, 2p], W[o, 2p+1]) as bf16.
    std::vector<uint32_t> wt_pairs;
    Activation activation = Activation::kNone;
  };
  MlpIsa isa_;
  std::vector<Layer> layers_;
  int max_width_ = 0;
};

}  // namespace vts::models
