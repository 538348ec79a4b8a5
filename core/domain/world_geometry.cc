#include "core/domain/world_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace vts::domain {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The solid rectangles that can matter inside `box` (closed): the walls that touch it and the
// four half-planes beyond the bounds, as rectangles reaching to infinity.
void Obstacles(const WorldSpec& w, const WorldRect& box, std::vector<WorldRect>& out) {
  out.clear();
  const WorldRect& b = w.bounds;
  const WorldRect outside[4] = {{-kInf, -kInf, b.x_min, kInf},
                                {b.x_max, -kInf, kInf, kInf},
                                {-kInf, -kInf, kInf, b.y_min},
                                {-kInf, b.y_max, kInf, kInf}};
  const auto touches = [&](const WorldRect& r) {
    return r.x_min <= box.x_max && r.x_max >= box.x_min && r.y_min <= box.y_max &&
           r.y_max >= box.y_min;
  };
  for (const WorldRect& r : outside) {
    if (touches(r)) out.push_back(r);
  }
  for (const WorldRect& r : w.walls) {
    if (touches(r)) out.push_back(r);
  }
}

// Whether (x, y) lies in the interior of the union of `solids`: each of the four quadrants
// around it is covered near it by a closed rectangle that holds the point.
bool InInterior(const std::vector<WorldRect>& solids, double x, double y) {
  bool quadrant[2][2] = {{false, false}, {false, false}};
  for (const WorldRect& r : solids) {
    if (!r.Contains(x, y)) continue;
    const bool left = r.x_min < x, right = r.x_max > x, down = r.y_min < y, up = r.y_max > y;
    quadrant[0][0] = quadrant[0][0] || (left && down);
    quadrant[0][1] = quadrant[0][1] || (left && up);
    quadrant[1][0] = quadrant[1][0] || (right && down);
    quadrant[1][1] = quadrant[1][1] || (right && up);
  }
  return quadrant[0][0] && quadrant[0][1] && quadrant[1][0] && quadrant[1][1];
}

// The first t in [0, t_max] from which (x, y) + t (dx, dy) would go on into the solid, or t_max.
// Between consecutive crossings of the solids' edge lines the path is either solid or free, so
// the midpoint of each piece decides it.
double FirstBlockedTime(const WorldSpec& w, double x, double y, double dx, double dy,
                        double t_max) {
  const WorldRect box{std::min(x, x + t_max * dx), std::min(y, y + t_max * dy),
                      std::max(x, x + t_max * dx), std::max(y, y + t_max * dy)};
  thread_local std::vector<WorldRect> solids;
  thread_local std::vector<double> times;
  Obstacles(w, box, solids);
  times.assign({0.0, t_max});
  const auto add = [&](double line, double p, double d) {
    if (d == 0.0 || !std::isfinite(line)) return;
    const double t = (line - p) / d;
    if (t > 0.0 && t < t_max) times.push_back(t);
  };
  for (const WorldRect& r : solids) {
    add(r.x_min, x, dx);
    add(r.x_max, x, dx);
    add(r.y_min, y, dy);
    add(r.y_max, y, dy);
  }
  std::sort(times.begin(), times.end());
  for (size_t k = 0; k + 1 < times.size(); ++k) {
    if (times[k + 1] <= times[k]) continue;
    const double mid = 0.5 * (times[k] + times[k + 1]);
    if (InInterior(solids, x + mid * dx, y + mid * dy)) return times[k];
  }
  return t_max;
}

}  // namespace

bool IsFreePoint(const WorldSpec& world, double x, double y) {
  thread_local std::vector<WorldRect> solids;
  Obstacles(world, {x, y, x, y}, solids);
  return !InInterior(solids, x, y);
}

double TravelFraction(const WorldSpec& world, double x, double y, double dx, double dy) {
  if (dx == 0.0 && dy == 0.0) return 1.0;
  return FirstBlockedTime(world, x, y, dx, dy, 1.0);
}

double RayDistance(const WorldSpec& world, double x, double y, double angle, double max_range) {
  return FirstBlockedTime(world, x, y, std::cos(angle), std::sin(angle), max_range);
}

Eigen::Vector2f StoreState(const WorldSpec& world, double x, double y, const Eigen::Vector2f& from) {
  Eigen::Vector2f s(static_cast<float>(x), static_cast<float>(y));
  for (int i = 0; i < 64 && !IsFreePoint(world, s[0], s[1]); ++i) {
    s[0] = std::nextafter(s[0], from[0]);
    s[1] = std::nextafter(s[1], from[1]);
  }
  return IsFreePoint(world, s[0], s[1]) ? s : from;
}

}  // namespace vts::domain
