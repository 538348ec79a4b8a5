// File: floor_trainer.cc
// The Floor Positioning step: a P step (make Z believe P's proposals), then a Z step on true pairs
// against perturbed particles, P's detached proposals and (by default) uniform states; and a G
// step, mostly on uniform states in its first fifth, then on a wall-biased mix.
#include "core/training/floor_trainer.h"

#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/training/floor_data.h"
#include "core/training/floor_nets.h"
#include "core/training/zpg_nets.h"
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

class FloorTask final : public TrainingTask {
 public:
  explicit FloorTask(const FloorTrainOptions& o)
      : o_(o), norm_(Normalization(o.loop.seed)), nets_(o.arch, FloorCvaeShape(o.arch), o.zp_lr, o.g_lr) {}

  std::vector<std::string> loss_names() const override {
    return {"p_loss", "z_loss", "g_loss", "g_nll", "g_kl"};
  }
  int total_steps() const override { return std::max(o_.zp_steps, o_.g_steps); }

  StepLosses Step(int step, Rng& rng) override {
    StepLosses losses(5);
    if (step < o_.zp_steps) ZpStep(rng, losses);
    if (step < o_.g_steps) GStep(step, rng, losses);
    return losses;
  }

  std::vector<std::string> log_columns() const override { return {"g_sigma"}; }
  std::vector<std::string> LogValues(int step) const override {
    return {absl::StrCat(absl::SixDigits(torch::exp(nets_.g->log_sigma).mean().item<double>()))};
  }

  Json normalization() const override { return norm_.ToJson(); }

  void SaveState(const std::string& dir) override { nets_.Save(dir); }
  void LoadState(const std::string& dir) override { nets_.Load(dir); }
  models::TensorMap ExportTensors() override {
    return ExportFloorTensors(nets_.z, nets_.p, nets_.g);
  }

 private:
  static models::FloorNormalization Normalization(uint64_t seed) {
    Rng rng(seed ^ 0x5eedull);
    return EstimateNormalization(rng, 20000);
  }

  void ZpStep(Rng& rng, StepLosses& losses) {
    const ZpBatch b =
        SampleZpBatch(rng, o_.batch, o_.particles, o_.perturb_sigma, o_.arch.noise_dim, norm_);
    const int64_t k = o_.particles;
    // P step: make Z believe the proposals. Z's features are held fixed.
    torch::Tensor s_hat = nets_.p->forward(b.obs, b.noise);
    {
      const torch::Tensor m = nets_.z->Features(b.obs).detach().unsqueeze(1).expand({-1, k, -1});
      const torch::Tensor p_loss = -torch::log_sigmoid(nets_.z->Logit(m, s_hat)).mean();
      nets_.p_opt.zero_grad();
      p_loss.backward();
      nets_.p_opt.step();
      losses[0] = p_loss.item<double>();
    }
    // Z step: true pairs up, perturbed particles and (detached) proposals down.
    const torch::Tensor m = nets_.z->Features(b.obs);
    const torch::Tensor m_k = m.unsqueeze(1).expand({-1, k, -1});
    torch::Tensor negatives = torch::log_sigmoid(-nets_.z->Logit(m_k, b.perturbed)).mean() +
                              torch::log_sigmoid(-nets_.z->Logit(m_k, s_hat.detach())).mean();
    double sets = 2.0;
    if (o_.uniform_negatives) {
      negatives = negatives + torch::log_sigmoid(-nets_.z->Logit(m_k, b.uniform)).mean();
      sets = 3.0;
    }
    const torch::Tensor z_loss =
        -torch::log_sigmoid(nets_.z->Logit(m, b.states)).mean() - negatives / sets;
    nets_.z_opt.zero_grad();
    z_loss.backward();
    nets_.z_opt.step();
    losses[1] = z_loss.item<double>();
  }

  void GStep(int step, Rng& rng, StepLosses& losses) {
    // Mostly uniform states first, then a wall-biased mix (the wall bands are where G must be
    // exact).
    const double wall_share = step < o_.g_steps / 5 ? 0.0 : 0.5;
    const GBatch b =
        SampleGBatch(rng, o_.g_states, o_.g_obs_per_state, wall_share, o_.arch.latent_dim, norm_);
    const CvaeNetImpl::Loss g = nets_.g->Compute(b.states, b.obs, b.noise, o_.g_beta);
    nets_.g_opt.zero_grad();
    g.total.backward();
    nets_.g_opt.step();
    losses[2] = g.total.item<double>();
    losses[3] = g.nll.item<double>();
    losses[4] = g.kl.item<double>();
  }

  const FloorTrainOptions o_;
  const models::FloorNormalization norm_;
  ZpgNets<ZNet> nets_;
};

}  // namespace

absl::StatusOr<TrainResult> TrainFloorModels(const FloorTrainOptions& options) {
  VTS_RETURN_IF_ERROR(ValidateOptions(options));
  return RunTraining(options.loop, Setup(options),
                     [&] { return std::make_unique<FloorTask>(options); });
}

}  // namespace vts::training
