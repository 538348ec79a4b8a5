#include "core/planner/planner_options.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace vts::planner {
namespace {

absl::Status OutOfRange(const char* field, double value, double lo, double hi) {
  return absl::InvalidArgumentError(
      absl::StrCat("planner ", field, " is ", value, "; must be in [", lo, ", ", hi, "]"));
}

bool Within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

absl::Status PlannerOptions::Validate() const {
  if (max_queries < 1 || max_queries > kMaxQueries) {
    return OutOfRange("max_queries", max_queries, 1, kMaxQueries);
  }
  const double budget_s = std::chrono::duration<double>(time_budget).count();
  if (!Within(budget_s, 0.0, static_cast<double>(kMaxTimeBudget.count()))) {
    return OutOfRange("time_budget_s", budget_s, 0, static_cast<double>(kMaxTimeBudget.count()));
  }
  if (!Within(exploration, 0.0, 1e6)) return OutOfRange("exploration", exploration, 0, 1e6);
  if (!Within(action_widening_k, 1e-3, 1e3)) {
    return OutOfRange("action_widening_k", action_widening_k, 1e-3, 1e3);
  }
  if (!Within(action_widening_alpha, 0.0, 1.0)) {
    return OutOfRange("action_widening_alpha", action_widening_alpha, 0, 1);
  }
  if (!Within(observation_widening_k, 1e-3, 1e3)) {
    return OutOfRange("observation_widening_k", observation_widening_k, 1e-3, 1e3);
  }
  if (!Within(observation_widening_alpha, 0.0, 1.0)) {
    return OutOfRange("observation_widening_alpha", observation_widening_alpha, 0, 1);
  }
  if (particles_per_node < 1 || particles_per_node > kMaxParticles) {
    return OutOfRange("particles_per_node", particles_per_node, 1, kMaxParticles);
  }
  if (max_depth < 1 || max_depth > kMaxDepth) return OutOfRange("max_depth", max_depth, 1, kMaxDepth);
  if (!Within(max_backup, 0.0, 1.0)) return OutOfRange("max_backup", max_backup, 0, 1);
  if (threads < 1 || threads > kMaxThreads) return OutOfRange("threads", threads, 1, kMaxThreads);
  return absl::OkStatus();
}

}  // namespace vts::planner
