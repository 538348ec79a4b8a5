// File: vts_train.cc
// vts-train: offline training of the learned observation models into a model bundle.
//   vts-train --domain floor --out models/floor/v2 [--steps N] [--stop_after N] [--resume] ...
//   vts-train --domain lightdark --out models/lightdark/v4 [--arch reference] ...
//   vts-train --world worlds/two_rooms.json --out models/two_rooms/v1 [--steps N] ...
//   vts-train --world worlds/two_rooms.json --check
//   vts-train --eval_only --model_dir models/floor/v1 [--eval_episodes 100] [--rule ratio|...]
// After a Floor or world training, --eval_episodes N runs N seeded episodes with the new bundle
// (core/training/quick_eval.h). Flags that apply to one domain are refused for the others. Exit
// code 1: the world file is refused (its JSON path and rule on stderr); 2: any other error.
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/domain/world.h"
#include "core/domain/world_spec.h"
#include "core/models/model_loader.h"
#include "core/models/world_analytic_model.h"
#include "core/models/world_bundle.h"
#include "core/training/floor_trainer.h"
#include "core/training/lightdark_trainer.h"
#include "core/training/quick_eval.h"
#include "core/training/torch_runtime.h"
#include "core/training/world_trainer.h"
#include "core/util/command_line.h"
#include "core/util/status_macros.h"

ABSL_FLAG(std::string, domain, "", "floor (the default without --world) or lightdark");
ABSL_FLAG(std::string, world, "",
          "a vts.world/v1 file: train its models (docs/worlds.md) instead of --domain's");
ABSL_FLAG(bool, check, false,
          "with --world: validate the file, print a one-line summary and exit (1 when refused)");
ABSL_FLAG(std::optional<double>, p_energy, std::nullopt,
          "world: weight of the energy score of P's proposals in P's loss (default 0)");
ABSL_FLAG(std::optional<double>, lr_final, std::nullopt,
          "world: cosine learning-rate decay to this fraction of the rate (default 1: constant)");
ABSL_FLAG(std::optional<double>, region_share, std::nullopt,
          "world: share of the training states drawn in the sensor's noise regions (default 0.25)");
ABSL_FLAG(std::string, out, "", "bundle folder to write, e.g. models/floor/v2 (required to train)");
ABSL_FLAG(uint64_t, seed, 1, "random seed: same seed, same weights");
ABSL_FLAG(std::optional<int>, steps, std::nullopt,
          "Z/P steps; G gets as many (floor, world) or two thirds as many (lightdark). Defaults: "
          "floor 4000 + 4000 interleaved, lightdark 3000 + 2000 after each other, a range world "
          "4000 + 4000 and an image world 3000 + 3000 interleaved");
ABSL_FLAG(std::optional<int>, zp_steps, std::nullopt, "Z/P steps (overrides --steps)");
ABSL_FLAG(std::optional<int>, g_steps, std::nullopt, "G steps (overrides --steps)");
ABSL_FLAG(int, batch, 64, "true pairs per Z/P step");
ABSL_FLAG(int, particles, 16, "K perturbed particles (and proposals) per pair");
ABSL_FLAG(double, zp_lr, 1e-3, "Adam learning rate of Z and P");
ABSL_FLAG(double, g_lr, 1e-3, "Adam learning rate of G");
ABSL_FLAG(double, g_beta, 1.0, "weight of G's KL term");
ABSL_FLAG(double, uniform_negatives, 1.0,
          "uniform negatives for Z (docs/method.md §5): floor 1 adds a uniform set, 0 keeps the "
          "spec's two sets; lightdark: the share of perturbed negatives moved to uniform free "
          "states (the spec's objective: 0 with --proposal_negatives 0.5)");
ABSL_FLAG(std::optional<double>, proposal_negatives, std::nullopt,
          "lightdark: weight of P's proposals among Z's negatives (default 0)");
ABSL_FLAG(std::optional<double>, wrong_heading, std::nullopt,
          "lightdark: share of negatives given a wrong heading (default 0.25)");
ABSL_FLAG(std::optional<int>, pool, std::nullopt,
          "lightdark: pre-rendered clean images (default 16384)");
ABSL_FLAG(std::optional<int>, refresh, std::nullopt,
          "lightdark: pool entries re-rendered per step (default 16)");
ABSL_FLAG(std::optional<std::string>, arch, std::nullopt,
          "lightdark: network sizes, slim (default) or reference (the spec's GPU sizes)");
ABSL_FLAG(std::optional<int>, width, std::nullopt,
          "floor, world: hidden width of every net (default 256, the spec's)");
ABSL_FLAG(std::optional<int>, z_joint_width, std::nullopt,
          "floor: hidden width of Z's joint head only (the planner's hot loop)");
ABSL_FLAG(int, threads, 1, "torch intra-op threads (2 measured 5x slower on 2 cores)");
ABSL_FLAG(int, checkpoint_every, 1000,
          "steps between checkpoints and bundle snapshots (0: only at the end)");
ABSL_FLAG(int, log_every, 10, "steps between train_log.csv rows");
ABSL_FLAG(int, stop_after, 0,
          "stop (checkpoint + bundle) after this global step; continue later with --resume");
ABSL_FLAG(bool, resume, false,
          "continue exactly from OUT/checkpoint (same options required; fresh if there is none)");
ABSL_FLAG(bool, progress, true, "progress bar on stderr (when it is a terminal)");
ABSL_FLAG(bool, eval_only, false, "evaluate --model_dir instead of training (floor, world)");
ABSL_FLAG(std::string, model_dir, "",
          "with --eval_only: a Floor or world bundle folder, or \"oracle\" (Floor's) or "
          "\"analytic\" (--world's analytic model)");
ABSL_FLAG(std::optional<int>, eval_episodes, std::nullopt,
          "floor, world: seeded episodes to run with the bundle after training (with --eval_only: "
          "50 unless set)");
ABSL_FLAG(int, eval_threads, 1, "episodes run in parallel by the evaluation");
ABSL_FLAG(uint64_t, eval_seed, 1, "seed of the evaluation episodes");
ABSL_FLAG(std::string, rule, "ratio", "likelihood rule of the evaluation: ratio or reference");

namespace vts::training {
namespace {

// A domain-specific flag given for the other domain is a mistake, not something to ignore.
template <typename T>
absl::Status RefuseFor(const char* context, const absl::Flag<std::optional<T>>& flag,
                       const char* name) {
  if (!absl::GetFlag(flag).has_value()) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat("--", name, " does not apply to ", context));
}

TrainLoopOptions LoopFromFlags() {
  TrainLoopOptions loop;
  loop.out_dir = absl::GetFlag(FLAGS_out);
  loop.seed = absl::GetFlag(FLAGS_seed);
  loop.threads = absl::GetFlag(FLAGS_threads);
  loop.checkpoint_every = absl::GetFlag(FLAGS_checkpoint_every);
  loop.log_every = absl::GetFlag(FLAGS_log_every);
  loop.resume = absl::GetFlag(FLAGS_resume);
  loop.stop_after = absl::GetFlag(FLAGS_stop_after);
  loop.progress = absl::GetFlag(FLAGS_progress);
  return loop;
}

// The options every domain shares, with the domain's own step rule for --steps.
template <typename Options>
void SharedFromFlags(Options& o, int g_steps_per_zp_step_num, int g_steps_per_zp_step_den) {
  o.loop = LoopFromFlags();
  if (const std::optional<int> steps = absl::GetFlag(FLAGS_steps)) {
    o.zp_steps = *steps;
    o.g_steps = *steps * g_steps_per_zp_step_num / g_steps_per_zp_step_den;
  }
  if (const std::optional<int> n = absl::GetFlag(FLAGS_zp_steps)) o.zp_steps = *n;
  if (const std::optional<int> n = absl::GetFlag(FLAGS_g_steps)) o.g_steps = *n;
  o.batch = absl::GetFlag(FLAGS_batch);
  o.particles = absl::GetFlag(FLAGS_particles);
  o.zp_lr = absl::GetFlag(FLAGS_zp_lr);
  o.g_lr = absl::GetFlag(FLAGS_g_lr);
  o.g_beta = absl::GetFlag(FLAGS_g_beta);
}

// --uniform_negatives where it adds a set of uniform negatives (1) or none (0).
absl::StatusOr<bool> UniformSetFromFlags(const char* context) {
  const double uniform = absl::GetFlag(FLAGS_uniform_negatives);
  if (uniform != 0.0 && uniform != 1.0) {
    return absl::InvalidArgumentError(absl::StrCat("--uniform_negatives ", context,
                                                   " is 0 or 1 (a uniform set or none), not ",
                                                   uniform));
  }
  return uniform == 1.0;
}

absl::StatusOr<FloorTrainOptions> FloorFromFlags() {
  VTS_RETURN_IF_ERROR(RefuseFor("--domain floor", FLAGS_proposal_negatives, "proposal_negatives"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain floor", FLAGS_wrong_heading, "wrong_heading"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain floor", FLAGS_pool, "pool"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain floor", FLAGS_refresh, "refresh"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain floor", FLAGS_arch, "arch"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain floor", FLAGS_region_share, "region_share"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain floor", FLAGS_p_energy, "p_energy"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain floor", FLAGS_lr_final, "lr_final"));
  FloorTrainOptions o;
  SharedFromFlags(o, 1, 1);
  VTS_ASSIGN_OR_RETURN(o.uniform_negatives, UniformSetFromFlags("for --domain floor"));
  if (const std::optional<int> width = absl::GetFlag(FLAGS_width)) {
    o.arch = models::FloorArchitecture::WithHiddenWidth(*width);
  }
  if (const std::optional<int> width = absl::GetFlag(FLAGS_z_joint_width)) {
    for (size_t i = 1; i + 1 < o.arch.z_joint.size(); ++i) o.arch.z_joint[i] = *width;
  }
  return o;
}

absl::StatusOr<LightDarkTrainOptions> LightDarkFromFlags() {
  VTS_RETURN_IF_ERROR(RefuseFor("--domain lightdark", FLAGS_width, "width"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain lightdark", FLAGS_z_joint_width, "z_joint_width"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain lightdark", FLAGS_region_share, "region_share"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain lightdark", FLAGS_p_energy, "p_energy"));
  VTS_RETURN_IF_ERROR(RefuseFor("--domain lightdark", FLAGS_lr_final, "lr_final"));
  if (absl::GetFlag(FLAGS_eval_episodes).has_value()) {
    return absl::InvalidArgumentError(
        "--eval_episodes evaluates Floor bundles; evaluate a lightdark bundle with vts-eval");
  }
  LightDarkTrainOptions o;
  SharedFromFlags(o, 2, 3);
  o.uniform_negatives = absl::GetFlag(FLAGS_uniform_negatives);
  if (const auto v = absl::GetFlag(FLAGS_proposal_negatives)) o.proposal_negatives = *v;
  if (const auto v = absl::GetFlag(FLAGS_wrong_heading)) o.wrong_heading = *v;
  if (const auto v = absl::GetFlag(FLAGS_pool)) o.pool = *v;
  if (const auto v = absl::GetFlag(FLAGS_refresh)) o.refresh = *v;
  if (const auto arch = absl::GetFlag(FLAGS_arch)) {
    if (*arch == "reference") {
      o.arch = models::LightDarkArchitecture::Reference();
    } else if (*arch != "slim") {
      return absl::InvalidArgumentError(
          absl::StrCat("--arch is slim or reference, not '", arch->substr(0, 40), "'"));
    }
  }
  return o;
}

void PrintResult(const TrainResult& r, const std::string& out) {
  std::string losses;
  for (const auto& [name, summary] : r.losses)
    absl::StrAppend(&losses, " ", name, " ", summary.last);
  std::printf("trained %d steps in %.1f s:%s -> %s\n", r.steps, r.wall_seconds, losses.c_str(),
              out.c_str());
}

// Set when the world file is refused: the exit code is then 1, as --check documents.
bool world_refused = false;

absl::Status WorldRefusal(absl::Status status) {
  world_refused = true;
  return status;
}

// The --world file, checked by the format (ParseWorldSpec) and by the domain (its start area and
// goals: World::Create).
absl::StatusOr<std::shared_ptr<const domain::WorldSpec>> LoadWorld(const std::string& file) {
  absl::StatusOr<domain::WorldSpec> spec = domain::LoadWorldFile(file);
  if (!spec.ok()) return WorldRefusal(spec.status());
  auto world = std::make_shared<const domain::WorldSpec>(*std::move(spec));
  if (absl::StatusOr<std::unique_ptr<domain::World>> d = domain::World::Create(world); !d.ok()) {
    return WorldRefusal(
        absl::InvalidArgumentError(absl::StrCat(file, ": ", d.status().message())));
  }
  return world;
}

std::string Count(size_t n, const char* what) {
  return absl::StrCat(n, " ", what, n == 1 ? "" : "s");
}

// "two_rooms: 2x1 m, 2 walls, 1 goal, 1 trap, 8 actions, range sensor 8 beams".
std::string WorldSummary(const domain::WorldSpec& w) {
  const std::string sensor =
      w.sensor == domain::SensorType::kRange
          ? absl::StrCat("range sensor ", Count(w.range.angles.size(), "beam"))
          : absl::StrCat("image sensor ", w.image.pixels, "x", w.image.pixels, " px of ",
                         w.image.map, " (", w.image.map_width, "x", w.image.map_height, ")");
  return absl::StrCat(w.name, ": ", absl::SixDigits(w.bounds.width()), "x",
                      absl::SixDigits(w.bounds.height()), " m, ", Count(w.walls.size(), "wall"),
                      ", ", Count(w.goals.size(), "goal"), ", ", Count(w.traps.size(), "trap"),
                      ", ", Count(w.actions.size(), "action"), ", ", sensor);
}

// `model_path` in Floor Positioning, or in `world` (null: the world the bundle carries, if any).
absl::Status Evaluate(const std::string& model_path,
                      std::shared_ptr<const domain::WorldSpec> world = nullptr) {
  QuickEvalOptions options;
  options.episodes = absl::GetFlag(FLAGS_eval_episodes).value_or(options.episodes);
  options.threads = absl::GetFlag(FLAGS_eval_threads);
  options.seed = absl::GetFlag(FLAGS_eval_seed);
  VTS_ASSIGN_OR_RETURN(options.rule, belief::ParseLikelihoodRule(absl::GetFlag(FLAGS_rule)));
  std::shared_ptr<const models::ObservationModel> model;
  if (model_path == "analytic") {
    if (world == nullptr) return absl::InvalidArgumentError("--model_dir analytic needs --world");
    model = std::make_shared<models::WorldAnalyticModel>(world, world->name + "/analytic");
  } else {
    const bool bundle_world = world == nullptr && model_path != "oracle";
    // The expected domain: the world's, else Floor's oracle, else whatever the bundle says.
    const std::string expected =
        world != nullptr ? world->name : (model_path == "oracle" ? "floor" : "");
    VTS_ASSIGN_OR_RETURN(models::LoadedModel loaded, models::LoadModel(model_path, expected));
    if (world != nullptr && loaded.world != nullptr &&
        domain::WorldDigest(*loaded.world) != domain::WorldDigest(*world)) {
      return absl::InvalidArgumentError(absl::StrCat(
          model_path, " was trained on another version of world '", world->name, "'"));
    }
    if (bundle_world) world = loaded.world;
    if (world == nullptr && loaded.model->specs().domain != "floor") {
      return absl::InvalidArgumentError(absl::StrCat(
          "--eval_only evaluates Floor and world bundles, not ", loaded.model->specs().domain));
    }
    if (world != nullptr) options.agent_defaults = loaded.agent_defaults;
    model = loaded.model;
  }
  if (world != nullptr) {
    VTS_ASSIGN_OR_RETURN(options.domain, domain::World::Create(world));
  }
  VTS_ASSIGN_OR_RETURN(const eval::Summary r, RunQuickEval(model, options));
  std::printf(
      "eval model=%s rule=%s episodes=%d success=%.3f (%d) steps(success)=%.1f reward=%.1f "
      "traps=%.3f decision_ms mean=%.2f p50=%.2f particle_dist=%.3f\n",
      model_path.c_str(), std::string(belief::LikelihoodRuleName(options.rule)).c_str(), r.episodes,
      r.success_rate, r.successes, r.steps.mean, r.reward_all.mean, r.trap_entries_mean,
      r.plan_ms_all.mean, r.plan_ms_p50, r.particle_dist_all.mean);
  return absl::OkStatus();
}

// Flags that only Floor or Light-Dark read, refused with --world.
absl::Status RefuseDomainFlagsForWorld() {
  if (!absl::GetFlag(FLAGS_domain).empty()) {
    return absl::InvalidArgumentError("--domain does not apply with --world (the file is the domain)");
  }
  VTS_RETURN_IF_ERROR(RefuseFor("--world", FLAGS_proposal_negatives, "proposal_negatives"));
  VTS_RETURN_IF_ERROR(RefuseFor("--world", FLAGS_wrong_heading, "wrong_heading"));
  VTS_RETURN_IF_ERROR(RefuseFor("--world", FLAGS_pool, "pool"));
  VTS_RETURN_IF_ERROR(RefuseFor("--world", FLAGS_refresh, "refresh"));
  VTS_RETURN_IF_ERROR(RefuseFor("--world", FLAGS_arch, "arch"));
  VTS_RETURN_IF_ERROR(RefuseFor("--world", FLAGS_z_joint_width, "z_joint_width"));
  return absl::OkStatus();
}

absl::StatusOr<WorldTrainOptions> WorldFromFlags(std::shared_ptr<const domain::WorldSpec> world) {
  WorldTrainOptions o = DefaultWorldTrainOptions(world);
  SharedFromFlags(o, 1, 1);
  VTS_ASSIGN_OR_RETURN(o.uniform_negatives, UniformSetFromFlags("with --world"));
  if (const auto v = absl::GetFlag(FLAGS_region_share)) o.region_share = *v;
  if (const auto v = absl::GetFlag(FLAGS_p_energy)) o.p_energy = *v;
  if (const auto v = absl::GetFlag(FLAGS_lr_final)) o.lr_final = *v;
  if (const std::optional<int> width = absl::GetFlag(FLAGS_width)) {
    o.arch = models::WorldArchitecture::ForWorld(*world, *width);
  }
  return o;
}

absl::Status WorldMain(const std::string& file) {
  VTS_RETURN_IF_ERROR(RefuseDomainFlagsForWorld());
  VTS_ASSIGN_OR_RETURN(std::shared_ptr<const domain::WorldSpec> world, LoadWorld(file));
  if (absl::GetFlag(FLAGS_check)) {
    std::printf("%s; OK\n", WorldSummary(*world).c_str());
    return absl::OkStatus();
  }
  if (absl::GetFlag(FLAGS_eval_only)) {
    if (absl::GetFlag(FLAGS_model_dir).empty()) {
      return absl::InvalidArgumentError("--eval_only needs --model_dir DIR (or analytic)");
    }
    return Evaluate(absl::GetFlag(FLAGS_model_dir), world);
  }
  VTS_ASSIGN_OR_RETURN(const WorldTrainOptions o, WorldFromFlags(world));
  std::fprintf(stderr, "vts-train: %s; %d + %d steps\n", WorldSummary(*world).c_str(), o.zp_steps,
               o.g_steps);
  VTS_ASSIGN_OR_RETURN(const TrainResult r, TrainWorldModels(o));
  PrintResult(r, o.loop.out_dir);
  if (absl::GetFlag(FLAGS_eval_episodes).has_value()) return Evaluate(o.loop.out_dir, world);
  return absl::OkStatus();
}

absl::Status Main() {
  if (const std::string world = absl::GetFlag(FLAGS_world); !world.empty()) {
    return WorldMain(world);
  }
  if (absl::GetFlag(FLAGS_check)) return absl::InvalidArgumentError("--check needs --world FILE");
  if (absl::GetFlag(FLAGS_eval_only)) {
    if (absl::GetFlag(FLAGS_model_dir).empty()) {
      return absl::InvalidArgumentError("--eval_only needs --model_dir DIR (or oracle)");
    }
    return Evaluate(absl::GetFlag(FLAGS_model_dir));
  }
  const std::string blas = TorchBlasInfo();
  if (!absl::StrContains(blas, "openblas")) {
    std::fprintf(stderr,
                 "vts-train: WARNING: LibTorch BLAS is '%s', not OpenBLAS; training will "
                 "be slow\n",
                 blas.c_str());
  }
  const std::string domain =
      absl::GetFlag(FLAGS_domain).empty() ? "floor" : absl::GetFlag(FLAGS_domain);
  if (domain == "floor") {
    VTS_ASSIGN_OR_RETURN(const FloorTrainOptions o, FloorFromFlags());
    VTS_ASSIGN_OR_RETURN(const TrainResult r, TrainFloorModels(o));
    PrintResult(r, o.loop.out_dir);
    if (absl::GetFlag(FLAGS_eval_episodes).has_value()) return Evaluate(o.loop.out_dir);
    return absl::OkStatus();
  }
  if (domain == "lightdark") {
    VTS_ASSIGN_OR_RETURN(const LightDarkTrainOptions o, LightDarkFromFlags());
    VTS_ASSIGN_OR_RETURN(const TrainResult r, TrainLightDarkModels(o));
    PrintResult(r, o.loop.out_dir);
    return absl::OkStatus();
  }
  return absl::InvalidArgumentError(
      absl::StrCat("--domain is floor or lightdark, not '", domain.substr(0, 40), "'"));
}

}  // namespace
}  // namespace vts::training

int main(int argc, char** argv) {
  const std::vector<char*> rest = vts::ParseCommandLine(
      argc, argv, "offline training of learned observation models into a bundle");
  if (rest.size() > 1) {
    std::fprintf(stderr, "vts-train: unexpected argument '%s'\n", rest[1]);
    return 2;
  }
  const absl::Status st = vts::training::Main();
  if (!st.ok()) {
    if (vts::training::world_refused) {
      std::fprintf(stderr, "vts-train: %s\n", std::string(st.message()).c_str());
      return 1;
    }
    std::fprintf(stderr, "vts-train: %s\n", st.ToString().c_str());
    return 2;
  }
  return 0;
}
