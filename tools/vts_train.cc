// File: vts_train.cc
// vts-train: offline training of the learned observation models into a model bundle.
//   vts-train --domain floor --out models/floor/v1 --seed 1 [--steps N] [--resume] ...
//   vts-train --eval-only --model models/floor/v1 [--eval-episodes 100] [--rule ratio|reference]
// After training, --eval-episodes N runs N seeded episodes with the new bundle (quick_eval.h).
// Run with --help for every flag.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "absl/strings/numbers.h"
#include "core/models/model_loader.h"
#include "core/training/floor_trainer.h"
#include "core/training/lightdark_train_cli.h"
#include "core/training/quick_eval.h"

namespace {

constexpr char kUsage[] = R"(usage: vts-train --domain floor --out DIR [flags]
  --seed S              random seed (default 1)
  --steps N             Z/P and G steps (sets both; default 4000)
  --zp-steps N, --g-steps N
  --batch B             true pairs per Z/P step (64)      --particles K   per pair (16)
  --zp-lr X (1e-3)      --g-lr X (1e-3)                    --g-beta X      KL weight (1)
  --width W             hidden width of every net (256, the spec's)
  --z-joint-width W     hidden width of Z's joint head only (the planner's hot loop)
  --threads T           torch threads (1)                  --checkpoint-every N (1000)
  --no-uniform-negatives  the spec's two negative sets only (see docs/learned-models.md)
  --stop-after N        stop after global step N of the schedule (resume later with --resume)
  --resume              continue from DIR/checkpoint       --quiet         no progress bar
  --eval-episodes N     after training, run N episodes (0)
  --eval-only --model DIR   evaluate an existing bundle (or "oracle") instead of training
  --rule ratio|reference    likelihood rule for evaluation (ratio)
  --eval-threads T      episodes in parallel (1)           --eval-seed S (1)
)";

int Fail(const std::string& message) {
  std::fprintf(stderr, "vts-train: %s\n", message.c_str());
  return 2;
}

template <typename T>
bool Parse(const std::string& s, T& out) {
  if constexpr (std::is_same_v<T, double>) {
    return absl::SimpleAtod(s, &out);
  } else if constexpr (std::is_same_v<T, int>) {
    return absl::SimpleAtoi(s, &out);
  } else {
    return absl::SimpleAtoi(s, &out);
  }
}

int Evaluate(const std::string& model_path, const vts::training::QuickEvalOptions& eval) {
  auto model = vts::models::LoadObservationModel(model_path, "floor");
  if (!model.ok()) return Fail(std::string(model.status().ToString()));
  auto r = vts::training::RunQuickEval(*model, eval);
  if (!r.ok()) return Fail(std::string(r.status().ToString()));
  std::printf(
      "eval model=%s rule=%s episodes=%d success=%.3f (%d) steps(success)=%.1f reward=%.1f "
      "decision_ms mean=%.2f p50=%.2f particle_dist=%.3f\n",
      model_path.c_str(), std::string(vts::belief::LikelihoodRuleName(eval.rule)).c_str(),
      r->episodes, r->success_rate, r->successes, r->mean_steps_success, r->mean_reward,
      r->mean_decision_ms, r->p50_decision_ms, r->mean_particle_distance);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (vts::training::IsLightDarkTrainCommand(argc, argv)) {
    return vts::training::LightDarkTrainMain(argc, argv);
  }
  vts::training::FloorTrainOptions o;
  vts::training::QuickEvalOptions eval;
  std::string domain = "floor", model_path;
  bool eval_only = false;
  int width = 0, z_joint_width = 0;
  std::map<std::string, std::string> values;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg.rfind("--", 0) != 0) return Fail("unexpected argument " + arg);
    arg = arg.substr(2);
    if (arg == "resume") { o.resume = true; continue; }
    if (arg == "quiet") { o.progress = false; continue; }
    if (arg == "eval-only") { eval_only = true; continue; }
    if (arg == "no-uniform-negatives") { o.uniform_negatives = false; continue; }
    std::string value;
    if (const size_t eq = arg.find('='); eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    } else if (i + 1 < argc) {
      value = argv[++i];
    } else {
      return Fail("flag --" + arg + " needs a value");
    }
    bool ok = true;
    if (arg == "domain") domain = value;
    else if (arg == "out") o.out_dir = value;
    else if (arg == "model") model_path = value;
    else if (arg == "seed") ok = absl::SimpleAtoi(value, &o.seed);
    else if (arg == "steps") { ok = Parse(value, o.zp_steps); o.g_steps = o.zp_steps; }
    else if (arg == "zp-steps") ok = Parse(value, o.zp_steps);
    else if (arg == "g-steps") ok = Parse(value, o.g_steps);
    else if (arg == "batch") ok = Parse(value, o.batch);
    else if (arg == "particles") ok = Parse(value, o.particles);
    else if (arg == "zp-lr") ok = Parse(value, o.zp_lr);
    else if (arg == "g-lr") ok = Parse(value, o.g_lr);
    else if (arg == "g-beta") ok = Parse(value, o.g_beta);
    else if (arg == "width") ok = Parse(value, width);
    else if (arg == "z-joint-width") ok = Parse(value, z_joint_width);
    else if (arg == "threads") ok = Parse(value, o.threads);
    else if (arg == "checkpoint-every") ok = Parse(value, o.checkpoint_every);
    else if (arg == "stop-after") ok = Parse(value, o.stop_after);
    else if (arg == "eval-episodes") ok = Parse(value, eval.episodes);
    else if (arg == "eval-threads") ok = Parse(value, eval.threads);
    else if (arg == "eval-seed") ok = absl::SimpleAtoi(value, &eval.seed);
    else if (arg == "rule") {
      auto rule = vts::belief::ParseLikelihoodRule(value);
      if (!rule.ok()) return Fail(std::string(rule.status().message()));
      eval.rule = *rule;
    } else {
      return Fail("unknown flag --" + arg + " (see --help)");
    }
    if (!ok) return Fail("bad value '" + value + "' for --" + arg);
  }
  if (domain != "floor") return Fail("only --domain floor is supported so far");
  if (eval_only) {
    if (model_path.empty()) return Fail("--eval-only needs --model DIR");
    return Evaluate(model_path, eval);
  }
  if (width > 0) o.arch = vts::models::FloorArchitecture::WithHiddenWidth(width);
  if (z_joint_width > 0) {
    for (size_t i = 1; i + 1 < o.arch.z_joint.size(); ++i) o.arch.z_joint[i] = z_joint_width;
  }
  const std::string blas = vts::training::TorchBlasInfo();
  if (blas.find("openblas") == std::string::npos) {
    std::fprintf(stderr, "vts-train: WARNING: LibTorch BLAS is '%s', not OpenBLAS; training will "
                 "be slow\n", blas.c_str());
  }
  auto r = vts::training::TrainFloorModels(o);
  if (!r.ok()) return Fail(std::string(r.status().ToString()));
  std::printf("trained %d steps in %.1f s: P %.4f Z %.4f G %.4f (nll %.4f kl %.4f) -> %s\n",
              r->steps, r->wall_seconds, r->p_loss, r->z_loss, r->g_loss, r->g_nll, r->g_kl,
              o.out_dir.c_str());
  if (eval.episodes > 0 && std::string(argv[0]).size() > 0) {
    bool asked = false;
    for (int i = 1; i < argc; ++i) asked |= std::string(argv[i]).rfind("--eval-episodes", 0) == 0;
    if (asked) return Evaluate(o.out_dir, eval);
  }
  return 0;
}
