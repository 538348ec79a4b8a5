// File: light_dark_render.h
// A picture of a 3D Light-Dark episode for humans (the `--render` views and the docs): the top-down
// hallway map — solid wall band, goal pocket green, trap pockets and extra traps red, the dark
// region shaded — with the particles and the true pose (heading arrow) drawn on it, and the agent's
// current 32×32 camera image upscaled beside it. OpenCV BGR8, ready for cv::imwrite.
#pragma once

#include <opencv2/core.hpp>

#include "core/domain/light_dark.h"
#include "core/types.h"

namespace vts::domain {

struct LightDarkPictureOptions {
  int pixels_per_metre = 128;  // map is 8.5·ppm × 1.5·ppm (1088×192 by default)
  int image_scale = 6;         // the 32×32 view is shown at 32·scale (nearest neighbour)
};

// `belief` and `image` may be null (nothing drawn for them). `true_state` is (x, y, θ).
cv::Mat DrawLightDark(const LightDark& domain, const ParticleSet* belief, StateRow true_state,
                      const Observation* image, const LightDarkPictureOptions& options = {});

// Just the camera image, RGB8 HWC → upscaled BGR8 (nearest neighbour).
cv::Mat ObservationToBgr(const Observation& image, int scale = 1);

}  // namespace vts::domain
