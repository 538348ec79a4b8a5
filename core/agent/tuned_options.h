// File: tuned_options.h
// The agent configuration a model is served and evaluated with: the paper's values
// (AgentOptions{}, docs/method.md §7) overlaid with the "agent_defaults" its bundle's manifest
// carries, so a bundle brings the planner and filter values it was tuned with and no code names a
// domain. The shipped lightdark/v3 carries max_backup 0.75 and min_proposals 3
// (docs/lightdark-learned.md, "Backups" and "Proposals"), lightdark/v4 those plus
// reward_ordered_widening and roughening ("Traps"); floor/v1 carries none, keeping the
// spec's mean backup (docs/learned-models.md); floor/v2 carries hold_goal_particles 1, floor/v3
// that plus mirrored_start and reseed_below -2.5. Tools and the server start from these and then
// apply the caller's flags or settings.
//
// The manifest section, every key optional, named as the option fields:
//   "agent_defaults": {"planner": {"max_backup": 0.75}, "filter": {"min_proposals": 3}}
// planner: max_queries, exploration, action_widening_k, action_widening_alpha,
//          observation_widening_k, observation_widening_alpha, particles_per_node, max_depth,
//          max_backup, reward_ordered_widening (true/false); filter: num_particles,
//          resample_every, proposal_fraction, proposal_decay, min_proposals,
//          hold_goal_particles, roughening, mirrored_start (true/false), reseed_below.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "absl/status/statusor.h"
#include "core/agent/agent.h"

namespace vts::agent {

// `agent_defaults`: the manifest's section (null: AgentOptions{}). INVALID_ARGUMENT naming `where`
// and the key for anything but the keys above with numbers of the right kind, or for values the
// options' Validate() refuses.
absl::StatusOr<AgentOptions> TunedAgentOptions(const nlohmann::json& agent_defaults,
                                               const std::string& where);

}  // namespace vts::agent
