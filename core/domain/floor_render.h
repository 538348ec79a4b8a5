// File: floor_render.h
// Pictures of Floor Positioning for people: the map with its walls, goals (green) and traps (red),
// the true path so far (blue) and the belief's particles (orange), as an OpenCV BGR image.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/domain/floor_positioning.h"

namespace vts::domain {

// `path` holds the true states up to now (the last one is the current state).
cv::Mat RenderFloor(const FloorPositioning& floor, const std::vector<Eigen::RowVectorXf>& path,
                    const ParticleSet& particles, int pixels_per_unit = 400);

}  // namespace vts::domain
