// The MLP kernels against this core's peak and against oneDNN and libxsmm, on the layer shapes of a
// planning decision (docs/learned-models.md, "Performance", has the figures and the commands):
//   Peak*      tight loops of independent FMAs (AVX2, AVX-512) and BF16 dot products: the ceiling.
//   Net/*      one network's forward pass at the batch size the planner calls it with, by backend:
//              ours (Mlp on each ISA), oneDNN matmul (bias and activation fused, primitives made
//              once per layer and batch), libxsmm JIT kernels (bias pre-filled, activation after).
// GFLOP/s counters are 2·MACs over CPU time. oneDNN and libxsmm pick their ISA from the CPU; run
// again with ONEDNN_MAX_CPU_ISA=AVX2 LIBXSMM_TARGET=hsw for their AVX2 code.
#include <benchmark/benchmark.h>
#include <immintrin.h>
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/models/mlp.h"
#include "dnnl.hpp"
#include "libxsmm.h"

namespace vts::models {
namespace {

// ---- Peaks ------------------------------------------------------------------------------------
// Independent accumulator chains, more than FMA latency × FMA pipes on any current core: 16 zmm,
// 12 ymm (AVX2 has 16 registers, two hold the operands).
constexpr int kChains = 16, kChainsAvx2 = 12;

__attribute__((target("avx2,fma"), noinline)) float PeakAvx2(int64_t iters) {
  __m256 acc[kChainsAvx2];
  for (int j = 0; j < kChainsAvx2; ++j) acc[j] = _mm256_set1_ps(0.001f * j);
  const __m256 m = _mm256_set1_ps(0.999999f), b = _mm256_set1_ps(1e-7f);
  for (int64_t i = 0; i < iters; ++i) {
    for (int j = 0; j < kChainsAvx2; ++j) acc[j] = _mm256_fmadd_ps(acc[j], m, b);
  }
  __m256 s = acc[0];
  for (int j = 1; j < kChainsAvx2; ++j) s = _mm256_add_ps(s, acc[j]);
  return _mm256_cvtss_f32(s);
}

__attribute__((target("avx512f"))) float Sum(const __m512 (&acc)[kChains]) {
  __m512 s = acc[0];
  for (int j = 1; j < kChains; ++j) s = _mm512_add_ps(s, acc[j]);
  float lanes[16];
  _mm512_storeu_ps(lanes, s);
  return lanes[0];
}

__attribute__((target("avx512f"), noinline)) float PeakAvx512(int64_t iters) {
  __m512 acc[kChains];
  for (int j = 0; j < kChains; ++j) acc[j] = _mm512_set1_ps(0.001f * j);
  const __m512 m = _mm512_set1_ps(0.999999f), b = _mm512_set1_ps(1e-7f);
  for (int64_t i = 0; i < iters; ++i) {
    for (int j = 0; j < kChains; ++j) acc[j] = _mm512_fmadd_ps(acc[j], m, b);
  }
  return Sum(acc);
}

// vdpbf16ps: 16 lanes × 2 bf16 products, each added: 64 FLOP per instruction.
__attribute__((target("avx512f,avx512bf16"), noinline)) float PeakBf16(int64_t iters) {
  __m512 acc[kChains];
  for (int j = 0; j < kChains; ++j) acc[j] = _mm512_set1_ps(0.001f * j);
  const __m512bh x = _mm512_cvtne2ps_pbh(_mm512_set1_ps(0.5f), _mm512_set1_ps(0.25f));
  const __m512bh y = _mm512_cvtne2ps_pbh(_mm512_set1_ps(1e-7f), _mm512_set1_ps(1e-7f));
  for (int64_t i = 0; i < iters; ++i) {
    for (int j = 0; j < kChains; ++j) acc[j] = _mm512_dpbf16_ps(acc[j], x, y);
  }
  return Sum(acc);
}

bool HasBf16() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512bf16");
}

void BM_Peak(benchmark::State& state, float (*loop)(int64_t), double flop_per_iter,
             bool supported) {
  if (!supported) return state.SkipWithError("ISA not supported here");
  constexpr int64_t kIters = 1 << 20;
  for (auto _ : state) benchmark::DoNotOptimize(loop(kIters));
  state.counters["GFLOPS"] = benchmark::Counter(flop_per_iter * kIters * 1e-9,
                                                benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_Peak, Avx2Fma, PeakAvx2, kChainsAvx2 * 8 * 2, Mlp::Supports(MlpIsa::kAvx2));
BENCHMARK_CAPTURE(BM_Peak, Avx512Fma, PeakAvx512, kChains * 16 * 2, Mlp::Supports(MlpIsa::kAvx512));
BENCHMARK_CAPTURE(BM_Peak, Avx512Bf16Dot, PeakBf16, kChains * 16 * 4, HasBf16());

// A chain of dependent integer adds runs at one per cycle: items/s is the core clock while the
// benchmark ran (the VM reports a nominal 2.1 GHz).
void BM_ClockGHz(benchmark::State& state) {
  constexpr int64_t kAdds = 1 << 24;
  for (auto _ : state) {
    int64_t x = 0;
    for (int64_t i = 0; i < kAdds / 8; ++i) {
      asm volatile(
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
          : "+r"(x));
    }
    benchmark::DoNotOptimize(x);
  }
  state.counters["GHz"] =
      benchmark::Counter(kAdds * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ClockGHz);

// ---- Networks at the planner's shapes ---------------------------------------------------------
struct Net {
  std::vector<int> dims;
  Activation hidden;
  int n;  // rows per call
};

// floor/v1 and lightdark/v3 (models/*/manifest.json) as the planner calls them: Density over the
// distinct particles of a node (100 at the root, fewer after resampling), Generate and the
// imagined observation's Encode one row at a time, Propose over 100 particles in the filter.
const Net kFloorDensity{{18, 256, 256, 1}, Activation::kRelu, 100};
const Net kFloorDensity25{{18, 256, 256, 1}, Activation::kRelu, 25};
const Net kFloorGenerate{{66, 256, 256, 256, 256, 4}, Activation::kLeakyRelu, 1};
const Net kFloorEncode{{4, 256, 256, 256, 128, 16}, Activation::kRelu, 1};
const Net kFloorPropose{{128, 256, 256, 256, 2}, Activation::kRelu, 100};
const Net kLightDarkDensity{{68, 128, 128, 1}, Activation::kRelu, 100};
const Net kLightDarkGenerate{{20, 128, 128, 64}, Activation::kLeakyRelu, 1};

double Flops(const Net& net) {
  double macs = 0;
  for (size_t i = 0; i + 1 < net.dims.size(); ++i)
    macs += double{1.0} * net.dims[i] * net.dims[i + 1];
  return 2 * macs * net.n;
}

std::vector<float> Values(size_t count, float scale, int seed) {
  std::vector<float> v(count);
  for (size_t i = 0; i < count; ++i) v[i] = scale * std::sin(0.7f * i + seed);
  return v;
}

struct Layer {
  int in, out;
  std::vector<float> w, b;  // torch layout [out, in]
  Activation act;
};

std::vector<Layer> Layers(const Net& net) {
  std::vector<Layer> layers;
  for (size_t i = 0; i + 1 < net.dims.size(); ++i) {
    const int in = net.dims[i], out = net.dims[i + 1];
    const float scale = 1.0f / std::sqrt(static_cast<float>(in));
    layers.push_back({in, out, Values(static_cast<size_t>(in) * out, scale, i),
                      Values(out, 0.1f, 7 * i),
                      i + 2 == net.dims.size() ? Activation::kNone : net.hidden});
  }
  return layers;
}

void Finish(benchmark::State& state, const Net& net) {
  state.counters["GFLOPS"] =
      benchmark::Counter(Flops(net) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Ours(benchmark::State& state, const Net& net, MlpIsa isa) {
  if (!Mlp::Supports(isa)) return state.SkipWithError("ISA not supported here");
  Mlp mlp(isa);
  for (const Layer& l : Layers(net)) (void)mlp.AddLayer(l.w, l.b, l.in, l.out, l.act);
  const std::vector<float> x = Values(static_cast<size_t>(net.n) * net.dims[0], 1.0f, 3);
  MlpScratch scratch;
  for (auto _ : state) benchmark::DoNotOptimize(mlp.Forward(x.data(), net.dims[0], net.n, scratch));
  Finish(state, net);
}

// oneDNN matmul, one primitive per layer for this batch size; bias and activation are fused.
void BM_OneDnn(benchmark::State& state, const Net& net) {
  using dt = dnnl::memory::data_type;
  using tag = dnnl::memory::format_tag;
  omp_set_num_threads(1);
  dnnl::engine engine(dnnl::engine::kind::cpu, 0);
  dnnl::stream stream(engine);
  struct Step {
    dnnl::matmul prim;
    dnnl::memory src, wei, bias, dst;
  };
  std::vector<Step> steps;
  dnnl::memory src(dnnl::memory::desc({net.n, net.dims[0]}, dt::f32, tag::ab), engine);
  const std::vector<float> x = Values(static_cast<size_t>(net.n) * net.dims[0], 1.0f, 3);
  std::copy(x.begin(), x.end(), static_cast<float*>(src.get_data_handle()));
  for (const Layer& l : Layers(net)) {
    const dnnl::memory::desc sd({net.n, l.in}, dt::f32, tag::ab),
        wd({l.in, l.out}, dt::f32, tag::ba), bd({1, l.out}, dt::f32, tag::ab),
        dd({net.n, l.out}, dt::f32, tag::ab);
    dnnl::post_ops ops;
    if (l.act != Activation::kNone) {
      ops.append_eltwise(1.0f, dnnl::algorithm::eltwise_relu,
                         l.act == Activation::kLeakyRelu ? 0.2f : 0.0f, 0.0f);
    }
    dnnl::primitive_attr attr;
    attr.set_post_ops(ops);
    dnnl::matmul::primitive_desc pd(dnnl::matmul::desc(sd, wd, bd, dd), attr, engine);
    // Weights [in, out] with tag ba are torch's [out, in] rows as they are.
    dnnl::memory wei(wd, engine), bias(bd, engine), dst(dd, engine);
    std::copy(l.w.begin(), l.w.end(), static_cast<float*>(wei.get_data_handle()));
    std::copy(l.b.begin(), l.b.end(), static_cast<float*>(bias.get_data_handle()));
    steps.push_back({dnnl::matmul(pd), src, wei, bias, dst});
    src = dst;
  }
  for (auto _ : state) {
    for (Step& s : steps) {
      s.prim.execute(stream, {{DNNL_ARG_SRC, s.src},
                              {DNNL_ARG_WEIGHTS, s.wei},
                              {DNNL_ARG_BIAS, s.bias},
                              {DNNL_ARG_DST, s.dst}});
    }
    stream.wait();
    benchmark::DoNotOptimize(steps.back().dst.get_data_handle());
  }
  Finish(state, net);
}

// libxsmm: column-major C[out, n] = Wt[out, in] · X[in, n] is our row-major X·Wt; the kernel adds
// into C (beta 1), which holds the bias, and the activation is a pass over C afterwards.
void BM_Libxsmm(benchmark::State& state, const Net& net) {
  libxsmm_init();
  struct Step {
    libxsmm_smmfunction kernel;
    int in, out;
    std::vector<float> wt, b, c;
    Activation act;
  };
  std::vector<Step> steps;
  for (const Layer& l : Layers(net)) {
    Step s{nullptr, l.in,
           l.out,   std::vector<float>(static_cast<size_t>(l.in) * l.out),
           l.b,     std::vector<float>(static_cast<size_t>(net.n) * l.out),
           l.act};
    for (int o = 0; o < l.out; ++o) {
      for (int i = 0; i < l.in; ++i) s.wt[static_cast<size_t>(i) * l.out + o] = l.w[o * l.in + i];
    }
    const float alpha = 1.0f, beta = 1.0f;
    const int prefetch = LIBXSMM_PREFETCH_NONE;
    s.kernel = libxsmm_smmdispatch(l.out, net.n, l.in, &l.out, &l.in, &l.out, &alpha, &beta,
                                   nullptr, &prefetch);
    if (s.kernel == nullptr) return state.SkipWithError("libxsmm_smmdispatch returned no kernel");
    steps.push_back(std::move(s));
  }
  const std::vector<float> x = Values(static_cast<size_t>(net.n) * net.dims[0], 1.0f, 3);
  for (auto _ : state) {
    const float* src = x.data();
    for (Step& s : steps) {
      for (int r = 0; r < net.n; ++r) std::copy(s.b.begin(), s.b.end(), s.c.begin() + r * s.out);
      s.kernel(s.wt.data(), src, s.c.data());
      if (s.act == Activation::kRelu) {
        for (float& v : s.c) v = std::max(v, 0.0f);
      } else if (s.act == Activation::kLeakyRelu) {
        for (float& v : s.c) v = std::max(v, 0.2f * v);
      }
      src = s.c.data();
    }
    benchmark::DoNotOptimize(steps.back().c.data());
  }
  Finish(state, net);
}

#define VTS_NET_BENCHMARKS(name, net)                                         \
  BENCHMARK_CAPTURE(BM_Ours, name##_Avx2, net, MlpIsa::kAvx2);                \
  BENCHMARK_CAPTURE(BM_Ours, name##_Avx512, net, MlpIsa::kAvx512);            \
  BENCHMARK_CAPTURE(BM_Ours, name##_Avx512Bf16, net, MlpIsa::kAvx512Bf16);    \
  BENCHMARK_CAPTURE(BM_OneDnn, name, net);                                    \
  BENCHMARK_CAPTURE(BM_Libxsmm, name, net)

VTS_NET_BENCHMARKS(FloorDensity100, kFloorDensity);
VTS_NET_BENCHMARKS(FloorDensity25, kFloorDensity25);
VTS_NET_BENCHMARKS(FloorGenerate1, kFloorGenerate);
VTS_NET_BENCHMARKS(FloorEncode1, kFloorEncode);
VTS_NET_BENCHMARKS(FloorPropose100, kFloorPropose);
VTS_NET_BENCHMARKS(LightDarkDensity100, kLightDarkDensity);
VTS_NET_BENCHMARKS(LightDarkGenerate1, kLightDarkGenerate);

}  // namespace
}  // namespace vts::models
