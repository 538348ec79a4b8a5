// File: world_geometry.h
// The geometry of a WorldSpec, in double: where a straight move stops (the first wall or bounds
// face it meets, on that face), how far a ray reaches, and which points a robot may occupy. The
// solid is the interior of the union of the walls and everything beyond the bounds, so a robot
// may stand on a face but never inside, and walls that touch each other or the bounds leave no
// zero-width seam to slip through (a point between two abutting walls is inside the solid). The World domain, its sensor, the
// geodesic field and the analytic model all ask these questions here, so they cannot disagree.
#pragma once

#include <Eigen/Core>

#include "core/domain/world_spec.h"

namespace vts::domain {

// Inside the closed bounds and outside the solid (the interior of the union of the walls).
bool IsFreePoint(const WorldSpec& world, double x, double y);

// The fraction t in [0, 1] of the segment (x, y) → (x + dx, y + dy) that a robot travels before
// it meets a wall's face or the bounds (1 when nothing is in the way, 0 when it starts on a face
// and moves into the wall).
double TravelFraction(const WorldSpec& world, double x, double y, double dx, double dy);

// Distance from (x, y) along the direction `angle` (radians, counter-clockwise from +x) to the
// nearest wall face or bound, at most `max_range`.
double RayDistance(const WorldSpec& world, double x, double y, double angle, double max_range);

// The state as the project stores it (float) for a free point (x, y) reached from the stored
// state `from`: the nearest float point, moved by single ulps towards `from` while rounding put
// it outside the bounds or inside a wall.
Eigen::Vector2f StoreState(const WorldSpec& world, double x, double y, const Eigen::Vector2f& from);

}  // namespace vts::domain
