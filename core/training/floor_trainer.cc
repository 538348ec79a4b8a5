#include "core/training/floor_trainer.h"

#include <dlfcn.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include <ATen/Parallel.h>
#include <torch/version.h>

#include "absl/strings/str_cat.h"
#include "core/models/bundle.h"
#include "core/training/floor_data.h"
#include "core/training/floor_nets.h"
#include "core/training/progress.h"

#ifndef VTS_GIT_VERSION
#define VTS_GIT_VERSION "unknown"
#endif

namespace vts::training {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;

// The batch Rng of one step: a pure function of (seed, step), which is what makes --resume exact.
Rng StepRng(uint64_t seed, int step) { return Rng(seed * 0x9E3779B97F4A7C15ull + step + 1); }

absl::Status ValidateOptions(const FloorTrainOptions& o) {
  if (o.out_dir.empty()) return absl::InvalidArgumentError("--out is required");
  if (o.zp_steps < 0 || o.g_steps < 0 || o.zp_steps + o.g_steps == 0) {
    return absl::InvalidArgumentError("step counts must be ≥ 0 and not both 0");
  }
  if (o.batch < 2 || o.particles < 1 || o.g_states < 1 || o.g_obs_per_state < 1) {
    return absl::InvalidArgumentError("batch ≥ 2, particles ≥ 1 and G batch sizes ≥ 1 required");
  }
  if (o.zp_lr <= 0 || o.g_lr <= 0 || o.threads < 1) {
    return absl::InvalidArgumentError("learning rates and threads must be positive");
  }
  return o.arch.Validate();
}

struct Nets {
  ZNet z;
  PNet p;
  GNet g;
  torch::optim::Adam z_opt, p_opt, g_opt;
  Nets(const FloorTrainOptions& o)
      : z(o.arch), p(o.arch), g(o.arch),
        z_opt(z->parameters(), torch::optim::AdamOptions(o.zp_lr)),
        p_opt(p->parameters(), torch::optim::AdamOptions(o.zp_lr)),
        g_opt(g->parameters(), torch::optim::AdamOptions(o.g_lr)) {}
};

void SaveCheckpoint(const fs::path& dir, Nets& n, int step, double wall,
                    const models::FloorNormalization& norm) {
  fs::create_directories(dir);
  torch::save(n.z, (dir / "z.pt").string());
  torch::save(n.p, (dir / "p.pt").string());
  torch::save(n.g, (dir / "g.pt").string());
  torch::save(n.z_opt, (dir / "z_opt.pt").string());
  torch::save(n.p_opt, (dir / "p_opt.pt").string());
  torch::save(n.g_opt, (dir / "g_opt.pt").string());
  std::ofstream(dir / "state.json") << Json{{"step", step}, {"wall_seconds", wall},
                                             {"normalization", norm.ToJson()}}.dump(2);
}

struct StepLosses {
  double p = 0, z = 0, g = 0, g_nll = 0, g_kl = 0;
};

StepLosses TrainStep(const FloorTrainOptions& o, const models::FloorNormalization& norm, Nets& n,
                     int step) {
  Rng rng = StepRng(o.seed, step);
  StepLosses losses;
  if (step < o.zp_steps) {
    const ZpBatch b = SampleZpBatch(rng, o.batch, o.particles, o.perturb_sigma, o.arch.noise_dim, norm);
    const int64_t k = o.particles;
    // P step: make Z believe the proposals. Z's features are held fixed.
    torch::Tensor s_hat = n.p->forward(b.obs, b.noise);
    {
      const torch::Tensor m = n.z->Features(b.obs).detach().unsqueeze(1).expand({-1, k, -1});
      const torch::Tensor p_loss = -torch::log_sigmoid(n.z->Logit(m, s_hat)).mean();
      n.p_opt.zero_grad();
      p_loss.backward();
      n.p_opt.step();
      losses.p = p_loss.item<double>();
    }
    // Z step: true pairs up, perturbed particles and (detached) proposals down.
    const torch::Tensor m = n.z->Features(b.obs);
    const torch::Tensor m_k = m.unsqueeze(1).expand({-1, k, -1});
    torch::Tensor negatives = torch::log_sigmoid(-n.z->Logit(m_k, b.perturbed)).mean() +
                              torch::log_sigmoid(-n.z->Logit(m_k, s_hat.detach())).mean();
    double sets = 2.0;
    if (o.uniform_negatives) {
      negatives = negatives + torch::log_sigmoid(-n.z->Logit(m_k, b.uniform)).mean();
      sets = 3.0;
    }
    const torch::Tensor z_loss =
        -torch::log_sigmoid(n.z->Logit(m, b.states)).mean() - negatives / sets;
    n.z_opt.zero_grad();
    z_loss.backward();
    n.z_opt.step();
    losses.z = z_loss.item<double>();
  }
  if (step < o.g_steps) {
    // Mostly uniform states first, then a wall-biased mix (the wall bands are where G must be exact).
    const double wall_share = step < o.g_steps / 5 ? 0.0 : 0.5;
    const GBatch b = SampleGBatch(rng, o.g_states, o.g_obs_per_state, wall_share, o.arch.latent_dim, norm);
    const GNetImpl::Loss g = n.g->Compute(b.states, b.obs, b.noise, o.g_beta);
    n.g_opt.zero_grad();
    g.total.backward();
    n.g_opt.step();
    losses.g = g.total.item<double>();
    losses.g_nll = g.nll.item<double>();
    losses.g_kl = g.kl.item<double>();
  }
  return losses;
}

absl::Status WriteFloorBundle(const std::string& dir, const FloorTrainOptions& o,
                              const models::FloorNormalization& norm, const FloorTrainResult& r,
                              Nets& nets) {
  Json manifest;
  manifest["format_version"] = 1;
  manifest["domain"] = "floor";
  manifest["name"] = absl::StrCat("floor/", fs::path(dir).filename().string());
  manifest["architecture"] = o.arch.ToJson();
  manifest["normalization"] = norm.ToJson();
  manifest["training"] = {
      {"seed", o.seed},           {"steps", r.steps},             {"zp_steps", o.zp_steps},
      {"g_steps", o.g_steps},     {"batch", o.batch},             {"particles", o.particles},
      {"perturb_sigma", o.perturb_sigma}, {"uniform_negatives", o.uniform_negatives},
      {"zp_lr", o.zp_lr},     {"g_lr", o.g_lr},
      {"g_beta", o.g_beta},       {"g_batch", {o.g_states, o.g_obs_per_state}},
      {"threads", o.threads},     {"wall_seconds", r.wall_seconds},
      {"final_losses", {{"p", r.p_loss}, {"z", r.z_loss}, {"g", r.g_loss}, {"g_nll", r.g_nll},
                        {"g_kl", r.g_kl}}},
      {"code_version", VTS_GIT_VERSION},
      {"torch_version", absl::StrCat(TORCH_VERSION_MAJOR, ".", TORCH_VERSION_MINOR, ".",
                                     TORCH_VERSION_PATCH)},
      {"blas", TorchBlasInfo()}};
  return models::WriteBundle(dir, manifest, ExportFloorTensors(nets.z, nets.p, nets.g));
}

double MeanOf(const std::vector<StepLosses>& v, size_t from, size_t to, double StepLosses::*f) {
  if (to <= from) return 0.0;
  double s = 0;
  for (size_t i = from; i < to; ++i) s += v[i].*f;
  return s / static_cast<double>(to - from);
}

absl::StatusOr<FloorTrainResult> Train(const FloorTrainOptions& o) {
  if (absl::Status s = ValidateOptions(o); !s.ok()) return s;
  torch::set_num_threads(o.threads);
  SetBlasThreads(1);
  torch::manual_seed(o.seed);
  const fs::path out(o.out_dir), ckpt = fs::path(o.out_dir) / "checkpoint";
  fs::create_directories(out);
  Rng norm_rng(o.seed ^ 0x5eedull);
  models::FloorNormalization norm = EstimateNormalization(norm_rng, 20000);
  Nets nets(o);
  int start = 0;
  double previous_wall = 0;
  if (o.resume && fs::exists(ckpt / "state.json")) {
    std::ifstream in(ckpt / "state.json");
    const Json state = Json::parse(in, nullptr, false);
    if (state.is_discarded()) return absl::DataLossError("checkpoint state.json is corrupt");
    auto n = models::FloorNormalization::FromJson(state["normalization"]);
    if (!n.ok()) return n.status();
    norm = *n;
    start = state.value("step", 0);
    previous_wall = state.value("wall_seconds", 0.0);
    torch::load(nets.z, (ckpt / "z.pt").string());
    torch::load(nets.p, (ckpt / "p.pt").string());
    torch::load(nets.g, (ckpt / "g.pt").string());
    torch::load(nets.z_opt, (ckpt / "z_opt.pt").string());
    torch::load(nets.p_opt, (ckpt / "p_opt.pt").string());
    torch::load(nets.g_opt, (ckpt / "g_opt.pt").string());
  }
  const int total = std::max(o.zp_steps, o.g_steps);
  std::ofstream log(out / "train_log.csv", start > 0 ? std::ios::app : std::ios::trunc);
  if (start == 0) log << "step,p_loss,z_loss,g_loss,g_nll,g_kl,g_sigma,seconds\n";
  Progress progress(total, o.progress, start);
  std::vector<StepLosses> history;
  const auto t0 = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  const int end = o.stop_after > 0 ? std::min(total, o.stop_after) : total;
  for (int step = start; step < end; ++step) {
    const StepLosses l = TrainStep(o, norm, nets, step);
    history.push_back(l);
    if ((step + 1) % o.log_every == 0 || step + 1 == total) {
      const double sigma = torch::exp(nets.g->log_sigma).mean().item<double>();
      log << step + 1 << "," << l.p << "," << l.z << "," << l.g << "," << l.g_nll << "," << l.g_kl
          << "," << sigma << "," << previous_wall + elapsed() << "\n";
      progress.Update(step + 1, absl::StrCat("P ", absl::SixDigits(l.p), " Z ", absl::SixDigits(l.z),
                                             " G ", absl::SixDigits(l.g)));
    }
    if (o.checkpoint_every > 0 && (step + 1) % o.checkpoint_every == 0 && step + 1 < end) {
      SaveCheckpoint(ckpt, nets, step + 1, previous_wall + elapsed(), norm);
      // A loadable snapshot per checkpoint, so that step counts can be compared by evaluation.
      FloorTrainResult snapshot;
      snapshot.steps = step + 1;
      snapshot.wall_seconds = previous_wall + elapsed();
      const std::string dir = (ckpt / absl::StrCat("bundle_", step + 1)).string();
      if (absl::Status s = WriteFloorBundle(dir, o, norm, snapshot, nets); !s.ok()) return s;
    }
  }
  progress.Finish();
  FloorTrainResult r;
  r.steps = end;
  r.wall_seconds = previous_wall + elapsed();
  const size_t n = history.size(), tail = n > 100 ? n - 100 : 0, head = std::min<size_t>(n, 100);
  r.p_loss = MeanOf(history, tail, n, &StepLosses::p);
  r.z_loss = MeanOf(history, tail, n, &StepLosses::z);
  r.g_loss = MeanOf(history, tail, n, &StepLosses::g);
  r.g_nll = MeanOf(history, tail, n, &StepLosses::g_nll);
  r.g_kl = MeanOf(history, tail, n, &StepLosses::g_kl);
  r.first_p_loss = MeanOf(history, 0, head, &StepLosses::p);
  r.first_z_loss = MeanOf(history, 0, head, &StepLosses::z);
  r.first_g_loss = MeanOf(history, 0, head, &StepLosses::g);
  SaveCheckpoint(ckpt, nets, end, r.wall_seconds, norm);

  if (absl::Status s = WriteFloorBundle(o.out_dir, o, norm, r, nets); !s.ok()) return s;
  return r;
}

}  // namespace

std::string TorchBlasInfo() {
  const std::string config = at::show_config();
  const size_t at = config.find("BLAS_INFO=");
  std::string built = "unknown";
  if (at != std::string::npos) {
    const size_t end = config.find_first_of(", \n", at);
    built = config.substr(at + 10, end == std::string::npos ? std::string::npos : end - at - 10);
  }
  // Debian builds LibTorch against the generic libblas.so.3 interface; which library serves it is
  // chosen by update-alternatives, so look at what is actually mapped into the process.
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (line.find("openblas") != std::string::npos) return absl::StrCat(built, "+openblas");
  }
  return built;
}

void SetBlasThreads(int threads) {
  // OpenBLAS's own pthreads fight torch's OpenMP pool on 2 cores (measured 5x slower); the
  // small matrices here gain nothing from BLAS-level threading.
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
    f(threads);
  }
}

absl::StatusOr<FloorTrainResult> TrainFloorModels(const FloorTrainOptions& options) {
  // Torch reports errors by exception; they stop here and become a status.
  try {
    return Train(options);
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("training failed: ", e.what()));
  }
}

}  // namespace vts::training
