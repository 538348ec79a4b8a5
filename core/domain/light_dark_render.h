// File: light_dark_render.h
// A picture of a 3D Light-Dark episode for humans (the `--render` views and the docs): the top-down
// hallway map — solid wall band, goal pocket green, trap pockets and extra traps red, the dark
// region shaded — with the layers of map_picture.h drawn on it (true path and pose with its heading,
// weighted particles, planned action, belief-mean path), and the agent's current 32×32 camera image
// upscaled beside it. OpenCV BGR8, ready for cv::imwrite.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/domain/light_dark.h"
#include "core/domain/map_picture.h"
#include "core/types.h"

namespace vts::domain {

struct LightDarkPictureOptions {
  int pixels_per_metre = 128;  // map is 8.5·ppm × 1.5·ppm (1088×192 by default)
  int image_scale = 6;         // the 32×32 view is shown at 32·scale (nearest neighbour)
};

// `image` may be null (the view's place stays empty). The path's states are (x, y, θ).
cv::Mat DrawLightDark(const LightDark& domain, const MapLayers& layers, const Observation* image,
                      const LightDarkPictureOptions& options = {});

// The map's own colours (goal, trap, dark region, wall band, heading), for the legend.
std::vector<LegendEntry> LightDarkLegend();

// Just the camera image, RGB8 HWC → upscaled BGR8 (nearest neighbour).
cv::Mat ObservationToBgr(const Observation& image, int scale = 1);

}  // namespace vts::domain
