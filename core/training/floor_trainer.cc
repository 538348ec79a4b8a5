// File: floor_trainer.cc
// The Floor Positioning task: mlp_zpg.h's step on Floor's batches (floor_data.h), mostly uniform
// G states in the first fifth of its steps, then a wall-biased mix.
#include "core/training/floor_trainer.h"

#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/training/floor_data.h"
#include "core/training/floor_nets.h"
#include "core/util/status_macros.h"

namespace vts::training {
namespace {

using Json = nlohmann::json;

absl::Status ValidateOptions(const FloorTrainOptions& o) {
  if (o.zp_steps < 0 || o.g_steps < 0 || o.zp_steps + o.g_steps == 0) {
    return absl::InvalidArgumentError("step counts must be ≥ 0 and not both 0");
  }
  if (o.batch < 2 || o.particles < 1 || o.g_states < 1 || o.g_obs_per_state < 1) {
    return absl::InvalidArgumentError("batch ≥ 2, particles ≥ 1 and G batch sizes ≥ 1 required");
  }
  if (o.zp_lr <= 0 || o.g_lr <= 0) {
    return absl::InvalidArgumentError("learning rates must be positive");
  }
  return o.arch.Validate();
}

TrainingSetup Setup(const FloorTrainOptions& o) {
  return {"floor", o.arch.ToJson(),
          Json{{"zp_steps", o.zp_steps},
               {"g_steps", o.g_steps},
               {"batch", o.batch},
               {"particles", o.particles},
               {"perturb_sigma", o.perturb_sigma},
               {"uniform_negatives", o.uniform_negatives},
               {"zp_lr", o.zp_lr},
               {"g_lr", o.g_lr},
               {"g_beta", o.g_beta},
               {"g_states", o.g_states},
               {"g_obs_per_state", o.g_obs_per_state}},
          Json()};  // no agent_defaults: Floor bundles are served with the paper's options
}

MlpZpgTask::Schedule ScheduleOf(const FloorTrainOptions& o) {
  return {o.zp_steps, o.g_steps, o.uniform_negatives, o.zp_lr, o.g_lr, o.g_beta};
}

// Floor's data: half the Z/P states in the wall bands; G mostly on uniform states first, then a
// wall-biased mix (the wall bands are where G must be exact).
class FloorTask final : public MlpZpgTask {
 public:
  explicit FloorTask(const FloorTrainOptions& o)
      : MlpZpgTask(o.arch, FloorCvaeShape(o.arch), ScheduleOf(o)),
        o_(o),
        norm_(Normalization(o.loop.seed)) {}

  Json normalization() const override { return norm_.ToJson(); }

 private:
  static models::FloorNormalization Normalization(uint64_t seed) {
    Rng rng(seed ^ 0x5eedull);
    return EstimateNormalization(rng, 20000);
  }

  ZpBatch SampleZp(Rng& rng) override {
    return SampleZpBatch(rng, o_.batch, o_.particles, o_.perturb_sigma, o_.arch.noise_dim, norm_);
  }
  GBatch SampleG(int step, Rng& rng) override {
    const double wall_share = step < o_.g_steps / 5 ? 0.0 : 0.5;
    return SampleGBatch(rng, o_.g_states, o_.g_obs_per_state, wall_share, o_.arch.latent_dim,
                        norm_);
  }

  const FloorTrainOptions o_;
  const models::FloorNormalization norm_;
};

}  // namespace

absl::StatusOr<TrainResult> TrainFloorModels(const FloorTrainOptions& options) {
  VTS_RETURN_IF_ERROR(ValidateOptions(options));
  return RunTraining(options.loop, Setup(options),
                     [&] { return std::make_unique<FloorTask>(options); });
}

}  // namespace vts::training
