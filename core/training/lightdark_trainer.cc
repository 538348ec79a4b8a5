// File: lightdark_trainer.cc
// The Light-Dark steps. Phase 1 (Z/P): per step a P step (make Z believe P's proposals, paired
// with the true heading since P proposes (x, y) only), then a Z step on true pairs vs negatives
// (uniform free states by default; the spec's perturbed particles and detached proposals by
// option), plus the heading classifier's cross-entropy on the shared encoder. Phase 2 (G): the
// encoder is frozen and G learns its features of 40%-noise images. Every step first re-renders
// part of the image pool; a resumed run replays those refreshes to rebuild the pool.
#include "core/training/lightdark_trainer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/training/lightdark_data.h"
#include "core/training/lightdark_nets.h"
#include "core/training/zpg_nets.h"
#include "core/util/status_macros.h"

namespace vts::training {
namespace {

using Json = nlohmann::json;

constexpr std::array<const char*, 6> kLossNames{"p_loss", "z_loss", "heading_loss",
                                                "g_loss", "g_nll",  "g_kl"};

absl::Status ValidateOptions(const LightDarkTrainOptions& o) {
  if (o.zp_steps < 0 || o.g_steps < 0 || o.zp_steps + o.g_steps == 0) {
    return absl::InvalidArgumentError("step counts must be ≥ 0 and not both 0");
  }
  if (o.batch < 2 || o.particles < 1 || o.g_states < 1 || o.g_obs_per_state < 1 ||
      o.pool < o.batch) {
    return absl::InvalidArgumentError(
        "batch ≥ 2, particles ≥ 1, G batch ≥ 1, pool ≥ batch required");
  }
  if (o.zp_lr <= 0 || o.g_lr <= 0) {
    return absl::InvalidArgumentError("learning rates must be positive");
  }
  for (const auto& [name, share] : {std::pair{"--uniform_negatives", o.uniform_negatives},
                                    {"--proposal_negatives", o.proposal_negatives},
                                    {"--wrong_heading", o.wrong_heading}}) {
    if (!(share >= 0.0 && share <= 1.0)) {
      return absl::InvalidArgumentError(absl::StrCat(name, " must be in [0, 1], not ", share));
    }
  }
  return o.arch.Validate();
}

// Quarters of Z/P training: 0%, 10%, 20%, 40% salt-and-pepper in the dark.
float CurriculumNoise(int step, int total) {
  constexpr float kLevels[4] = {0.0f, 0.1f, 0.2f, 0.4f};
  return kLevels[std::min(3, 4 * step / std::max(1, total))];
}

using Nets = ZpgNets<LdZNet>;

StepLosses ZpStep(const LightDarkTrainOptions& o, const models::LightDarkNormalization& norm,
                  const LightDarkPool& pool, Nets& n, int step, Rng& rng) {
  const int b = o.batch, k = o.particles;
  std::vector<int> index(b);
  for (int& i : index) i = rng.UniformInt(pool.size());
  StateMatrix s(b, 3), pert(b * k, 3);
  torch::Tensor heading = torch::empty({b}, torch::kLong);
  for (int i = 0; i < b; ++i) {
    s.row(i) = pool.states().row(index[i]);
    heading[i] = HeadingIndex(s(i, 2));
    const double sigma = domain::LightDark::IsDark(s(i, 1)) ? o.sigma_dark : o.sigma_light;
    for (int j = 0; j < k; ++j) {
      const int r = i * k + j;
      pert(r, 0) = s(i, 0) + static_cast<float>(rng.Normal(0.0, sigma));
      pert(r, 1) = s(i, 1) + static_cast<float>(rng.Normal(0.0, sigma));
      if (o.uniform_negatives > 0 && rng.Bernoulli(o.uniform_negatives)) {
        const int u = rng.UniformInt(pool.size());  // pool states are uniform over free space
        pert(r, 0) = pool.states()(u, 0);
        pert(r, 1) = pool.states()(u, 1);
      }
      // θ is known, but the first belief and P's guesses can carry a wrong one: teach Z to see it.
      pert(r, 2) =
          rng.Bernoulli(o.wrong_heading)
              ? static_cast<float>((HeadingIndex(s(i, 2)) + 1 + rng.UniformInt(7)) % 8 * M_PI / 4)
              : s(i, 2);
    }
  }
  const torch::Tensor images = pool.Images(index, CurriculumNoise(step, o.zp_steps), norm, rng);
  const torch::Tensor true_s = StateInput(s, norm);
  const torch::Tensor pert_s = StateInput(pert, norm).view({b, k, 4});
  const torch::Tensor trig = true_s.slice(1, 2, 4).unsqueeze(1).expand({b, k, 2});
  torch::Tensor eps = torch::empty({b, k, o.arch.noise_dim});
  {
    float* e = eps.data_ptr<float>();
    for (int64_t i = 0; i < eps.numel(); ++i) e[i] = static_cast<float>(rng.Normal());
  }
  StepLosses l(kLossNames.size());
  torch::Tensor f = n.z->encoder->forward(images);
  torch::Tensor m = n.z->obs->forward(f);
  // P step: Z's m is held fixed; only P's optimizer steps.
  const torch::Tensor xy_hat = n.p->forward(f.detach(), eps);
  const torch::Tensor s_hat = torch::cat({xy_hat, trig}, -1);
  {
    const torch::Tensor m_k = m.detach().unsqueeze(1).expand({-1, k, -1});
    const torch::Tensor p_loss = -torch::log_sigmoid(n.z->Logit(m_k, s_hat)).mean();
    n.p_opt.zero_grad();
    p_loss.backward();
    n.p_opt.step();
    l[0] = p_loss.item<double>();
  }
  const torch::Tensor m_k = m.unsqueeze(1).expand({-1, k, -1});
  const torch::Tensor z_loss =
      -torch::log_sigmoid(n.z->Logit(m, true_s)).mean() -
      (1.0 - o.proposal_negatives) * torch::log_sigmoid(-n.z->Logit(m_k, pert_s)).mean() -
      o.proposal_negatives * torch::log_sigmoid(-n.z->Logit(m_k, s_hat.detach())).mean();
  const torch::Tensor h_loss =
      torch::nn::functional::cross_entropy(n.z->heading->forward(f), heading);
  n.z_opt.zero_grad();
  (z_loss + h_loss).backward();
  n.z_opt.step();
  l[1] = z_loss.item<double>();
  l[2] = h_loss.item<double>();
  return l;
}

StepLosses GStep(const LightDarkTrainOptions& o, const models::LightDarkNormalization& norm,
                 const LightDarkPool& pool, Nets& n, Rng& rng) {
  std::vector<int> index;
  for (int i = 0; i < o.g_states; ++i) {
    const int e = rng.UniformInt(pool.size());
    for (int j = 0; j < o.g_obs_per_state; ++j) index.push_back(e);
  }
  StateMatrix s(static_cast<int>(index.size()), 3);
  for (size_t i = 0; i < index.size(); ++i) s.row(i) = pool.states().row(index[i]);
  const torch::Tensor images = pool.Images(index, domain::LightDark::kNoiseFraction, norm, rng);
  torch::Tensor f;
  {
    torch::NoGradGuard no_grad;
    f = n.z->encoder->forward(images);
  }
  torch::Tensor noise = torch::empty({static_cast<int64_t>(index.size()), o.arch.latent_dim});
  float* e = noise.data_ptr<float>();
  for (int64_t i = 0; i < noise.numel(); ++i) e[i] = static_cast<float>(rng.Normal());
  const CvaeNetImpl::Loss g = n.g->Compute(StateInput(s, norm), f, noise, o.g_beta);
  n.g_opt.zero_grad();
  g.total.backward();
  n.g_opt.step();
  StepLosses l(kLossNames.size());
  l[3] = g.total.item<double>();
  l[4] = g.nll.item<double>();
  l[5] = g.kl.item<double>();
  return l;
}

TrainingSetup Setup(const LightDarkTrainOptions& o) {
  return {"lightdark", o.arch.ToJson(),
          Json{{"zp_steps", o.zp_steps},
               {"g_steps", o.g_steps},
               {"batch", o.batch},
               {"particles", o.particles},
               {"sigma_dark", o.sigma_dark},
               {"sigma_light", o.sigma_light},
               {"wrong_heading", o.wrong_heading},
               {"uniform_negatives", o.uniform_negatives},
               {"proposal_negatives", o.proposal_negatives},
               {"zp_lr", o.zp_lr},
               {"g_lr", o.g_lr},
               {"g_beta", o.g_beta},
               {"g_states", o.g_states},
               {"g_obs_per_state", o.g_obs_per_state},
               {"pool", o.pool},
               {"refresh", o.refresh},
               {"noise_curriculum", {0.0, 0.1, 0.2, 0.4}}},
          // What the evaluations chose for Light-Dark (docs/lightdark-learned.md, "Backups",
          // "Proposals" and "Traps"); a new bundle carries it like the shipped lightdark/v4.
          Json{{"planner", {{"max_backup", 1.0}, {"reward_ordered_widening", true}}},
               {"filter", {{"min_proposals", 3}, {"roughening", 0.05}}}}};
}

class LightDarkTask final : public TrainingTask {
 public:
  explicit LightDarkTask(const LightDarkTrainOptions& o)
      : o_(o),
        pool_rng_(o.loop.seed ^ 0x5eedull),
        pool_(domain_, o.pool, pool_rng_),
        norm_(NormalizationOf(pool_)),
        nets_(o.arch, LightDarkCvaeShape(o.arch), o.zp_lr, o.g_lr) {}

  std::vector<std::string> loss_names() const override {
    return {kLossNames.begin(), kLossNames.end()};
  }
  int total_steps() const override { return o_.zp_steps + o_.g_steps; }

  StepLosses Step(int step, Rng& rng) override {
    pool_.Refresh(o_.refresh, rng);
    return step < o_.zp_steps ? ZpStep(o_, norm_, pool_, nets_, step, rng)
                              : GStep(o_, norm_, pool_, nets_, rng);
  }
  // Refresh draws from the fresh step Rng before anything else does, so replaying it alone
  // reproduces every re-render.
  void FastForward(int steps, uint64_t seed) override {
    for (int s = 0; s < steps; ++s) {
      Rng rng = StepRng(seed, s);
      pool_.Refresh(o_.refresh, rng);
    }
  }

  std::vector<std::string> log_columns() const override { return {"phase", "noise"}; }
  std::vector<std::string> LogValues(int step) const override {
    const bool zp_phase = step < o_.zp_steps;
    return {zp_phase ? "zp" : "g", absl::StrCat(zp_phase ? CurriculumNoise(step, o_.zp_steps)
                                                         : domain::LightDark::kNoiseFraction)};
  }

  Json normalization() const override { return norm_.ToJson(); }

  void SaveState(const std::string& dir) override { nets_.Save(dir); }
  void LoadState(const std::string& dir) override { nets_.Load(dir); }
  models::TensorMap ExportTensors() override {
    return ExportLightDarkTensors(nets_.z, nets_.p, nets_.g);
  }

 private:
  static models::LightDarkNormalization NormalizationOf(const LightDarkPool& pool) {
    models::LightDarkNormalization norm;
    pool.Statistics(norm.pixel_mean, norm.pixel_std);
    return norm;
  }

  const LightDarkTrainOptions o_;
  const domain::LightDark domain_;
  Rng pool_rng_;
  LightDarkPool pool_;
  const models::LightDarkNormalization norm_;
  Nets nets_;
};

}  // namespace

absl::StatusOr<TrainResult> TrainLightDarkModels(const LightDarkTrainOptions& options) {
  VTS_RETURN_IF_ERROR(ValidateOptions(options));
  return RunTraining(options.loop, Setup(options),
                     [&] { return std::make_unique<LightDarkTask>(options); });
}

}  // namespace vts::training
