#include "core/eval/report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/util/percentile.h"

namespace vts::eval {
namespace {

MeanSe Stats(const std::vector<double>& v) {
  MeanSe s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  if (v.size() > 1) {
    double var = 0.0;
    for (double x : v) var += (x - s.mean) * (x - s.mean);
    var /= (v.size() - 1);
    s.se = std::sqrt(var / v.size());
  }
  return s;
}

double MeanOf(const std::vector<double>& v) { return Stats(v).mean; }

// The measures of the successful episodes (suffix "") or of all (suffix "_all") as NAME_mean and
// NAME_se, suffixed; plan time's spread is reported as percentiles instead, so it has no _se.
void PutMeasures(nlohmann::json& j, const std::string& suffix, const MeanSe& reward,
                 const MeanSe& steps, const MeanSe& plan_ms, const MeanSe& particle_dist) {
  j["reward_mean" + suffix] = reward.mean;
  j["reward_se" + suffix] = reward.se;
  j["steps_mean" + suffix] = steps.mean;
  j["steps_se" + suffix] = steps.se;
  j["plan_ms_mean" + suffix] = plan_ms.mean;
  j["particle_dist_mean" + suffix] = particle_dist.mean;
  j["particle_dist_se" + suffix] = particle_dist.se;
}

}  // namespace

Summary Summarize(const std::vector<EpisodeResult>& episodes) {
  Summary s;
  s.episodes = static_cast<int>(episodes.size());
  std::vector<double> reward, steps, plan, dist, reward_all, steps_all, plan_all, dist_all;
  std::vector<double> decisions, traps;
  for (const EpisodeResult& e : episodes) {
    const double plan_mean = MeanOf(e.plan_ms);
    reward_all.push_back(e.reward);
    steps_all.push_back(e.steps);
    plan_all.push_back(plan_mean);
    dist_all.push_back(e.particle_dist_mean);
    traps.push_back(e.trap_entries);
    decisions.insert(decisions.end(), e.plan_ms.begin(), e.plan_ms.end());
    if (e.success) {
      ++s.successes;
      reward.push_back(e.reward);
      steps.push_back(e.steps);
      plan.push_back(plan_mean);
      dist.push_back(e.particle_dist_mean);
    }
  }
  if (s.episodes > 0) {
    s.success_rate = static_cast<double>(s.successes) / s.episodes;
    s.success_rate_se = std::sqrt(s.success_rate * (1.0 - s.success_rate) / s.episodes);
  }
  s.reward = Stats(reward);
  s.steps = Stats(steps);
  s.plan_ms = Stats(plan);
  s.particle_dist = Stats(dist);
  s.reward_all = Stats(reward_all);
  s.steps_all = Stats(steps_all);
  s.plan_ms_all = Stats(plan_all);
  s.particle_dist_all = Stats(dist_all);
  s.plan_ms_p50 = Percentile(decisions, 50);
  s.plan_ms_p90 = Percentile(decisions, 90);
  s.plan_ms_p99 = Percentile(decisions, 99);
  s.trap_entries_mean = MeanOf(traps);
  return s;
}

nlohmann::json ToJson(const Summary& s, const std::vector<EpisodeResult>& episodes,
                      const nlohmann::json& config) {
  nlohmann::json j;
  j["config"] = config;
  j["episodes"] = s.episodes;
  j["successes"] = s.successes;
  j["success_rate"] = s.success_rate;
  j["success_rate_se"] = s.success_rate_se;
  PutMeasures(j, "", s.reward, s.steps, s.plan_ms, s.particle_dist);
  PutMeasures(j, "_all", s.reward_all, s.steps_all, s.plan_ms_all, s.particle_dist_all);
  j["plan_ms_p50"] = s.plan_ms_p50;
  j["plan_ms_p90"] = s.plan_ms_p90;
  j["plan_ms_p99"] = s.plan_ms_p99;
  j["trap_entries_mean"] = s.trap_entries_mean;
  nlohmann::json per_episode = nlohmann::json::array();
  for (const EpisodeResult& e : episodes) {
    per_episode.push_back({{"episode", e.episode},
                           {"success", e.success},
                           {"reward", e.reward},
                           {"steps", e.steps},
                           {"trap_entries", e.trap_entries},
                           {"particle_dist_mean", e.particle_dist_mean},
                           {"plan_ms_mean", MeanOf(e.plan_ms)},
                           {"actions", e.actions}});
  }
  j["per_episode"] = std::move(per_episode);
  return j;
}

absl::Status WriteJson(const std::string& path, const nlohmann::json& report) {
  std::ofstream out(path);
  out << report.dump(2) << "\n";
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("failed to write '", path, "'"));
  return absl::OkStatus();
}

std::string FormatTable(const std::string& row_label, const Summary& s) {
  std::string out = absl::StrFormat(
      "%-22s %10s %16s %14s %14s %14s\n", "(successful trials)", "success %", "reward",
      "steps", "plan ms", "particle dist");
  out += absl::StrFormat("%-22s %5.1f±%-4.1f %8.2f±%-6.2f %7.2f±%-5.2f %7.2f±%-5.2f %7.3f±%-5.3f\n",
                         row_label, 100 * s.success_rate, 100 * s.success_rate_se, s.reward.mean,
                         s.reward.se, s.steps.mean, s.steps.se, s.plan_ms.mean, s.plan_ms.se,
                         s.particle_dist.mean, s.particle_dist.se);
  out += absl::StrFormat(
      "%-22s %10s %8.2f±%-6.2f %7.2f±%-5.2f %7.2f±%-5.2f %7.3f±%-5.3f\n", "  all episodes", "",
      s.reward_all.mean, s.reward_all.se, s.steps_all.mean, s.steps_all.se, s.plan_ms_all.mean,
      s.plan_ms_all.se, s.particle_dist_all.mean, s.particle_dist_all.se);
  out += absl::StrFormat("%-22s p50 %.3f ms  p90 %.3f ms  p99 %.3f ms per decision; %d/%d succeeded\n",
                         "  plan time", s.plan_ms_p50, s.plan_ms_p90, s.plan_ms_p99, s.successes,
                         s.episodes);
  return out;
}

}  // namespace vts::eval
