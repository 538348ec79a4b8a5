// File: lightdark_model.h
// The learned 3D Light-Dark observation model (docs/method.md §4), torch-free: a small conv
// encoder (hand-written im2col + Eigen GEMM, run once per real observation) feeding Z's observation
// branch, and the per-particle MLPs on the Mlp AVX2 kernels. G is a CVAE over the encoder's
// FEATURE vector given (x, y, cos θ, sin θ), so the tree never decodes an image.
// Features = [m (Z's observation branch), f (standardized encoder feature)]: Density needs m,
// Propose needs f. P proposes (x, y) and a heading classifier picks θ (Propose gets no state).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/models/bundle.h"
#include "core/models/mlp.h"
#include "core/models/observation_model.h"

namespace vts::models {

inline constexpr char kLightDarkArchitectureType[] = "lightdark_conv_v1";

// Layer widths, input first; hidden layers ReLU (LeakyReLU 0.2 in G), last layers linear.
// Z and P take the state as [x, y, cos θ, sin θ] (normalized x, y), hence the "+ 4" inputs.
struct LightDarkArchitecture {
  int image_size = 32;
  bool pointwise = true;                 // the spec's leading 1×1 conv 3→3
  std::vector<int> conv_channels{16, 32, 64};
  std::vector<int> conv_strides{2, 2, 2};
  std::vector<int> fc{1024, 128, 64};    // flatten → … → feature f (fc[0] = C·H·W of the last conv)
  std::vector<int> z_obs{64, 128, 64};   // f → m
  std::vector<int> z_joint{68, 128, 128, 1};
  std::vector<int> p_obs{64, 64};        // f → e
  std::vector<int> p_joint{96, 128, 128, 2};  // [e, ε] → (x, y)
  std::vector<int> p_heading{64, 8};     // f → logits over the 8 headings
  std::vector<int> g_enc{68, 128, 128};  // [f, c] → h, then two heads → latent (μ, log σ²)
  std::vector<int> g_dec{20, 128, 128, 64};  // [c, z] → mean of f
  int latent_dim = 16;
  int noise_dim = 32;

  // The spec's reference (GPU) sizes: convs 32, 64, 128, 256 at stride 2 and 512 at stride 1,
  // 2048 → 1024 → 512 → 256, Z 256³, P 256 + ε 256, latent 128.
  static LightDarkArchitecture Reference();
  int feature_dim() const { return fc.back(); }
  int m_dim() const { return z_obs.back(); }
  int final_spatial() const;  // side of the last conv's output
  absl::Status Validate() const;
  nlohmann::json ToJson() const;
  static absl::StatusOr<LightDarkArchitecture> FromJson(const nlohmann::json& j);
};

// Per-channel image normalization (pixel/255 − mean)/std and the state normalization.
struct LightDarkNormalization {
  float pixel_mean[3] = {0.5f, 0.5f, 0.5f}, pixel_std[3] = {0.25f, 0.25f, 0.25f};
  float state_mean[2] = {4.25f, 0.75f}, state_scale[2] = {2.5f, 0.4f};

  nlohmann::json ToJson() const;
  static absl::StatusOr<LightDarkNormalization> FromJson(const nlohmann::json& j);
};

// One conv layer for inference: weight [out, in·k·k] row-major (torch's layout flattened).
struct ConvLayer {
  int in = 0, out = 0, kernel = 3, stride = 1;
  std::vector<float> weight, bias;
};

class LightDarkModel final : public ObservationModel {
 public:
  static absl::StatusOr<std::unique_ptr<LightDarkModel>> FromBundle(const Bundle& bundle);

  const ObservationModelSpecs& specs() const override { return specs_; }
  absl::StatusOr<Features> Encode(const Observation& o) const override;
  void Density(const Features& features, const StateMatrix& states,
               Eigen::VectorXf& out) const override;
  void Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const override;
  void Generate(StateRow state, Rng& rng, Features& out) const override;

  // The standardized encoder feature f of an RGB8 32×32×3 image (no validation).
  void EncodeFeature(const uint8_t* pixels, std::vector<float>& f) const;
  const LightDarkArchitecture& architecture() const { return arch_; }
  const LightDarkNormalization& normalization() const { return norm_; }

 private:
  LightDarkModel() = default;
  void FeaturesFromF(const float* f, Features& out) const;  // [z_obs(f), f]

  ObservationModelSpecs specs_;
  LightDarkArchitecture arch_;
  LightDarkNormalization norm_;
  std::vector<ConvLayer> convs_;
  Mlp fc_, z_obs_, z_joint_, p_obs_, p_joint_, p_heading_, g_dec_;
  std::vector<float> g_sigma_;  // G's learned output scale per feature dimension
};

// Standardizes v[0..n) to zero mean and unit variance (the encoder's last step; ε = 1e-5).
void StandardizeInPlace(float* v, int n);

}  // namespace vts::models
