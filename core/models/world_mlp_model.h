// File: world_mlp_model.h
// The learned observation model of any world file (Z, P and G of docs/method.md §4, trained by
// core/training/world_trainer.h), evaluated with the torch-free Mlp kernels from a bundle that
// carries its world (world_bundle.h). One architecture serves both sensors: the observation is a
// vector of D values (the range readings, or the pixels·pixels·3 channel values of an image, as
// WorldSensor::Encode gives them), normalized per beam or per colour channel.
//   Z: m = z_obs(o_n), logit = z_joint([m, s_n]); the o branch runs once per observation.
//   P: e = p_obs(o_n), s_n = p_joint([e, ε ~ N(0, I)]), back to metres, clamped to the bounds;
//      a proposal inside a wall is redrawn (a few times), then moved to the nearest wall face
//      that is free: P proposes in free space only.
//   G: o_n = g_dec([s_n, z ~ N(0, I)]) + σ·N(0, I) with a learned per-value σ, then encoded like a
//      real observation (for images, clipped to what a real image's channels normalize to).
// Features (Encode and Generate) = [m, e]: Density needs m, Propose needs e.
// Nothing here knows a particular world: sizes come from the file's sensor (WorldArchitecture::
// ForWorld), normalization from its bounds and from samples of its sensor (the manifest).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/domain/world_sensor.h"
#include "core/domain/world_spec.h"
#include "core/models/bundle.h"
#include "core/models/mlp.h"
#include "core/models/observation_model.h"

namespace vts::models {

inline constexpr char kWorldArchitectureType[] = "world_mlp_v1";

// Layer widths, input first. Hidden layers use ReLU (LeakyReLU 0.2 in G); last layers are linear.
struct WorldArchitecture {
  static constexpr int kWidth = 256;  // the default hidden width

  int obs_dim = 0;  // D: beams, or pixels·pixels·3
  std::vector<int> z_obs, z_joint, p_obs, p_joint;
  std::vector<int> g_enc;  // training only: [s, o] → … → h, then two h→latent heads (μ, log σ²)
  std::vector<int> g_dec;
  int latent_dim = 0;
  int noise_dim = 0;

  // The sizing rule (docs/worlds.md, "Training"): hidden width W (kWidth), Z's feature
  // m = clamp(D rounded up to a power of two, 16, 64), P's embedding e, its noise and G's latent
  // all 64;
  //   z_obs [D, W, W, W, W/2, m]      z_joint [m + 2, W, W, 1]
  //   p_obs [D, W, W, e]              p_joint [e + 64, W, W, W, 2]
  //   g_enc [2 + D, W, W, W, W, 64]   g_dec   [2 + 64, W, W, W, W, D]
  // Floor's networks are this rule at D = 4 (with m = 16).
  static WorldArchitecture ForObservationDim(int obs_dim, int width = kWidth);
  static WorldArchitecture ForWorld(const domain::WorldSpec& world, int width = kWidth);

  int m_dim() const { return z_obs.back(); }
  int e_dim() const { return p_obs.back(); }
  // INVALID_ARGUMENT when the branches do not fit together.
  absl::Status Validate() const;
  nlohmann::json ToJson() const;
  static absl::StatusOr<WorldArchitecture> FromJson(const nlohmann::json& j);
  // Names and [out, in] shapes of the tensors inference needs, in the bundle's naming.
  TensorShapes InferenceTensors() const;
};

// x_normalized = (x − mean) / scale. States: the bounds' centre and half-sizes. Observations: one
// mean and scale per group, value k using group k mod groups, where the groups are the beams of
// a range sensor and the three colour channels of an image (an egocentric crop sees every map
// pixel at every position of the picture, so one channel's statistics serve all its pixels).
struct WorldNormalization {
  Eigen::Vector2f state_mean{0.0f, 0.0f}, state_scale{1.0f, 1.0f};
  std::vector<float> obs_mean, obs_scale;  // ObservationGroups(world) each

  // The state part for `world`, observation means 0 and scales 1.
  static WorldNormalization ForBounds(const domain::WorldSpec& world);
  // The number of observation groups of `world`: its beams, or 3.
  static int ObservationGroups(const domain::WorldSpec& world);

  nlohmann::json ToJson() const;
  static absl::StatusOr<WorldNormalization> FromJson(const nlohmann::json& j, int groups);
};

class WorldMlpModel final : public ObservationModel {
 public:
  // Builds the model from a bundle read by ReadBundle and the world it carries (ReadBundleWorld);
  // INVALID_ARGUMENT naming the first field or tensor that is missing, has the wrong shape or does
  // not fit the world's sensor.
  static absl::StatusOr<std::unique_ptr<WorldMlpModel>> FromBundle(
      const Bundle& bundle, std::shared_ptr<const domain::WorldSpec> world);

  const ObservationModelSpecs& specs() const override { return specs_; }
  absl::StatusOr<Features> Encode(const Observation& o) const override;
  void Density(const Features& features, const StateMatrix& states,
               Eigen::VectorXf& out) const override;
  void Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const override;
  void Generate(StateRow state, Rng& rng, Features& out) const override;

  // G's imagined observation of `state`, normalized (obs_dim values; for images clipped to the
  // normalized 0..255), which Generate encodes.
  void Imagine(StateRow state, Rng& rng, std::vector<float>& o_norm) const;

  const WorldArchitecture& architecture() const { return arch_; }
  const WorldNormalization& normalization() const { return norm_; }
  const domain::WorldSpec& world() const { return *world_; }

  // Proposals redrawn at most this often before a proposal in a wall is moved out of it.
  static constexpr int kRedraws = 4;

 private:
  explicit WorldMlpModel(std::shared_ptr<const domain::WorldSpec> world);
  // Z's and P's observation branches on a normalized observation: [m, e] into `out`.
  void EncodeNormalized(const float* o_norm, Features& out) const;
  // A free point near the proposal (x, y) (inside the bounds): itself, or the nearest free point
  // on a face of a wall holding it, or (when every such face lies in another wall) a uniform free
  // point.
  Eigen::Vector2f MoveOutOfWalls(float x, float y, Rng& rng) const;

  std::shared_ptr<const domain::WorldSpec> world_;
  domain::WorldSensor sensor_;
  ObservationModelSpecs specs_;
  WorldArchitecture arch_;
  WorldNormalization norm_;
  Mlp z_obs_, z_joint_, p_obs_, p_joint_, g_dec_;
  std::vector<float> g_sigma_;     // G's learned output scale, in normalized observation units
  std::vector<float> lo_, hi_;     // images: a real channel's normalized range, per group
};

}  // namespace vts::models
