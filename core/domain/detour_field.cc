// File: detour_field.cc
#include "core/domain/detour_field.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>

namespace vts::domain {

void DetourField::Solve(const Rect& goal, const std::vector<Rect>& traps) {
  // Distances in nodes (integers, so a free straight walk matches the Chebyshev count exactly).
  const size_t n = free_.size();
  std::vector<int> cost(n, 1);
  std::vector<int> distance(n, INT_MAX);
  using Entry = std::pair<int, int>;  // (distance, node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> frontier;
  for (int j = 0; j < rows_; ++j) {
    for (int i = 0; i < columns_; ++i) {
      const float x = i * kSpacing, y = j * kSpacing;
      const int k = Index(i, j);
      for (const Rect& trap : traps) {
        if (trap.Contains(x, y)) cost[k] = 1 + kTrapPenalty;
      }
      if (free_[k] && goal.Contains(x, y)) {
        distance[k] = 0;
        frontier.push({0, k});
      }
    }
  }
  while (!frontier.empty()) {
    const auto [d, k] = frontier.top();
    frontier.pop();
    if (d > distance[k]) continue;
    const int i = k % columns_, j = k / columns_;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ni = i + di, nj = j + dj;
        if ((di == 0 && dj == 0) || ni < 0 || nj < 0 || ni >= columns_ || nj >= rows_) continue;
        const int m = Index(ni, nj);
        // The walk m → k pays for k, where it ends (the trap charge falls on s').
        if (!free_[m] || d + cost[k] >= distance[m]) continue;
        distance[m] = d + cost[k];
        frontier.push({distance[m], m});
      }
    }
  }
  for (int j = 0; j < rows_; ++j) {
    for (int i = 0; i < columns_; ++i) {
      const int k = Index(i, j);
      if (distance[k] == INT_MAX) continue;
      const float x = i * kSpacing, y = j * kSpacing;
      const float gap_x = std::max({goal.x - x, 0.0f, x - (goal.x + goal.width)});
      const float gap_y = std::max({goal.y - y, 0.0f, y - (goal.y + goal.height)});
      const int straight = static_cast<int>(std::ceil(std::max(gap_x, gap_y) / kSpacing - 1e-3f));
      extra_[k] = std::max(0, distance[k] - straight) * kSpacing;
    }
  }
}

float DetourField::ExtraDistance(float x, float y) const {
  const int i = std::clamp(static_cast<int>(std::lround(x / kSpacing)), 0, columns_ - 1);
  const int j = std::clamp(static_cast<int>(std::lround(y / kSpacing)), 0, rows_ - 1);
  return extra_[Index(i, j)];
}

}  // namespace vts::domain
