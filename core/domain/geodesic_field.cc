#include "core/domain/geodesic_field.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

#include "core/domain/world_geometry.h"

namespace vts::domain {
namespace {

bool InAnyTrap(const WorldSpec& w, double x, double y) {
  for (const WorldTrap& t : w.traps) {
    if (t.rect.Contains(x, y)) return true;
  }
  return false;
}

}  // namespace

GeodesicField::GeodesicField(const WorldSpec& world, double step) : world_(world), step_(step) {
  const double area = world.bounds.width() * world.bounds.height();
  spacing_ = std::max(0.5 * step, std::sqrt(area / kMaxNodes));
  columns_ = static_cast<int>(std::floor(world.bounds.width() / spacing_)) + 1;
  rows_ = static_cast<int>(std::floor(world.bounds.height() / spacing_)) + 1;
  const size_t n = static_cast<size_t>(columns_) * rows_;
  distance_.assign(n, kInfinity);
  goal_.assign(n, -1);
  std::vector<char> free(n);
  for (int j = 0; j < rows_; ++j) {
    for (int i = 0; i < columns_; ++i) free[Index(i, j)] = IsFreePoint(world, NodeX(i), NodeY(j));
  }
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (size_t g = 0; g < world.goals.size(); ++g) {
    const WorldRect& r = world.goals[g].rect;
    bool seeded = false;
    for (int j = 0; j < rows_; ++j) {
      for (int i = 0; i < columns_; ++i) {
        if (free[Index(i, j)] && r.Contains(NodeX(i), NodeY(j)) && distance_[Index(i, j)] > 0) {
          distance_[Index(i, j)] = 0.0;
          goal_[Index(i, j)] = static_cast<int>(g);
          queue.push({0.0, Index(i, j)});
          seeded = true;
        }
      }
    }
    if (seeded) continue;
    // A goal smaller than the grid: the free nodes around it that see its nearest point.
    const int i0 = static_cast<int>(std::floor((r.x_min - world.bounds.x_min) / spacing_)) - 1;
    const int j0 = static_cast<int>(std::floor((r.y_min - world.bounds.y_min) / spacing_)) - 1;
    const int i1 = static_cast<int>(std::ceil((r.x_max - world.bounds.x_min) / spacing_)) + 1;
    const int j1 = static_cast<int>(std::ceil((r.y_max - world.bounds.y_min) / spacing_)) + 1;
    for (int j = std::max(0, j0); j <= std::min(rows_ - 1, j1); ++j) {
      for (int i = std::max(0, i0); i <= std::min(columns_ - 1, i1); ++i) {
        if (!free[Index(i, j)]) continue;
        const double x = NodeX(i), y = NodeY(j);
        const double gx = std::clamp(x, r.x_min, r.x_max), gy = std::clamp(y, r.y_min, r.y_max);
        if (TravelFraction(world, x, y, gx - x, gy - y) < 1.0) continue;
        const double d = std::hypot(gx - x, gy - y);
        if (d < distance_[Index(i, j)]) {
          distance_[Index(i, j)] = d;
          goal_[Index(i, j)] = static_cast<int>(g);
          queue.push({d, Index(i, j)});
        }
      }
    }
  }
  // Walking backwards from the goals: the cost of the edge u → v (the robot walks v → u) adds
  // the penalty of the traps u is in and v is not.
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > distance_[u]) continue;
    const int ui = u % columns_, uj = u / columns_;
    const double ux = NodeX(ui), uy = NodeY(uj);
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int vi = ui + di, vj = uj + dj;
        if (vi < 0 || vj < 0 || vi >= columns_ || vj >= rows_ || !free[Index(vi, vj)]) continue;
        const int v = Index(vi, vj);
        const double vx = NodeX(vi), vy = NodeY(vj);
        if (TravelFraction(world, vx, vy, ux - vx, uy - vy) < 1.0) continue;
        double cost = std::hypot(ux - vx, uy - vy);
        for (const WorldTrap& t : world.traps) {
          if (t.rect.Contains(ux, uy) && !t.rect.Contains(vx, vy)) cost += TrapPenalty(t);
        }
        if (d + cost < distance_[v]) {
          distance_[v] = d + cost;
          goal_[v] = goal_[u];
          queue.push({distance_[v], v});
        }
      }
    }
  }
}

double GeodesicField::NodeX(int i) const {
  return std::min(world_.bounds.x_min + i * spacing_, world_.bounds.x_max);
}
double GeodesicField::NodeY(int j) const {
  return std::min(world_.bounds.y_min + j * spacing_, world_.bounds.y_max);
}

double GeodesicField::TrapPenalty(const WorldTrap& trap) const {
  const double diagonal = std::hypot(world_.bounds.width(), world_.bounds.height());
  const double moves = std::abs(trap.reward) / std::max(std::abs(world_.step_reward), 1e-9);
  return std::min(moves * step_, 10.0 * diagonal);
}

double GeodesicField::Distance(double x, double y, int* goal) const {
  for (size_t g = 0; g < world_.goals.size(); ++g) {
    if (world_.goals[g].rect.Contains(x, y)) {
      if (goal != nullptr) *goal = static_cast<int>(g);
      return 0.0;
    }
  }
  const int i0 = static_cast<int>(std::floor((x - world_.bounds.x_min) / spacing_));
  const int j0 = static_cast<int>(std::floor((y - world_.bounds.y_min) / spacing_));
  const bool in_trap = InAnyTrap(world_, x, y);
  // The nearest ring of nodes first (the cell's corners), then one ring wider.
  for (int reach = 1; reach <= 2; ++reach) {
    double best = kInfinity;
    int best_goal = -1;
    for (int j = j0 - reach + 1; j <= j0 + reach; ++j) {
      for (int i = i0 - reach + 1; i <= i0 + reach; ++i) {
        if (i < 0 || j < 0 || i >= columns_ || j >= rows_) continue;
        const double d = distance_[Index(i, j)];
        if (!std::isfinite(d)) continue;
        const double nx = NodeX(i), ny = NodeY(j);
        if (TravelFraction(world_, x, y, nx - x, ny - y) < 1.0) continue;
        double total = d + std::hypot(nx - x, ny - y);
        if (!in_trap) {
          for (const WorldTrap& t : world_.traps) {
            if (t.rect.Contains(nx, ny)) total += TrapPenalty(t);
          }
        }
        if (total < best) {
          best = total;
          best_goal = goal_[Index(i, j)];
        }
      }
    }
    if (best_goal >= 0) {
      if (goal != nullptr) *goal = best_goal;
      return best;
    }
  }
  return kInfinity;
}

}  // namespace vts::domain
