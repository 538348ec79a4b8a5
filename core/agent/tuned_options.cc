// File: tuned_options.cc
// A table from manifest key to option field; unknown keys are errors so that a typo in a bundle
// fails its load instead of silently planning with the paper's value.
#include "core/agent/tuned_options.h"

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <type_traits>

#include "absl/strings/str_cat.h"
#include "core/models/manifest_fields.h"
#include "core/util/status_macros.h"

namespace vts::agent {
namespace {

using Json = nlohmann::json;

// One section's fields: each setter reads the JSON value `v` named `path` through
// core/models/manifest_fields.h (kind and range of the field's C++ type: 4294967297 does not wrap
// into an int) and refuses it naming the path and the rule.
template <typename Options>
using Fields = std::map<std::string, std::function<absl::Status(const Json& v,
                                                                const std::string& path,
                                                                Options&)>>;

template <typename Options, typename T>
std::function<absl::Status(const Json&, const std::string&, Options&)> Field(T Options::*member) {
  return [member](const Json& v, const std::string& path, Options& o) -> absl::Status {
    if constexpr (std::is_same_v<T, bool>) {
      VTS_ASSIGN_OR_RETURN(o.*member, models::JsonBool(v, path));
    } else if constexpr (std::is_integral_v<T>) {
      VTS_ASSIGN_OR_RETURN(const int64_t x, models::JsonInt(v, path, std::numeric_limits<T>::min(),
                                                            std::numeric_limits<T>::max()));
      o.*member = static_cast<T>(x);
    } else {
      VTS_ASSIGN_OR_RETURN(const double x, models::JsonNumber(v, path));  // finite
      o.*member = static_cast<T>(x);
    }
    return absl::OkStatus();
  };
}

const Fields<planner::PlannerOptions>& PlannerFields() {
  using P = planner::PlannerOptions;
  static const auto* fields = new Fields<P>{
      {"max_queries", Field(&P::max_queries)},
      {"exploration", Field(&P::exploration)},
      {"action_widening_k", Field(&P::action_widening_k)},
      {"action_widening_alpha", Field(&P::action_widening_alpha)},
      {"observation_widening_k", Field(&P::observation_widening_k)},
      {"observation_widening_alpha", Field(&P::observation_widening_alpha)},
      {"particles_per_node", Field(&P::particles_per_node)},
      {"max_depth", Field(&P::max_depth)},
      {"max_backup", Field(&P::max_backup)},
      {"reward_ordered_widening", Field(&P::reward_ordered_widening)},
  };
  return *fields;
}

const Fields<belief::FilterOptions>& FilterFields() {
  using F = belief::FilterOptions;
  static const auto* fields = new Fields<F>{
      {"num_particles", Field(&F::num_particles)},
      {"resample_every", Field(&F::resample_every)},
      {"proposal_fraction", Field(&F::proposal_fraction)},
      {"proposal_decay", Field(&F::proposal_decay)},
      {"min_proposals", Field(&F::min_proposals)},
      {"hold_goal_particles", Field(&F::hold_goal_particles)},
      {"roughening", Field(&F::roughening)},
      {"mirrored_start", Field(&F::mirrored_start)},
      {"reseed_below", Field(&F::reseed_below)},
  };
  return *fields;
}

template <typename Options>
absl::Status ApplySection(const Json& section, const Fields<Options>& fields,
                          const std::string& path, Options& options) {
  if (!section.is_object()) return absl::InvalidArgumentError(absl::StrCat(path, " is not an object"));
  for (const auto& [key, value] : section.items()) {
    auto it = fields.find(key);
    if (it == fields.end()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ".", key, " is not an option"));
    }
    VTS_RETURN_IF_ERROR(it->second(value, absl::StrCat(path, ".", key), options));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<AgentOptions> TunedAgentOptions(const Json& agent_defaults,
                                               const std::string& where) {
  AgentOptions options;
  if (agent_defaults.is_null()) return options;
  const std::string path = absl::StrCat(where, ": agent_defaults");
  if (!agent_defaults.is_object()) {
    return absl::InvalidArgumentError(absl::StrCat(path, " is not an object"));
  }
  for (const auto& [key, section] : agent_defaults.items()) {
    absl::Status applied;
    if (key == "planner") {
      applied = ApplySection(section, PlannerFields(), path + ".planner", options.planner);
    } else if (key == "filter") {
      applied = ApplySection(section, FilterFields(), path + ".filter", options.filter);
    } else {
      applied = absl::InvalidArgumentError(
          absl::StrCat(path, ".", key, " is not a section (planner, filter)"));
    }
    if (!applied.ok()) return applied;
  }
  if (absl::Status valid = options.Validate(); !valid.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": ", valid.message()));
  }
  return options;
}

}  // namespace vts::agent
