// File: mlp_floor_model.h
// The learned Floor Positioning observation model (Z, P and G of docs/method.md §4) evaluated
// with the torch-free Mlp kernels from a model bundle. FloorArchitecture and FloorNormalization are
// the manifest's description of the networks; the trainer (core/training) builds its torch modules
// from the same struct, so training and inference cannot disagree on layer sizes or tensor names.
// Features = [m (Z's observation branch), o normalized (4)]: Density needs m, Propose needs o.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/models/bundle.h"
#include "core/models/mlp.h"
#include "core/models/observation_model.h"

namespace vts::models {

inline constexpr char kFloorArchitectureType[] = "floor_mlp_v1";

// Layer widths, input first. Hidden layers use ReLU (LeakyReLU 0.2 in G); last layers are linear.
struct FloorArchitecture {
  std::vector<int> z_obs{4, 256, 256, 256, 128, 16};
  std::vector<int> z_joint{18, 256, 256, 1};
  std::vector<int> p_obs{4, 256, 256, 64};
  std::vector<int> p_joint{128, 256, 256, 256, 2};
  std::vector<int> g_enc{6, 256, 256, 256, 256, 64};  // then two 64→latent heads (μ, log σ²)
  std::vector<int> g_dec{66, 256, 256, 256, 256, 4};
  int latent_dim = 64;
  int noise_dim = 64;
  // Outside the wall bands the sensor reads the same on both floors, but a learned Z and P need
  // not: v1's Z prefers the upper floor there by about one logit per observation, which the
  // density-ratio filter accumulates into a confident wrong floor, and its P puts every proposal
  // on one floor (docs/learned-models.md, "Trap entries"). With fold_floors (manifest key, default
  // false) Z and G see such a state on the lower floor, and P's proposals there alternate floors.
  // An inference-time setting: vts-train writes false, and floor/v2 is floor/v1's weights with it
  // set (the lower floor's half of v1's Z then scores both floors).
  bool fold_floors = false;

  // Every hidden width replaced by `width` (small nets for tests and speed experiments).
  static FloorArchitecture WithHiddenWidth(int width);
  // INVALID_ARGUMENT when the branches do not fit together (e.g. z_joint[0] ≠ m + 2).
  absl::Status Validate() const;
  nlohmann::json ToJson() const;
  static absl::StatusOr<FloorArchitecture> FromJson(const nlohmann::json& j);
  // Names and [out, in] shapes of the tensors inference needs, in the bundle's naming.
  TensorShapes InferenceTensors() const;
};

// The y that Z and G see under fold_floors: a state where the floors look alike
// (FloorPositioning::FloorsLookAlike) moved from the upper floor to the lower; else y.
float FoldedFloorY(float x, float y);

// x_normalized = (x − mean) / scale, for states and observations.
struct FloorNormalization {
  Eigen::Vector2f state_mean{1.0f, 0.5f}, state_scale{0.5f, 0.25f};
  Eigen::Vector4f obs_mean{0.9f, 0.2f, 0.9f, 0.2f}, obs_scale{0.5f, 0.15f, 0.5f, 0.15f};

  nlohmann::json ToJson() const;
  static absl::StatusOr<FloorNormalization> FromJson(const nlohmann::json& j);
};

class MlpFloorModel final : public ObservationModel {
 public:
  // Builds the model from a bundle read by ReadBundle; INVALID_ARGUMENT naming the first field or
  // tensor that is missing or has the wrong shape.
  static absl::StatusOr<std::unique_ptr<MlpFloorModel>> FromBundle(const Bundle& bundle);

  const ObservationModelSpecs& specs() const override { return specs_; }
  absl::StatusOr<Features> Encode(const Observation& o) const override;
  void Density(const Features& features, const StateMatrix& states,
               Eigen::VectorXf& out) const override;
  void Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const override;
  void Generate(StateRow state, Rng& rng, Features& out) const override;

  const FloorArchitecture& architecture() const { return arch_; }
  const FloorNormalization& normalization() const { return norm_; }

 private:
  MlpFloorModel() = default;
  // Z's observation branch on a normalized observation; writes [m, o_norm] into `out`.
  void EncodeNormalized(const float* o_norm, Features& out) const;

  ObservationModelSpecs specs_;
  FloorArchitecture arch_;
  FloorNormalization norm_;
  Mlp z_obs_, z_joint_, p_obs_, p_joint_, g_dec_;
  Eigen::Vector4f g_sigma_;  // G's learned output scale, in normalized observation units
};

}  // namespace vts::models
