// File: plan_result.h
// PlanResult: the action a search chose and what the search did to choose it — the diagnostics a
// service returns alongside every action.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

namespace vts::planner {

struct RootActionStats {
  int action = 0;
  double q = 0.0;  // mean discounted return of simulations through this action
  int visits = 0;
};

struct PlanResult {
  int action = 0;
  int64_t queries = 0;       // simulations run
  int belief_nodes = 0;      // including the root
  int action_nodes = 0;
  int max_depth = 0;         // deepest belief node reached (root = 0)
  std::vector<RootActionStats> root_actions;  // in the order they were added
  std::chrono::microseconds elapsed{0};
  bool truncated = false;    // stopped by the deadline or the cancel flag before the query cap
  bool fallback = false;     // no simulation completed; `action` is the domain's greedy action
};

}  // namespace vts::planner
