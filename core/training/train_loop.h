// File: train_loop.h
// RunTraining: the one training loop of vts-train. A domain plugs in a TrainingTask (its networks,
// data and one step function); the loop owns everything around the steps: the per-step Rng (a pure
// function of seed and step, which is what makes a resumed run exact), resumable checkpoints
// (modules, optimizers, loss history and the options that shape the trajectory, refused when they
// differ), loadable bundle snapshots, the final bundle and its manifest, train_log.csv, loss
// summaries and the progress bar. Torch-free header: tasks hide their modules behind it.
//
// Output folder: manifest.json + weights.bin (the bundle), train_log.csv, checkpoint/state.json
// with the modules and optimizers beside it, checkpoint/bundle_<step>/ snapshots.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"
#include "core/domain/world_spec.h"
#include "core/models/bundle.h"
#include "core/util/rng.h"

namespace vts::training {

// What shapes the run around the steps. Only `seed` changes the trajectory; the rest may differ
// between a run and its resumption.
struct TrainLoopOptions {
  std::string out_dir;  // the bundle folder, e.g. models/floor/<version>
  uint64_t seed = 1;
  int threads = 1;              // torch intra-op threads (2 measured 5x slower on 2 cores)
  int checkpoint_every = 1000;  // checkpoints and bundle snapshots (0: only at the end)
  int log_every = 10;           // train_log.csv rows
  bool resume = false;          // continue from out_dir/checkpoint (fresh start if there is none)
  int stop_after = 0;           // > 0: stop (checkpoint + bundle) after this global step
  bool progress = true;         // progress bar on stderr
};

// The losses of one step, in TrainingTask::loss_names() order; nullopt for a part of the model
// that this step did not train.
using StepLosses = std::vector<std::optional<double>>;

class TrainingTask {
 public:
  virtual ~TrainingTask() = default;

  // Names of the losses a step reports ("p_loss", …): CSV columns and summary keys.
  virtual std::vector<std::string> loss_names() const = 0;
  // Steps of the whole schedule.
  virtual int total_steps() const = 0;
  // Trains step `step` with that step's own generator.
  virtual StepLosses Step(int step, Rng& rng) = 0;
  // Brings the task's data (not its weights) to where it is after `steps` steps; called on
  // resume. Each step's generator is StepRng(seed, s), fresh.
  virtual void FastForward(int steps, uint64_t seed) {}
  // Extra train_log.csv columns after the losses, and their values at `step`.
  virtual std::vector<std::string> log_columns() const { return {}; }
  virtual std::vector<std::string> LogValues(int step) const { return {}; }

  // The normalization constants of the bundle; a checkpoint resumes only with equal ones.
  virtual nlohmann::json normalization() const = 0;
  // Modules and optimizers into / from a checkpoint folder. Torch errors throw.
  virtual void SaveState(const std::string& dir) = 0;
  virtual void LoadState(const std::string& dir) = 0;
  // The inference tensors of the bundle, under its names.
  virtual models::TensorMap ExportTensors() = 0;
};

// What the manifest says about the task besides the weights.
struct TrainingSetup {
  std::string domain;           // manifest "domain"; the bundle is named <domain>/<folder name>
  nlohmann::json architecture;  // manifest "architecture"
  // Every option that shapes the trajectory except the seed and the architecture (which the
  // loop adds); written to the manifest's "training" and compared on resume.
  nlohmann::json options;
  // The manifest's "agent_defaults" (core/agent/tuned_options.h): the planner and filter values
  // the domain's models are served with; null writes none.
  nlohmann::json agent_defaults;
  // A world file's models: every bundle written (snapshots too) carries the world
  // (models::WriteBundleWorld); null for the built-in domains.
  std::shared_ptr<const domain::WorldSpec> world;
};

struct LossSummary {
  double first = 0, last = 0;  // means over the first / last 100 steps that computed the loss
};

struct TrainResult {
  int steps = 0;
  double wall_seconds = 0;
  std::map<std::string, LossSummary> losses;  // by loss name

  double First(const std::string& loss) const;  // 0 for a loss never computed
  double Last(const std::string& loss) const;
};

// The per-step generator of the loop.
Rng StepRng(uint64_t seed, int step);

// Validates `loop`, reads the checkpoint when resuming (refusing one trained with other options
// before `make_task` builds anything expensive), seeds torch, builds the task and trains it to
// the end of its schedule or `stop_after`. INVALID_ARGUMENT for bad options or a checkpoint of
// other options, FAILED_PRECONDITION when the task's normalization differs from the
// checkpoint's, DATA_LOSS for a corrupt checkpoint, INTERNAL for torch or file errors.
absl::StatusOr<TrainResult> RunTraining(
    const TrainLoopOptions& loop, const TrainingSetup& setup,
    absl::FunctionRef<std::unique_ptr<TrainingTask>()> make_task);

}  // namespace vts::training
