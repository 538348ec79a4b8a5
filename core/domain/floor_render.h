// File: floor_render.h
// Pictures of Floor Positioning for people: the map with its walls, wall bands (grey: the only
// places where the two floors look different), goals (green) and traps (red), and the layers of
// map_picture.h (true path, weighted particles, planned action, belief-mean path), as an OpenCV
// BGR image.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/domain/floor_positioning.h"
#include "core/domain/map_picture.h"

namespace vts::domain {

// (2·ppu + 20) × (ppu + 20) pixels: the 2×1 map and a 10-pixel margin.
cv::Mat RenderFloor(const FloorPositioning& floor, const MapLayers& layers,
                    int pixels_per_unit = 400);

// The map's own colours (goal, trap, wall band, wall), for the legend.
std::vector<LegendEntry> FloorLegend();

}  // namespace vts::domain
