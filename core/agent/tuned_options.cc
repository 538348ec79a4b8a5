// File: tuned_options.cc
#include "core/agent/tuned_options.h"

namespace vts::agent {

AgentOptions TunedAgentOptions(std::string_view domain_name) {
  AgentOptions options;
  if (domain_name == "lightdark") {
    options.planner.max_backup = 0.75;
    options.filter.min_proposals = 3;
  }
  return options;
}

}  // namespace vts::agent
