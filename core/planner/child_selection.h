// File: child_selection.h
// The two formulas by which a PFT-DPW node decides where a simulation goes next: progressive
// widening (may this node grow another child?) and the UCB score among the children it has. They
// are free functions so that tests can pin the exact formulas the planner runs.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace vts::planner {

// Progressive widening: a node that has been through `visits` simulations may add a child while
// children ≤ k·visits^α. Equality still widens, so the first simulation (limit 0) always adds one.
inline bool MayWiden(int children, int visits, double k, double alpha) {
  return children <= k * std::pow(visits, alpha);
}

// Q + c·√(ln N / n) for an action child with mean return `q` and `visits` simulations, under a
// belief node with `parent_visits` simulations (ln is taken of at least 1). An unvisited child
// scores +∞ so that it is tried before any visited one.
inline double UcbScore(double q, int visits, int parent_visits, double exploration) {
  if (visits == 0) return std::numeric_limits<double>::infinity();
  return q + exploration * std::sqrt(std::log(std::max(1, parent_visits)) / visits);
}

}  // namespace vts::planner
