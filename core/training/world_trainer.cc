// File: world_trainer.cc
// The world task: mlp_zpg.h's step on batches from the world's simulator (world_data.h).
#include "core/training/world_trainer.h"

#include <memory>

#include "absl/strings/str_cat.h"
#include "core/models/world_bundle.h"
#include "core/training/mlp_zpg.h"
#include "core/training/world_data.h"
#include "core/util/status_macros.h"

namespace vts::training {
namespace {

using Json = nlohmann::json;

absl::Status ValidateOptions(const WorldTrainOptions& o) {
  if (o.world == nullptr) return absl::InvalidArgumentError("no world to train on");
  if (o.zp_steps < 0 || o.g_steps < 0 || o.zp_steps + o.g_steps == 0) {
    return absl::InvalidArgumentError("step counts must be ≥ 0 and not both 0");
  }
  if (o.batch < 2 || o.particles < 1 || o.g_states < 1 || o.g_obs_per_state < 1 ||
      o.normalization_samples < 1) {
    return absl::InvalidArgumentError(
        "batch ≥ 2, particles ≥ 1, G batch sizes ≥ 1 and normalization samples ≥ 1 required");
  }
  if (!(o.zp_lr > 0) || !(o.g_lr > 0) || !(o.g_beta >= 0)) {
    return absl::InvalidArgumentError("learning rates must be positive and g_beta ≥ 0");
  }
  if (!(o.p_energy >= 0) || !(o.lr_final > 0 && o.lr_final <= 1)) {
    return absl::InvalidArgumentError("p_energy must be ≥ 0 and lr_final in (0, 1]");
  }
  if (!(o.region_share >= 0 && o.region_share <= 1)) {
    return absl::InvalidArgumentError(
        absl::StrCat("region_share must be in [0, 1], not ", o.region_share));
  }
  VTS_RETURN_IF_ERROR(o.arch.Validate());
  const int dim = models::WorldArchitecture::ForWorld(*o.world, 1).obs_dim;
  if (o.arch.obs_dim != dim) {
    return absl::InvalidArgumentError(absl::StrCat("the architecture takes ", o.arch.obs_dim,
                                                   " observation values; world '", o.world->name,
                                                   "' observes ", dim));
  }
  return absl::OkStatus();
}

TrainingSetup Setup(const WorldTrainOptions& o) {
  TrainingSetup setup{o.world->name, o.arch.ToJson(),
                      Json{{"zp_steps", o.zp_steps},
                           {"g_steps", o.g_steps},
                           {"batch", o.batch},
                           {"particles", o.particles},
                           {"perturb_sigma", "sensor resolution"},
                           {"uniform_negatives", o.uniform_negatives},
                           {"region_share", o.region_share},
                           {"zp_lr", o.zp_lr},
                           {"g_lr", o.g_lr},
                           {"g_beta", o.g_beta},
                           {"p_energy", o.p_energy},
                           {"lr_final", o.lr_final},
                           {"g_states", o.g_states},
                           {"g_obs_per_state", o.g_obs_per_state},
                           {"normalization_samples", o.normalization_samples},
                           {"world_digest", domain::WorldDigest(*o.world)}},
                      Json()};
  setup.world = o.world;
  return setup;
}

CvaeShape WorldCvaeShape(const models::WorldArchitecture& arch) {
  // As Floor's: start wide (σ = 0.3 normalized) and let the NLL shrink it to the sensor noise.
  return {arch.g_enc, arch.g_dec, arch.latent_dim, 0.3, CvaeShape::EncoderInput::kConditionFirst};
}

class WorldTask final : public MlpZpgTask {
 public:
  explicit WorldTask(const WorldTrainOptions& o)
      : MlpZpgTask(o.arch, WorldCvaeShape(o.arch),
                   {o.zp_steps, o.g_steps, o.uniform_negatives, o.zp_lr, o.g_lr, o.g_beta,
                    o.p_energy, o.lr_final}),
        o_(o),
        sampler_(o.world, o.region_share),
        norm_(Normalization(sampler_, o)) {}

  Json normalization() const override { return norm_.ToJson(); }

 private:
  static models::WorldNormalization Normalization(const WorldSampler& sampler,
                                                  const WorldTrainOptions& o) {
    Rng rng(o.loop.seed ^ 0x5eedull);
    return EstimateWorldNormalization(sampler, rng, o.normalization_samples);
  }

  ZpBatch SampleZp(Rng& rng) override {
    return SampleWorldZpBatch(sampler_, rng, o_.batch, o_.particles, o_.arch.noise_dim, norm_);
  }
  GBatch SampleG(int, Rng& rng) override {
    return SampleWorldGBatch(sampler_, rng, o_.g_states, o_.g_obs_per_state, o_.arch.latent_dim,
                             norm_);
  }

  const WorldTrainOptions o_;
  const WorldSampler sampler_;
  const models::WorldNormalization norm_;
};

}  // namespace

WorldTrainOptions DefaultWorldTrainOptions(std::shared_ptr<const domain::WorldSpec> world) {
  WorldTrainOptions o;
  if (world != nullptr) {
    o.arch = models::WorldArchitecture::ForWorld(*world);
    const bool image = world->sensor == domain::SensorType::kImage;
    o.zp_steps = o.g_steps = image ? kImageSteps : kRangeSteps;
  }
  o.world = std::move(world);
  return o;
}

absl::StatusOr<TrainResult> TrainWorldModels(const WorldTrainOptions& options) {
  VTS_RETURN_IF_ERROR(ValidateOptions(options));
  return RunTraining(options.loop, Setup(options),
                     [&] { return std::make_unique<WorldTask>(options); });
}

}  // namespace vts::training
