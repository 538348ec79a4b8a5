// File: tuned_options.h
// The agent configuration each domain is served and evaluated with: the paper's values
// (AgentOptions{}, docs/method.md §7) except where a measured evaluation chose otherwise.
// Light-Dark backs up 0.75 of the best action's value (docs/lightdark-learned.md, "Backups": with
// the spec's mean, 94.8 % success under spurious traps) and keeps 3 proposals from P(o) at every
// resampling (same file, "Proposals": a belief collapsed in the wrong place can recover);
// Floor Positioning keeps the spec's mean backup, which the blend costs 1.5 reward
// (docs/learned-models.md). Tools and the server start from these and then apply the caller's
// flags or settings.
#pragma once

#include <string_view>

#include "core/agent/agent.h"

namespace vts::agent {

// `domain_name` is DomainSpec::name; other names get AgentOptions{}.
AgentOptions TunedAgentOptions(std::string_view domain_name);

}  // namespace vts::agent
