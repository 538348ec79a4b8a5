// File: report.h
// Summary statistics of an evaluation in the paper's protocol (docs/method.md §8): success
// rate, and reward, steps, planning time and particle distance averaged over successful episodes
// (the paper's convention) and over all episodes (`_all`), with standard errors. ToJson() is the
// machine-readable report of vts-eval and vts-client; FormatTable() is the paper-style table.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "absl/status/status.h"

#include "core/eval/episode_runner.h"

namespace vts::eval {

struct MeanSe {
  double mean = 0.0, se = 0.0;
};

struct Summary {
  int episodes = 0;
  int successes = 0;
  double success_rate = 0.0, success_rate_se = 0.0;
  MeanSe reward, steps, plan_ms, particle_dist;                  // successful episodes
  MeanSe reward_all, steps_all, plan_ms_all, particle_dist_all;  // all episodes
  double plan_ms_p50 = 0.0, plan_ms_p90 = 0.0, plan_ms_p99 = 0.0;  // over every decision
  double trap_entries_mean = 0.0;
};

Summary Summarize(const std::vector<EpisodeResult>& episodes);

// `config` (domain, model, planner, seed, ...) is copied into the report as is.
nlohmann::json ToJson(const Summary& summary, const std::vector<EpisodeResult>& episodes,
                      const nlohmann::json& config);

// Writes `report` to `path`, pretty-printed; INTERNAL naming the path when that fails.
absl::Status WriteJson(const std::string& path, const nlohmann::json& report);

std::string FormatTable(const std::string& row_label, const Summary& summary);

}  // namespace vts::eval
