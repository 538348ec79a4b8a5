// File: detour_field.h
// How much longer than the straight walk the way to the goal is once trap regions are walked
// around, on a grid over the Light-Dark arena. The leaf value counts steps to the goal as the
// Chebyshev distance (a diagonal move covers a step on both axes); with traps on that line the
// tree charges every real move into them, so a leaf that ignores them makes waiting look as good
// as any move and the search dithers. Built once per task (a Dijkstra over ~5 000 nodes).
#pragma once

#include <cstddef>
#include <vector>

#include "core/domain/rect.h"

namespace vts::domain {

class DetourField {
 public:
  // Grid spacing: a quarter of a move, so that the goal and pocket edges fall on nodes.
  static constexpr float kSpacing = 0.05f;
  // Walking through a trap node costs this many nodes more than walking around it: crossing a
  // 0.5 m trap counts as 2.5 m of extra walk, more than any detour around one.
  static constexpr int kTrapPenalty = 5;

  // `is_free(x, y)`: walkable space; `goal`: the target rectangle; `traps`: regions to walk
  // around. The arena is [0, length] × [0, width].
  template <typename IsFree>
  DetourField(float length, float width, const Rect& goal, const std::vector<Rect>& traps,
              IsFree is_free);

  // Extra metres over the Chebyshev distance to the goal from the node nearest (x, y); 0 where
  // nothing is in the way, or where the node is not walkable.
  float ExtraDistance(float x, float y) const;

 private:
  void Solve(const Rect& goal, const std::vector<Rect>& traps);
  int Index(int i, int j) const { return j * columns_ + i; }

  int columns_ = 0, rows_ = 0;
  std::vector<char> free_;
  std::vector<float> extra_;  // per node, metres
};

template <typename IsFree>
DetourField::DetourField(float length, float width, const Rect& goal,
                         const std::vector<Rect>& traps, IsFree is_free)
    : columns_(static_cast<int>(length / kSpacing + 0.5f) + 1),
      rows_(static_cast<int>(width / kSpacing + 0.5f) + 1),
      free_(static_cast<std::size_t>(columns_) * rows_),
      extra_(free_.size(), 0.0f) {
  for (int j = 0; j < rows_; ++j) {
    for (int i = 0; i < columns_; ++i) {
      free_[Index(i, j)] = is_free(i * kSpacing, j * kSpacing) ? 1 : 0;
    }
  }
  Solve(goal, traps);
}

}  // namespace vts::domain
