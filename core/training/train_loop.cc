// File: train_loop.cc
// Checkpoint protocol: state.json is removed first and written last (through a rename), so a kill
// mid-save leaves no state.json — a fresh start — rather than one describing other weights than
// the .pt files beside it. The loss history travels in state.json so that a resumed run reports
// the same summaries as a straight one; the data's state is not stored but replayed by the task
// (FastForward), and equal normalization constants confirm the replay.
#include "core/training/train_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "core/models/world_bundle.h"
#include "core/training/torch_runtime.h"
#include "core/util/progress_bar.h"
#include "core/util/status_macros.h"

#ifndef VTS_GIT_VERSION
#define VTS_GIT_VERSION "unknown"
#endif

namespace vts::training {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// Each loss's values over the steps that computed it, in loss_names() order.
using LossHistory = std::vector<std::vector<double>>;

struct RunState {
  int step = 0;
  double wall_seconds = 0;
  LossHistory history;
};

absl::Status ValidateLoop(const TrainLoopOptions& o) {
  if (o.out_dir.empty()) return absl::InvalidArgumentError("--out is required");
  if (o.threads < 1) {
    return absl::InvalidArgumentError(absl::StrCat("--threads must be ≥ 1, not ", o.threads));
  }
  if (o.checkpoint_every < 0 || o.stop_after < 0) {
    return absl::InvalidArgumentError("--checkpoint_every and --stop_after must be ≥ 0");
  }
  if (o.log_every < 1) {
    return absl::InvalidArgumentError(absl::StrCat("--log_every must be ≥ 1, not ", o.log_every));
  }
  return absl::OkStatus();
}

Json Trajectory(const TrainingSetup& setup, uint64_t seed) {
  Json t = setup.options;
  t["seed"] = seed;
  t["architecture"] = setup.architecture;
  return t;
}

// Parses state.json and refuses a checkpoint trained with other options, naming the first that
// differs.
absl::StatusOr<Json> ReadCheckpointState(const fs::path& dir, const Json& trajectory) {
  const fs::path file = dir / "state.json";
  std::ifstream in(file);
  const Json state = Json::parse(in, nullptr, false);
  if (state.is_discarded() || !state.is_object() || !state.contains("options") ||
      !state["options"].is_object() || !state.contains("step") ||
      !state["step"].is_number_integer()) {
    return absl::DataLossError(absl::StrCat(file.string(), " is corrupt"));
  }
  const Json& saved = state["options"];
  for (auto it = trajectory.begin(); it != trajectory.end(); ++it) {
    const auto was = saved.find(it.key());
    if (was != saved.end() && *was == it.value()) continue;
    if (!it.value().is_primitive()) {  // the architecture: too long to print
      return absl::InvalidArgumentError(
          absl::StrCat("cannot resume: this run's ", it.key(), " differs from the checkpoint's"));
    }
    return absl::InvalidArgumentError(
        absl::StrCat("cannot resume: the checkpoint was trained with ", it.key(), " = ",
                     was == saved.end() ? "(unset)" : was->dump(), ", this run has ", it.key(),
                     " = ", it.value().dump()));
  }
  return state;
}

Json HistoryToJson(const std::vector<std::string>& names, const LossHistory& history) {
  Json j = Json::object();
  for (size_t k = 0; k < names.size(); ++k) j[names[k]] = history[k];
  return j;
}

LossHistory HistoryFromJson(const std::vector<std::string>& names, const Json& j) {
  LossHistory history(names.size());
  for (size_t k = 0; k < names.size(); ++k) {
    if (!j.is_object() || !j.contains(names[k]) || !j[names[k]].is_array()) continue;
    // JSON writes a NaN or infinite loss as null; read it back as NaN rather than fail.
    for (const Json& v : j[names[k]]) {
      history[k].push_back(v.is_number() ? v.get<double>() : std::nan(""));
    }
  }
  return history;
}

absl::Status SaveCheckpoint(const fs::path& dir, const Json& trajectory, const RunState& run,
                            TrainingTask& task) {
  fs::create_directories(dir);
  fs::remove(dir / "state.json");
  task.SaveState(dir.string());
  const Json state{{"step", run.step},
                   {"wall_seconds", run.wall_seconds},
                   {"options", trajectory},
                   {"normalization", task.normalization()},
                   {"losses", HistoryToJson(task.loss_names(), run.history)}};
  const fs::path tmp = dir / "state.json.tmp";
  {
    std::ofstream f(tmp);
    f << state.dump();  // compact: the loss history has a value per step
    f.close();
    if (!f) return absl::InternalError(absl::StrCat("cannot write ", tmp.string()));
  }
  fs::rename(tmp, dir / "state.json");
  return absl::OkStatus();
}

// train_log.csv, fresh with its header; on resume it keeps the rows up to the checkpoint and
// drops those an interrupted run logged after it, which are about to be redone.
std::ofstream OpenLog(const fs::path& file, int start, const TrainingTask& task) {
  std::string kept = "step";
  for (const std::string& name : task.loss_names()) absl::StrAppend(&kept, ",", name);
  for (const std::string& name : task.log_columns()) absl::StrAppend(&kept, ",", name);
  absl::StrAppend(&kept, ",seconds\n");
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

void LogRow(int step, const StepLosses& losses, const TrainingTask& task, double seconds,
            std::ofstream& log) {
  std::ostringstream row;
  row << step + 1;
  for (const std::optional<double>& l : losses) {
    row << ",";
    if (l.has_value()) row << *l;
  }
  for (const std::string& v : task.LogValues(step)) row << "," << v;
  row << "," << seconds << "\n";
  log << row.str();
}

std::string ProgressText(const std::vector<std::string>& names, const StepLosses& losses) {
  std::string text;
  for (size_t k = 0; k < names.size(); ++k) {
    if (!losses[k].has_value()) continue;
    std::string name = names[k];
    if (name.size() > 5 && name.ends_with("_loss")) name.resize(name.size() - 5);
    absl::StrAppend(&text, text.empty() ? "" : " ", name, " ", absl::SixDigits(*losses[k]));
  }
  return text;
}

double Mean(const std::vector<double>& v, size_t from, size_t to) {
  if (to <= from) return 0.0;
  double s = 0;
  for (size_t i = from; i < to; ++i) s += v[i];
  return s / static_cast<double>(to - from);
}

TrainResult Summarize(const std::vector<std::string>& names, const RunState& run) {
  constexpr size_t kWindow = 100;
  TrainResult r;
  r.steps = run.step;
  r.wall_seconds = run.wall_seconds;
  for (size_t k = 0; k < names.size(); ++k) {
    const std::vector<double>& v = run.history[k];
    const size_t n = v.size();
    r.losses[names[k]] = {Mean(v, 0, std::min(n, kWindow)),
                          Mean(v, n > kWindow ? n - kWindow : 0, n)};
  }
  return r;
}

absl::Status WriteBundleAt(const fs::path& dir, const TrainLoopOptions& loop,
                           const TrainingSetup& setup, const TrainResult& r, TrainingTask& task) {
  Json final_losses = Json::object();
  for (const auto& [name, summary] : r.losses) final_losses[name] = summary.last;
  Json training = setup.options;
  training["seed"] = loop.seed;
  training["steps"] = r.steps;
  training["threads"] = loop.threads;
  training["wall_seconds"] = r.wall_seconds;
  training["final_losses"] = final_losses;
  training["code_version"] = VTS_GIT_VERSION;
  training["torch_version"] = TorchVersion();
  training["blas"] = TorchBlasInfo();
  Json manifest{{"format_version", 1},
                {"domain", setup.domain},
                {"name", absl::StrCat(setup.domain, "/", dir.filename().string())},
                {"architecture", setup.architecture},
                {"normalization", task.normalization()},
                {"training", training}};
  if (!setup.agent_defaults.is_null()) manifest[models::kAgentDefaultsKey] = setup.agent_defaults;
  if (setup.world != nullptr) {
    VTS_RETURN_IF_ERROR(models::WriteBundleWorld(*setup.world, dir.string(), manifest));
  }
  return models::WriteBundle(dir.string(), manifest, task.ExportTensors());
}

absl::StatusOr<TrainResult> Train(const TrainLoopOptions& loop, const TrainingSetup& setup,
                                  const Json& trajectory, const std::optional<Json>& state,
                                  TrainingTask& task) {
  const fs::path out(loop.out_dir), ckpt = out / "checkpoint";
  const std::vector<std::string> names = task.loss_names();
  const int total = task.total_steps();
  RunState run;
  run.history.resize(names.size());
  if (state.has_value()) {
    if (state->value("normalization", Json()) != task.normalization()) {
      return absl::FailedPreconditionError(
          "cannot resume: the training data's normalization differs from the checkpoint's (the "
          "data code or platform changed since it was written)");
    }
    run.step = (*state)["step"].get<int>();
    if (run.step < 0 || run.step > total) {
      return absl::DataLossError(absl::StrCat((ckpt / "state.json").string(), " has step ",
                                              run.step, ", outside [0, ", total, "]"));
    }
    run.wall_seconds = state->value("wall_seconds", 0.0);
    run.history = HistoryFromJson(names, state->value("losses", Json::object()));
    task.LoadState(ckpt.string());
    task.FastForward(run.step, loop.seed);
  }
  const int first = run.step;
  const double previous_wall = run.wall_seconds;
  const int end = loop.stop_after > 0 ? std::clamp(loop.stop_after, first, total) : total;
  std::ofstream log = OpenLog(out / "train_log.csv", first, task);
  std::optional<ProgressBar> progress;
  if (loop.progress) {
    progress.emplace(absl::StrCat(setup.domain, " steps ", first, "..", end), end - first);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  for (int step = first; step < end; ++step) {
    Rng rng = StepRng(loop.seed, step);
    const StepLosses losses = task.Step(step, rng);
    for (size_t k = 0; k < names.size(); ++k) {
      if (losses[k].has_value()) run.history[k].push_back(*losses[k]);
    }
    if ((step + 1) % loop.log_every == 0 || step + 1 == total) {
      LogRow(step, losses, task, previous_wall + elapsed(), log);
      if (progress) progress->Update(step + 1 - first, ProgressText(names, losses));
    }
    if (loop.checkpoint_every > 0 && (step + 1) % loop.checkpoint_every == 0 && step + 1 < total) {
      run.step = step + 1;
      run.wall_seconds = previous_wall + elapsed();
      if (step + 1 < end) {  // the checkpoint at `end` follows the loop
        VTS_RETURN_IF_ERROR(SaveCheckpoint(ckpt, trajectory, run, task));
      }
      // A loadable snapshot per checkpoint, so that step counts can be compared by evaluation.
      VTS_RETURN_IF_ERROR(WriteBundleAt(ckpt / absl::StrCat("bundle_", step + 1), loop, setup,
                                        Summarize(names, run), task));
    }
  }
  if (progress) progress->Finish();
  run.step = end;
  run.wall_seconds = previous_wall + elapsed();
  VTS_RETURN_IF_ERROR(SaveCheckpoint(ckpt, trajectory, run, task));
  const TrainResult result = Summarize(names, run);
  VTS_RETURN_IF_ERROR(WriteBundleAt(out, loop, setup, result, task));
  return result;
}

}  // namespace

double TrainResult::First(const std::string& loss) const {
  const auto it = losses.find(loss);
  return it == losses.end() ? 0.0 : it->second.first;
}

double TrainResult::Last(const std::string& loss) const {
  const auto it = losses.find(loss);
  return it == losses.end() ? 0.0 : it->second.last;
}

Rng StepRng(uint64_t seed, int step) { return Rng(seed * 0x9E3779B97F4A7C15ull + step + 1); }

absl::StatusOr<TrainResult> RunTraining(
    const TrainLoopOptions& loop, const TrainingSetup& setup,
    absl::FunctionRef<std::unique_ptr<TrainingTask>()> make_task) {
  VTS_RETURN_IF_ERROR(ValidateLoop(loop));
  const Json trajectory = Trajectory(setup, loop.seed);
  // Torch and the filesystem report errors by exception; they stop here and become a status.
  try {
    const fs::path ckpt = fs::path(loop.out_dir) / "checkpoint";
    fs::create_directories(loop.out_dir);
    std::optional<Json> state;
    if (loop.resume && fs::exists(ckpt / "state.json")) {
      VTS_ASSIGN_OR_RETURN(state, ReadCheckpointState(ckpt, trajectory));
    }
    SeedTorch(loop.seed, loop.threads);
    const std::unique_ptr<TrainingTask> task = make_task();
    return Train(loop, setup, trajectory, state, *task);
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat("training failed: ", e.what()));
  }
}

}  // namespace vts::training
