// File: geodesic_field.h
// GeodesicField: how far a world's goals are from every point, walking around walls and, where a
// detour is cheaper than the trap's penalty, around traps. A Dijkstra over a grid of the bounds
// (8-neighbour moves that no wall interrupts), run once per world and task, from every goal at
// once; each node keeps the distance and the goal it leads to. The World domain's leaf value and
// greedy baseline read it, so both plan around the world's own geometry.
#pragma once

#include <limits>
#include <vector>

#include "core/domain/world_spec.h"

namespace vts::domain {

class GeodesicField {
 public:
  static constexpr int kMaxNodes = 250000;
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  // `step`: the robot's typical move length, which sets the grid spacing (half a move, coarser
  // when the bounds would need more than kMaxNodes nodes) and the trap penalty: entering a trap
  // of reward r counts as |r| / |step_reward| moves of extra walk (capped at ten bound diagonals).
  GeodesicField(const WorldSpec& world, double step);

  // Metres to the nearest goal from (x, y) (0 inside one), kInfinity when no goal can be reached;
  // `goal` (optional) receives the index of that goal.
  double Distance(double x, double y, int* goal = nullptr) const;

  // The penalty, in metres, of entering `trap`.
  double TrapPenalty(const WorldTrap& trap) const;
  double spacing() const { return spacing_; }

 private:
  int Index(int i, int j) const { return j * columns_ + i; }
  double NodeX(int i) const;
  double NodeY(int j) const;

  const WorldSpec& world_;
  double step_ = 0, spacing_ = 0;
  int columns_ = 0, rows_ = 0;
  std::vector<double> distance_;
  std::vector<int> goal_;
};

}  // namespace vts::domain
