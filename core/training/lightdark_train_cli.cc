// File: lightdark_train_cli.cc
// Flags of `vts-train --domain lightdark` (see kUsage) mapped onto LightDarkTrainOptions.
#include "core/training/lightdark_train_cli.h"

#include <cstdio>
#include <string>

#include "absl/strings/numbers.h"
#include "core/training/floor_trainer.h"
#include "core/training/lightdark_trainer.h"

namespace vts::training {
namespace {

constexpr char kUsage[] = R"(usage: vts-train --domain lightdark --out DIR [flags]
  --seed S            random seed (1)
  --steps N           Z/P steps; G gets 2N/3 (default 3000 → G 2000)
  --zp-steps N, --g-steps N
  --batch B (64)      --particles K (16)      --zp-lr X (1e-3)   --g-lr X (1e-3)  --g-beta X (1)
  --pool N (16384)    --refresh N (16)        pre-rendered images, re-rendered per step
  --uniform-negatives X (1)     share of perturbed negatives moved to uniform free positions
  --proposal-negatives X (0)    weight of P's proposals among Z's negatives
                                (the spec's objective: --uniform-negatives 0 --proposal-negatives 0.5)
  --wrong-heading X (0.25)   share of negatives given a wrong heading
  --arch slim|reference   network sizes (slim; reference = the spec's GPU sizes)
  --threads T (1)     --checkpoint-every N (1000)   --quiet
  --stop-after N      stop (checkpoint + bundle) after global step N; continue with --resume
  --resume            continue exactly from DIR/checkpoint (same options required; fresh if none)
)";

int Fail(const std::string& message) {
  std::fprintf(stderr, "vts-train: %s\n", message.c_str());
  return 2;
}

}  // namespace

bool IsLightDarkTrainCommand(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--domain=lightdark") return true;
    if (a == "--domain" && i + 1 < argc && std::string(argv[i + 1]) == "lightdark") return true;
  }
  return false;
}

int LightDarkTrainMain(int argc, char** argv) {
  LightDarkTrainOptions o;
  bool g_set = false;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg.rfind("--", 0) != 0) return Fail("unexpected argument " + arg);
    arg = arg.substr(2);
    if (arg == "quiet") { o.progress = false; continue; }
    if (arg == "resume") { o.resume = true; continue; }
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
    if (arg == "domain") ok = value == "lightdark";
    else if (arg == "out") o.out_dir = value;
    else if (arg == "seed") ok = absl::SimpleAtoi(value, &o.seed);
    else if (arg == "steps") {
      ok = absl::SimpleAtoi(value, &o.zp_steps);
      if (!g_set) o.g_steps = o.zp_steps * 2 / 3;
    } else if (arg == "zp-steps") ok = absl::SimpleAtoi(value, &o.zp_steps);
    else if (arg == "g-steps") { ok = absl::SimpleAtoi(value, &o.g_steps); g_set = true; }
    else if (arg == "batch") ok = absl::SimpleAtoi(value, &o.batch);
    else if (arg == "particles") ok = absl::SimpleAtoi(value, &o.particles);
    else if (arg == "zp-lr") ok = absl::SimpleAtod(value, &o.zp_lr);
    else if (arg == "g-lr") ok = absl::SimpleAtod(value, &o.g_lr);
    else if (arg == "g-beta") ok = absl::SimpleAtod(value, &o.g_beta);
    else if (arg == "uniform-negatives") ok = absl::SimpleAtod(value, &o.uniform_negatives);
    else if (arg == "proposal-negatives") ok = absl::SimpleAtod(value, &o.proposal_negatives);
    else if (arg == "wrong-heading") ok = absl::SimpleAtod(value, &o.wrong_heading);
    else if (arg == "pool") ok = absl::SimpleAtoi(value, &o.pool);
    else if (arg == "refresh") ok = absl::SimpleAtoi(value, &o.refresh);
    else if (arg == "threads") ok = absl::SimpleAtoi(value, &o.threads);
    else if (arg == "checkpoint-every") ok = absl::SimpleAtoi(value, &o.checkpoint_every);
    else if (arg == "stop-after") ok = absl::SimpleAtoi(value, &o.stop_after);
    else if (arg == "arch") {
      if (value == "reference") o.arch = models::LightDarkArchitecture::Reference();
      else ok = value == "slim";
    } else {
      return Fail("unknown flag --" + arg + " (see --domain lightdark --help)");
    }
    if (!ok) return Fail("bad value '" + value + "' for --" + arg);
  }
  auto r = TrainLightDarkModels(o);
  if (!r.ok()) return Fail(std::string(r.status().ToString()));
  std::printf("trained %d steps in %.1f s: P %.4f Z %.4f heading %.4f G %.4f (nll %.4f kl %.4f) -> %s\n",
              r->steps, r->wall_seconds, r->p_loss, r->z_loss, r->heading_loss, r->g_loss, r->g_nll,
              r->g_kl, o.out_dir.c_str());
  return 0;
}

}  // namespace vts::training
