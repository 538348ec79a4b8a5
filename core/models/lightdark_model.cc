// File: lightdark_model.cc
// LightDarkModel: bundle loading and torch-free inference. The conv encoder is im2col + one Eigen
// GEMM per layer (a 32×32 image costs ~0.1 ms in the slim configuration, once per real observation);
// everything per particle runs on the Mlp AVX2 kernels with thread-local scratch, so the hot calls
// (Density, Propose, Generate) do not allocate once warm.
#include "core/models/lightdark_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "absl/strings/str_cat.h"
#include "core/domain/hallway_renderer.h"
#include "core/models/manifest_fields.h"
#include "core/util/status_macros.h"

namespace vts::models {
namespace {

using Json = nlohmann::json;
using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Scratch {
  MlpScratch mlp;
  std::vector<float> input, a, b, cols, f;
};
Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

const Tensor* Find(const TensorMap& t, const std::string& name, const std::vector<int64_t>& shape,
                   absl::Status& status) {
  auto it = t.find(name);
  if (it == t.end() || it->second.shape != shape) {
    std::string dims;
    for (int64_t d : shape) absl::StrAppend(&dims, dims.empty() ? "" : "x", d);
    status = absl::InvalidArgumentError(
        absl::StrCat("bundle lacks tensor ", name, " of shape ", dims));
    return nullptr;
  }
  return &it->second;
}

// out[o, p] = Σ W[o, (c·k + ky)·k + kx] · in[c, y·s + ky − pad, x·s + kx − pad] + b[o], CHW.
void Conv(const ConvLayer& l, const float* in, int side, bool relu, std::vector<float>& cols,
          std::vector<float>& out, int& out_side) {
  const int k = l.kernel, pad = k / 2;
  out_side = (side + 2 * pad - k) / l.stride + 1;
  const int pixels = out_side * out_side, rows = l.in * k * k;
  cols.assign(static_cast<size_t>(rows) * pixels, 0.0f);
  for (int c = 0; c < l.in; ++c) {
    for (int ky = 0; ky < k; ++ky) {
      for (int kx = 0; kx < k; ++kx) {
        float* row = cols.data() + static_cast<size_t>((c * k + ky) * k + kx) * pixels;
        for (int y = 0; y < out_side; ++y) {
          const int iy = y * l.stride + ky - pad;
          if (iy < 0 || iy >= side) continue;
          for (int x = 0; x < out_side; ++x) {
            const int ix = x * l.stride + kx - pad;
            if (ix >= 0 && ix < side) row[y * out_side + x] = in[(c * side + iy) * side + ix];
          }
        }
      }
    }
  }
  out.resize(static_cast<size_t>(l.out) * pixels);
  Eigen::Map<RowMatrix> o(out.data(), l.out, pixels);
  o.noalias() = Eigen::Map<const RowMatrix>(l.weight.data(), l.out, rows) *
                Eigen::Map<const RowMatrix>(cols.data(), rows, pixels);
  o.colwise() += Eigen::Map<const Eigen::VectorXf>(l.bias.data(), l.out);
  if (relu) o = o.cwiseMax(0.0f);
}

}  // namespace

void StandardizeInPlace(float* v, int n) {
  double mean = 0, var = 0;
  for (int i = 0; i < n; ++i) mean += v[i];
  mean /= n;
  for (int i = 0; i < n; ++i) var += (v[i] - mean) * (v[i] - mean);
  const float inv = static_cast<float>(1.0 / std::sqrt(var / n + 1e-5));
  for (int i = 0; i < n; ++i) v[i] = static_cast<float>(v[i] - mean) * inv;
}

absl::StatusOr<std::unique_ptr<LightDarkModel>> LightDarkModel::FromBundle(const Bundle& bundle) {
  VTS_ASSIGN_OR_RETURN(const ManifestObject m, ManifestObject::Of(bundle.manifest, ""));
  VTS_ASSIGN_OR_RETURN(const std::string domain, m.String("domain"));
  if (domain != "lightdark") {
    return absl::InvalidArgumentError(
        absl::StrCat("bundle ", bundle.path, " is for domain '", domain, "', not 'lightdark'"));
  }
  VTS_ASSIGN_OR_RETURN(const ManifestObject architecture, m.Object("architecture"));
  VTS_ASSIGN_OR_RETURN(const ManifestObject normalization, m.Object("normalization"));
  VTS_ASSIGN_OR_RETURN(const std::string name, m.OptionalString("name", bundle.path));
  auto arch = LightDarkArchitecture::FromJson(architecture.json());
  if (!arch.ok()) return arch.status();
  auto norm = LightDarkNormalization::FromJson(normalization.json());
  if (!norm.ok()) return norm.status();
  std::unique_ptr<LightDarkModel> model(new LightDarkModel());
  model->arch_ = *arch;
  model->norm_ = *norm;
  const TensorMap& t = bundle.tensors;
  absl::Status s;
  const auto add_conv = [&](const std::string& name, int in, int out, int k, int stride) {
    const Tensor* w = Find(t, name + ".weight", {out, in, k, k}, s);
    const Tensor* b = w ? Find(t, name + ".bias", {out}, s) : nullptr;
    if (!b) return false;
    model->convs_.push_back({in, out, k, stride, w->data, b->data});
    return true;
  };
  if (arch->pointwise && !add_conv("conv_pw", 3, 3, 1, 1)) return s;
  int in = 3;
  for (size_t i = 0; i < arch->conv_channels.size(); ++i) {
    if (!add_conv(absl::StrCat("conv.", i), in, arch->conv_channels[i], 3, arch->conv_strides[i])) {
      return s;
    }
    in = arch->conv_channels[i];
  }
  for (absl::Status st :
       {BuildMlp(t, "fc", arch->fc, Activation::kRelu, model->fc_),
        BuildMlp(t, "z_obs", arch->z_obs, Activation::kRelu, model->z_obs_),
        BuildMlp(t, "z_joint", arch->z_joint, Activation::kRelu, model->z_joint_),
        BuildMlp(t, "p_obs", arch->p_obs, Activation::kRelu, model->p_obs_),
        BuildMlp(t, "p_joint", arch->p_joint, Activation::kRelu, model->p_joint_),
        BuildMlp(t, "p_heading", arch->p_heading, Activation::kRelu, model->p_heading_),
        BuildMlp(t, "g_dec", arch->g_dec, Activation::kLeakyRelu, model->g_dec_)}) {
    if (!st.ok()) return st;
  }
  const int f = arch->feature_dim();
  const Tensor* sigma = Find(t, "g_log_sigma", {f}, s);
  if (!sigma) return s;
  model->g_sigma_.resize(f);
  for (int k = 0; k < f; ++k) model->g_sigma_[k] = std::exp(sigma->data[k]);
  model->specs_ = {name, "lightdark", 3, arch->m_dim() + f, true};
  return model;
}

void LightDarkModel::EncodeFeature(const uint8_t* pixels, std::vector<float>& f) const {
  Scratch& s = ThreadScratch();
  const int side = arch_.image_size, plane = side * side;
  s.a.resize(3 * plane);
  for (int p = 0; p < plane; ++p) {  // HWC uint8 → normalized CHW float
    for (int c = 0; c < 3; ++c) {
      s.a[c * plane + p] = (pixels[p * 3 + c] / 255.0f - norm_.pixel_mean[c]) / norm_.pixel_std[c];
    }
  }
  int cur = side;
  for (size_t i = 0; i < convs_.size(); ++i) {
    // The 1×1 conv is a learned colour mix, kept linear; the 3×3 convs are ReLU.
    const bool relu = !(arch_.pointwise && i == 0);
    int next = 0;
    Conv(convs_[i], s.a.data(), cur, relu, s.cols, s.b, next);
    std::swap(s.a, s.b);
    cur = next;
  }
  const float* y = fc_.Forward(s.a.data(), fc_.input_dim(), 1, s.mlp);
  f.assign(y, y + fc_.output_dim());
  StandardizeInPlace(f.data(), fc_.output_dim());
}

void LightDarkModel::FeaturesFromF(const float* f, Features& out) const {
  Scratch& s = ThreadScratch();
  const int fd = arch_.feature_dim(), md = arch_.m_dim();
  const float* m = z_obs_.Forward(f, fd, 1, s.mlp);
  out.resize(md + fd);
  for (int k = 0; k < md; ++k) out[k] = m[k];
  for (int k = 0; k < fd; ++k) out[md + k] = f[k];
}

absl::StatusOr<Features> LightDarkModel::Encode(const Observation& o) const {
  const int side = arch_.image_size;
  if (!o.is_image() || o.height != side || o.width != side || o.channels != 3 ||
      o.pixels.size() != static_cast<size_t>(side * side * 3)) {
    return absl::InvalidArgumentError(absl::StrCat("lightdark model expects a ", side, "x", side,
                                                   "x3 RGB8 image observation"));
  }
  std::vector<float> f;
  EncodeFeature(o.pixels.data(), f);
  Features out;
  FeaturesFromF(f.data(), out);
  return out;
}

void LightDarkModel::Density(const Features& features, const StateMatrix& states,
                             Eigen::VectorXf& out) const {
  const int n = static_cast<int>(states.rows());
  const int md = arch_.m_dim(), width = md + 4;
  out.resize(n);
  if (n == 0) return;
  Scratch& s = ThreadScratch();
  if (s.input.size() < static_cast<size_t>(n) * width) s.input.resize(static_cast<size_t>(n) * width);
  for (int i = 0; i < n; ++i) {
    float* row = s.input.data() + static_cast<size_t>(i) * width;
    for (int k = 0; k < md; ++k) row[k] = features[k];
    row[md] = (states(i, 0) - norm_.state_mean[0]) / norm_.state_scale[0];
    row[md + 1] = (states(i, 1) - norm_.state_mean[1]) / norm_.state_scale[1];
    row[md + 2] = std::cos(states(i, 2));
    row[md + 3] = std::sin(states(i, 2));
  }
  const float* logits = z_joint_.Forward(s.input.data(), width, n, s.mlp);
  const int stride = z_joint_.output_stride();
  for (int i = 0; i < n; ++i) out[i] = logits[static_cast<size_t>(i) * stride];
}

void LightDarkModel::Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const {
  out.resize(n, 3);
  if (n == 0) return;
  Scratch& s = ThreadScratch();
  const float* f = features.data() + arch_.m_dim();
  const float* logits = p_heading_.Forward(f, arch_.feature_dim(), 1, s.mlp);
  const int heading = static_cast<int>(std::max_element(logits, logits + 8) - logits);
  const float theta = heading * static_cast<float>(M_PI / 4.0);
  const int e_dim = p_obs_.output_dim(), width = e_dim + arch_.noise_dim;
  const float* e = p_obs_.Forward(f, arch_.feature_dim(), 1, s.mlp);
  const float* y = p_joint_.Forward(
      FillEmbeddingWithNoise(e, e_dim, arch_.noise_dim, n, rng, s.input), width, n, s.mlp);
  const int stride = p_joint_.output_stride();
  using domain::Hallway;
  for (int i = 0; i < n; ++i) {
    const float* r = y + static_cast<size_t>(i) * stride;
    const float x = std::clamp(r[0] * norm_.state_scale[0] + norm_.state_mean[0], 0.0f,
                               Hallway::kLength);
    float yy = std::clamp(r[1] * norm_.state_scale[1] + norm_.state_mean[1], 0.0f, Hallway::kWidth);
    if (!Hallway::IsFree(x, yy)) yy = Hallway::kBand;  // into the corridor, not the wall band
    out(i, 0) = x;
    out(i, 1) = yy;
    out(i, 2) = theta;
  }
}

void LightDarkModel::Generate(StateRow state, Rng& rng, Features& out) const {
  Scratch& s = ThreadScratch();
  const int width = 4 + arch_.latent_dim, fd = arch_.feature_dim();
  if (s.input.size() < static_cast<size_t>(width)) s.input.resize(width);
  s.input[0] = (state[0] - norm_.state_mean[0]) / norm_.state_scale[0];
  s.input[1] = (state[1] - norm_.state_mean[1]) / norm_.state_scale[1];
  s.input[2] = std::cos(state[2]);
  s.input[3] = std::sin(state[2]);
  for (int k = 0; k < arch_.latent_dim; ++k) s.input[4 + k] = static_cast<float>(rng.Normal());
  const float* mean = g_dec_.Forward(s.input.data(), width, 1, s.mlp);
  s.f.resize(fd);
  for (int k = 0; k < fd; ++k) s.f[k] = mean[k] + g_sigma_[k] * static_cast<float>(rng.Normal());
  StandardizeInPlace(s.f.data(), fd);
  FeaturesFromF(s.f.data(), out);
}

}  // namespace vts::models
