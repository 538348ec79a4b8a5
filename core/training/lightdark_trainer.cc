// File: lightdark_trainer.cc
// The Light-Dark training loop. Phase 1 (Z/P): per step a P step (make Z believe P's proposals,
// paired with the true heading since P proposes (x, y) only), then a Z step on true pairs vs
// negatives (uniform free states by default; the spec's perturbed particles and detached
// proposals by option), plus the heading classifier's cross-entropy on the shared encoder.
// Phase 2 (G): the encoder is frozen and G learns its features of 40%-noise images.
// --resume restores modules, optimizers and loss history from checkpoint/ and rebuilds the image
// pool by replaying the refreshes of the steps already done.
#include "core/training/lightdark_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <torch/version.h>

#include "absl/strings/str_cat.h"
#include "core/models/bundle.h"
#include "core/training/floor_trainer.h"
#include "core/training/lightdark_data.h"
#include "core/training/lightdark_nets.h"
#include "core/training/progress.h"

#ifndef VTS_GIT_VERSION
#define VTS_GIT_VERSION "unknown"
#endif

namespace vts::training {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// The Rng of one step: a pure function of (seed, step), which is what makes --resume exact.
Rng StepRng(uint64_t seed, int step) { return Rng(seed * 0x9E3779B97F4A7C15ull + step + 1); }

absl::Status ValidateOptions(const LightDarkTrainOptions& o) {
  if (o.out_dir.empty()) return absl::InvalidArgumentError("--out is required");
  if (o.zp_steps < 0 || o.g_steps < 0 || o.zp_steps + o.g_steps == 0) {
    return absl::InvalidArgumentError("step counts must be ≥ 0 and not both 0");
  }
  if (o.batch < 2 || o.particles < 1 || o.g_states < 1 || o.g_obs_per_state < 1 || o.pool < o.batch) {
    return absl::InvalidArgumentError("batch ≥ 2, particles ≥ 1, G batch ≥ 1, pool ≥ batch required");
  }
  if (o.zp_lr <= 0 || o.g_lr <= 0 || o.threads < 1) {
    return absl::InvalidArgumentError("learning rates and threads must be positive");
  }
  if (o.stop_after < 0) return absl::InvalidArgumentError("--stop-after must be ≥ 0");
  for (const auto& [name, share] : {std::pair{"--uniform-negatives", o.uniform_negatives},
                                    {"--proposal-negatives", o.proposal_negatives},
                                    {"--wrong-heading", o.wrong_heading}}) {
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

struct Nets {
  LdZNet z;
  LdPNet p;
  LdGNet g;
  torch::optim::Adam z_opt, p_opt, g_opt;
  explicit Nets(const LightDarkTrainOptions& o)
      : z(o.arch), p(o.arch), g(o.arch),
        z_opt(z->parameters(), torch::optim::AdamOptions(o.zp_lr)),
        p_opt(p->parameters(), torch::optim::AdamOptions(o.zp_lr)),
        g_opt(g->parameters(), torch::optim::AdamOptions(o.g_lr)) {}
};

struct StepLosses {
  double p = 0, z = 0, heading = 0, g = 0, g_nll = 0, g_kl = 0;
};

// What a checkpoint carries besides the weights. The loss history is kept so that a resumed run
// reports the same first/last-100 means as a straight one.
struct RunState {
  int step = 0;
  double wall_seconds = 0;
  std::vector<StepLosses> zp, g;
};

// Every option that shapes the trajectory; a checkpoint only resumes a run with the same ones.
// Threads, logging and checkpoint cadence may change.
Json TrajectoryOptions(const LightDarkTrainOptions& o) {
  return {{"seed", o.seed}, {"zp_steps", o.zp_steps}, {"g_steps", o.g_steps}, {"batch", o.batch},
          {"particles", o.particles}, {"sigma_dark", o.sigma_dark},
          {"sigma_light", o.sigma_light}, {"wrong_heading", o.wrong_heading},
          {"uniform_negatives", o.uniform_negatives},
          {"proposal_negatives", o.proposal_negatives}, {"zp_lr", o.zp_lr}, {"g_lr", o.g_lr},
          {"g_beta", o.g_beta}, {"g_states", o.g_states}, {"g_obs_per_state", o.g_obs_per_state},
          {"pool", o.pool}, {"refresh", o.refresh}, {"architecture", o.arch.ToJson()}};
}

Json LossesToJson(const std::vector<StepLosses>& v) {
  Json a = Json::array();
  for (const StepLosses& l : v) {
    a.push_back(Json::array({l.p, l.z, l.heading, l.g, l.g_nll, l.g_kl}));
  }
  return a;
}

std::vector<StepLosses> LossesFromJson(const Json& a) {
  // JSON writes a NaN or infinite loss as null; read it back as NaN rather than fail.
  const auto at = [](const Json& l, int i) {
    return l.at(i).is_number() ? l.at(i).get<double>() : std::nan("");
  };
  std::vector<StepLosses> v;
  for (const Json& l : a) {
    v.push_back({at(l, 0), at(l, 1), at(l, 2), at(l, 3), at(l, 4), at(l, 5)});
  }
  return v;
}

// state.json goes first out and last in, so a kill mid-save leaves no state.json (a fresh start)
// rather than one describing other weights than the .pt files beside it.
absl::Status SaveCheckpoint(const fs::path& dir, const LightDarkTrainOptions& o,
                            const models::LightDarkNormalization& norm, const RunState& run,
                            Nets& n) {
  fs::create_directories(dir);
  fs::remove(dir / "state.json");
  torch::save(n.z, (dir / "z.pt").string());
  torch::save(n.p, (dir / "p.pt").string());
  torch::save(n.g, (dir / "g.pt").string());
  torch::save(n.z_opt, (dir / "z_opt.pt").string());
  torch::save(n.p_opt, (dir / "p_opt.pt").string());
  torch::save(n.g_opt, (dir / "g_opt.pt").string());
  const Json state{{"step", run.step}, {"wall_seconds", run.wall_seconds},
                   {"options", TrajectoryOptions(o)}, {"normalization", norm.ToJson()},
                   {"zp_losses", LossesToJson(run.zp)}, {"g_losses", LossesToJson(run.g)}};
  const fs::path tmp = dir / "state.json.tmp";
  {
    std::ofstream f(tmp);
    f << state.dump();  // compact: the loss history has a row per step
    f.close();
    if (!f) return absl::InternalError(absl::StrCat("cannot write ", tmp.string()));
  }
  fs::rename(tmp, dir / "state.json");
  return absl::OkStatus();
}

// Parses state.json and refuses a checkpoint trained with other options, naming the first that
// differs. Done before the pool is rendered, so that a wrong --resume fails at once.
absl::StatusOr<Json> ReadCheckpointState(const fs::path& dir, const LightDarkTrainOptions& o) {
  std::ifstream in(dir / "state.json");
  const Json state = Json::parse(in, nullptr, false);
  if (state.is_discarded() || !state.is_object() || !state.contains("options") ||
      !state["options"].is_object()) {
    return absl::DataLossError(absl::StrCat((dir / "state.json").string(), " is corrupt"));
  }
  const Json& saved = state["options"];
  const Json now = TrajectoryOptions(o);
  for (auto it = now.begin(); it != now.end(); ++it) {
    const auto was = saved.find(it.key());
    if (was == saved.end() || *was != it.value()) {
      if (!it.value().is_primitive()) {  // the architecture: too long to print
        return absl::InvalidArgumentError(absl::StrCat(
            "cannot resume: this run's ", it.key(), " differs from the checkpoint's"));
      }
      return absl::InvalidArgumentError(absl::StrCat(
          "cannot resume: the checkpoint was trained with ", it.key(), " = ",
          was == saved.end() ? "(unset)" : was->dump(), ", this run has ", it.key(), " = ",
          it.value().dump()));
    }
  }
  return state;
}

// Loads the modules and optimizers and brings the pool to its state after run.step steps.
absl::StatusOr<RunState> RestoreCheckpoint(const fs::path& dir, const Json& state,
                                           const LightDarkTrainOptions& o,
                                           const models::LightDarkNormalization& norm,
                                           LightDarkPool& pool, Nets& n) {
  // The pool is rebuilt, not stored: equal statistics confirm it is the same pool.
  if (state.value("normalization", Json()) != norm.ToJson()) {
    return absl::FailedPreconditionError(
        "cannot resume: the image pool's statistics differ from the checkpoint's (the data code "
        "or platform changed since it was written)");
  }
  RunState run;
  run.step = state.value("step", -1);
  if (run.step < 0 || run.step > o.zp_steps + o.g_steps) {
    return absl::DataLossError(absl::StrCat((dir / "state.json").string(), " has no valid step"));
  }
  run.wall_seconds = state.value("wall_seconds", 0.0);
  run.zp = LossesFromJson(state.value("zp_losses", Json::array()));
  run.g = LossesFromJson(state.value("g_losses", Json::array()));
  torch::load(n.z, (dir / "z.pt").string());
  torch::load(n.p, (dir / "p.pt").string());
  torch::load(n.g, (dir / "g.pt").string());
  torch::load(n.z_opt, (dir / "z_opt.pt").string());
  torch::load(n.p_opt, (dir / "p_opt.pt").string());
  torch::load(n.g_opt, (dir / "g_opt.pt").string());
  // Refresh draws from the fresh step Rng before anything else does, so replaying it alone
  // reproduces every re-render.
  for (int s = 0; s < run.step; ++s) {
    Rng rng = StepRng(o.seed, s);
    pool.Refresh(o.refresh, rng);
  }
  return run;
}

// train_log.csv, fresh with its header; on resume it keeps the rows up to the checkpoint and
// drops those an interrupted run logged after it, which are about to be redone.
std::ofstream OpenLog(const fs::path& file, int start) {
  std::string kept = "step,phase,noise,p_loss,z_loss,heading_loss,g_loss,g_nll,g_kl,seconds\n";
  if (start > 0) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      if (std::atoi(line.c_str()) <= start) kept += line + "\n";
    }
  }
  std::ofstream log(file, std::ios::trunc);
  log << kept;
  return log;
}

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
      pert(r, 2) = rng.Bernoulli(o.wrong_heading)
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
  StepLosses l;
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
    l.p = p_loss.item<double>();
  }
  const torch::Tensor m_k = m.unsqueeze(1).expand({-1, k, -1});
  const torch::Tensor z_loss =
      -torch::log_sigmoid(n.z->Logit(m, true_s)).mean() -
      (1.0 - o.proposal_negatives) * torch::log_sigmoid(-n.z->Logit(m_k, pert_s)).mean() -
      o.proposal_negatives * torch::log_sigmoid(-n.z->Logit(m_k, s_hat.detach())).mean();
  const torch::Tensor h_loss = torch::nn::functional::cross_entropy(n.z->heading->forward(f), heading);
  n.z_opt.zero_grad();
  (z_loss + h_loss).backward();
  n.z_opt.step();
  l.z = z_loss.item<double>();
  l.heading = h_loss.item<double>();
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
  const LdGNetImpl::Loss g = n.g->Compute(StateInput(s, norm), f, noise, o.g_beta);
  n.g_opt.zero_grad();
  g.total.backward();
  n.g_opt.step();
  return {0, 0, 0, g.total.item<double>(), g.nll.item<double>(), g.kl.item<double>()};
}

absl::Status WriteLdBundle(const std::string& dir, const LightDarkTrainOptions& o,
                           const models::LightDarkNormalization& norm,
                           const LightDarkTrainResult& r, Nets& nets) {
  Json manifest;
  manifest["format_version"] = 1;
  manifest["domain"] = "lightdark";
  manifest["name"] = absl::StrCat("lightdark/", fs::path(dir).filename().string());
  manifest["architecture"] = o.arch.ToJson();
  manifest["normalization"] = norm.ToJson();
  manifest["training"] = {
      {"seed", o.seed}, {"steps", r.steps}, {"zp_steps", o.zp_steps}, {"g_steps", o.g_steps},
      {"batch", o.batch}, {"particles", o.particles}, {"sigma_dark", o.sigma_dark},
      {"sigma_light", o.sigma_light}, {"wrong_heading", o.wrong_heading},
      {"uniform_negatives", o.uniform_negatives}, {"proposal_negatives", o.proposal_negatives},
      {"zp_lr", o.zp_lr},
      {"g_lr", o.g_lr}, {"g_beta", o.g_beta}, {"g_batch", {o.g_states, o.g_obs_per_state}},
      {"pool", o.pool}, {"refresh", o.refresh}, {"noise_curriculum", {0.0, 0.1, 0.2, 0.4}},
      {"threads", o.threads}, {"wall_seconds", r.wall_seconds},
      {"final_losses", {{"p", r.p_loss}, {"z", r.z_loss}, {"heading", r.heading_loss},
                        {"g", r.g_loss}, {"g_nll", r.g_nll}, {"g_kl", r.g_kl}}},
      {"code_version", VTS_GIT_VERSION},
      {"torch_version", absl::StrCat(TORCH_VERSION_MAJOR, ".", TORCH_VERSION_MINOR, ".",
                                     TORCH_VERSION_PATCH)},
      {"blas", TorchBlasInfo()}};
  return models::WriteBundle(dir, manifest, ExportLightDarkTensors(nets.z, nets.p, nets.g));
}

double MeanOf(const std::vector<StepLosses>& v, size_t from, size_t to, double StepLosses::*f) {
  if (to <= from) return 0.0;
  double s = 0;
  for (size_t i = from; i < to; ++i) s += v[i].*f;
  return s / static_cast<double>(to - from);
}

void LogStep(const LightDarkTrainOptions& o, int step, const StepLosses& l, double seconds,
             std::ofstream& log, Progress& progress) {
  const bool zp_phase = step < o.zp_steps;
  log << step + 1 << "," << (zp_phase ? "zp" : "g") << ","
      << (zp_phase ? CurriculumNoise(step, o.zp_steps) : domain::LightDark::kNoiseFraction) << ","
      << l.p << "," << l.z << "," << l.heading << "," << l.g << "," << l.g_nll << "," << l.g_kl
      << "," << seconds << "\n";
  progress.Update(step + 1, zp_phase ? absl::StrCat("P ", absl::SixDigits(l.p), " Z ",
                                                    absl::SixDigits(l.z), " H ",
                                                    absl::SixDigits(l.heading))
                                     : absl::StrCat("G ", absl::SixDigits(l.g), " nll ",
                                                    absl::SixDigits(l.g_nll)));
}

LightDarkTrainResult Summarize(const RunState& run) {
  const std::vector<StepLosses>&zp = run.zp, &g = run.g;
  const auto tail = [](size_t n) { return n > 100 ? n - 100 : 0; };
  const auto head = [](size_t n) { return std::min<size_t>(n, 100); };
  LightDarkTrainResult r;
  r.steps = run.step;
  r.wall_seconds = run.wall_seconds;
  r.p_loss = MeanOf(zp, tail(zp.size()), zp.size(), &StepLosses::p);
  r.z_loss = MeanOf(zp, tail(zp.size()), zp.size(), &StepLosses::z);
  r.heading_loss = MeanOf(zp, tail(zp.size()), zp.size(), &StepLosses::heading);
  r.g_loss = MeanOf(g, tail(g.size()), g.size(), &StepLosses::g);
  r.g_nll = MeanOf(g, tail(g.size()), g.size(), &StepLosses::g_nll);
  r.g_kl = MeanOf(g, tail(g.size()), g.size(), &StepLosses::g_kl);
  r.first_p_loss = MeanOf(zp, 0, head(zp.size()), &StepLosses::p);
  r.first_z_loss = MeanOf(zp, 0, head(zp.size()), &StepLosses::z);
  r.first_heading_loss = MeanOf(zp, 0, head(zp.size()), &StepLosses::heading);
  r.first_g_loss = MeanOf(g, 0, head(g.size()), &StepLosses::g);
  return r;
}

absl::StatusOr<LightDarkTrainResult> Train(const LightDarkTrainOptions& o) {
  if (absl::Status s = ValidateOptions(o); !s.ok()) return s;
  torch::set_num_threads(o.threads);
  SetBlasThreads(1);
  torch::manual_seed(o.seed);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const fs::path out(o.out_dir), ckpt = out / "checkpoint";
  fs::create_directories(out);
  const bool resuming = o.resume && fs::exists(ckpt / "state.json");
  Json state;
  if (resuming) {
    auto read = ReadCheckpointState(ckpt, o);
    if (!read.ok()) return read.status();
    state = *std::move(read);
  }
  const domain::LightDark domain;
  Rng pool_rng(o.seed ^ 0x5eedull);
  LightDarkPool pool(domain, o.pool, pool_rng);
  models::LightDarkNormalization norm;
  pool.Statistics(norm.pixel_mean, norm.pixel_std);
  Nets nets(o);
  RunState run;
  if (resuming) {
    auto restored = RestoreCheckpoint(ckpt, state, o, norm, pool, nets);
    if (!restored.ok()) return restored.status();
    run = *std::move(restored);
  }
  const double previous_wall = run.wall_seconds;
  const int total = o.zp_steps + o.g_steps;
  const int end = o.stop_after > 0 ? std::clamp(o.stop_after, run.step, total) : total;
  std::ofstream log = OpenLog(out / "train_log.csv", run.step);
  Progress progress(total, o.progress, run.step);
  for (int step = run.step; step < end; ++step) {
    Rng rng = StepRng(o.seed, step);
    pool.Refresh(o.refresh, rng);
    const bool zp_phase = step < o.zp_steps;
    const StepLosses l = zp_phase ? ZpStep(o, norm, pool, nets, step, rng)
                                  : GStep(o, norm, pool, nets, rng);
    (zp_phase ? run.zp : run.g).push_back(l);
    if ((step + 1) % o.log_every == 0 || step + 1 == total) {
      LogStep(o, step, l, previous_wall + elapsed(), log, progress);
    }
    if (o.checkpoint_every > 0 && (step + 1) % o.checkpoint_every == 0 && step + 1 < total) {
      run.step = step + 1;
      run.wall_seconds = previous_wall + elapsed();
      if (step + 1 < end) {  // the checkpoint at `end` follows the loop
        if (absl::Status s = SaveCheckpoint(ckpt, o, norm, run, nets); !s.ok()) return s;
      }
      LightDarkTrainResult snapshot;
      snapshot.steps = run.step;
      snapshot.wall_seconds = run.wall_seconds;
      const std::string dir = (ckpt / absl::StrCat("bundle_", step + 1)).string();
      if (absl::Status s = WriteLdBundle(dir, o, norm, snapshot, nets); !s.ok()) return s;
    }
  }
  progress.Finish();
  run.step = end;
  run.wall_seconds = previous_wall + elapsed();
  if (absl::Status s = SaveCheckpoint(ckpt, o, norm, run, nets); !s.ok()) return s;
  const LightDarkTrainResult r = Summarize(run);
  if (absl::Status s = WriteLdBundle(o.out_dir, o, norm, r, nets); !s.ok()) return s;
  return r;
}

}  // namespace

absl::StatusOr<LightDarkTrainResult> TrainLightDarkModels(const LightDarkTrainOptions& options) {
  try {
    return Train(options);
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("training failed: ", e.what()));
  }
}

}  // namespace vts::training
