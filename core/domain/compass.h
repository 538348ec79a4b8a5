// File: compass.h
// The eight compass moves both domains use as their action set, in one order everywhere
// (E, NE, N, NW, W, SW, S, SE), and the move best aligned with a desired direction (used by the
// greedy baselines).
#pragma once

#include <array>
#include <cmath>
#include <limits>

namespace vts::domain {

inline constexpr std::array<std::array<int, 2>, 8> kCompass{
    {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}}};

// The compass action whose direction has the largest cosine with (dx, dy).
inline int BestAlignedAction(float dx, float dy) {
  int best = 0;
  float best_cos = -std::numeric_limits<float>::infinity();
  for (int a = 0; a < 8; ++a) {
    const float ax = static_cast<float>(kCompass[a][0]), ay = static_cast<float>(kCompass[a][1]);
    const float c = (ax * dx + ay * dy) / std::hypot(ax, ay);
    if (c > best_cos) {
      best_cos = c;
      best = a;
    }
  }
  return best;
}

}  // namespace vts::domain
