// File: world_render.h
// Pictures of a user's world for people: the map picture (image worlds) or a plain floor, the
// noise regions (tinted: where the sensor is sharper or noisier), the walls, goals (green) and
// traps (red, darker when terminal), and the layers of map_picture.h (true path, weighted
// particles, planned action, belief-mean path); for an image world the camera observation beside
// the map. An OpenCV BGR image.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/domain/map_picture.h"
#include "core/domain/world.h"

namespace vts::domain {

// The map's longer side is `long_side` pixels, plus a 10-pixel margin.
cv::Mat RenderWorld(const World& world, const MapLayers& layers, const Observation* observation,
                    int long_side = 800);

// The map's own colours, for the legend.
std::vector<LegendEntry> WorldLegend(const World& world);

}  // namespace vts::domain
