// File: light_dark_render.cc
// Draws the top-down Light-Dark picture. Map y grows north, image rows grow down, so the map is
// flipped: row = (kWidth - y)·ppm. Particles are dots whose radius grows with their weight.
#include "core/domain/light_dark_render.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vts::domain {
namespace {

struct MapFrame {
  int ppm;
  cv::Point At(float x, float y) const {
    return {static_cast<int>(std::lround(x * ppm)),
            static_cast<int>(std::lround((Hallway::kWidth - y) * ppm))};
  }
  cv::Rect Box(const Rect& r) const {
    const cv::Point a = At(r.x, r.y + r.height), b = At(r.x + r.width, r.y);
    return {a, b};
  }
};

}  // namespace

cv::Mat ObservationToBgr(const Observation& image, int scale) {
  if (!image.is_image() || image.channels != 3) return cv::Mat();
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (scale > 1) cv::resize(bgr, bgr, cv::Size(), scale, scale, cv::INTER_NEAREST);
  return bgr;
}

cv::Mat DrawLightDark(const LightDark& domain, const ParticleSet* belief, StateRow true_state,
                      const Observation* image, const LightDarkPictureOptions& options) {
  const MapFrame f{options.pixels_per_metre};
  const int map_w = static_cast<int>(std::lround(Hallway::kLength * f.ppm));
  const int map_h = static_cast<int>(std::lround(Hallway::kWidth * f.ppm));
  const int view = LightDark::kImageSize * options.image_scale;
  const int gap = 8;
  cv::Mat canvas(std::max(map_h, view), map_w + gap + view, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::Mat map = canvas(cv::Rect(0, 0, map_w, map_h));
  map.setTo(cv::Scalar(235, 235, 235));
  // Dark region (y <= 0.75), then the solid band and the pockets cut into it.
  map(f.Box(Rect{0, 0, Hallway::kLength, LightDark::kDarkY})).setTo(cv::Scalar(160, 160, 160));
  map(f.Box(Rect{0, 0, Hallway::kLength, Hallway::kBand})).setTo(cv::Scalar(30, 30, 30));
  for (const Hallway::Pocket& p : Hallway::kPockets) {
    const cv::Scalar colour = p.kind == Hallway::PocketKind::kGoal ? cv::Scalar(60, 200, 60)
                                                                   : cv::Scalar(60, 60, 220);
    map(f.Box(Rect{p.x0, 0, p.x1 - p.x0, Hallway::kBand})).setTo(colour);
  }
  for (size_t k = 2; k < domain.traps().size(); ++k) {  // the extra (spurious) traps
    cv::rectangle(map, f.Box(domain.traps()[k]), cv::Scalar(60, 60, 220), 2);
  }
  cv::rectangle(map, f.Box(domain.task().goal), cv::Scalar(0, 140, 0), 2);
  if (belief != nullptr) {
    const float wmax = belief->size() > 0 ? belief->weights.maxCoeff() : 1.0f;
    for (int i = 0; i < belief->size(); ++i) {
      const float w = wmax > 0 ? belief->weights[i] / wmax : 1.0f;
      const int r = 1 + static_cast<int>(std::lround(2.0f * std::sqrt(std::max(w, 0.0f))));
      cv::circle(map, f.At(belief->states(i, 0), belief->states(i, 1)), r,
                 cv::Scalar(200, 90, 20), cv::FILLED);
    }
  }
  const cv::Point pose = f.At(true_state[0], true_state[1]);
  const cv::Point tip = f.At(true_state[0] + 0.25f * std::cos(true_state[2]),
                             true_state[1] + 0.25f * std::sin(true_state[2]));
  cv::arrowedLine(map, pose, tip, cv::Scalar(0, 0, 0), 2, cv::LINE_AA, 0, 0.35);
  cv::circle(map, pose, 6, cv::Scalar(0, 200, 255), cv::FILLED);
  if (image != nullptr) {
    const cv::Mat bgr = ObservationToBgr(*image, options.image_scale);
    if (!bgr.empty() && bgr.rows == view && bgr.cols == view) {
      bgr.copyTo(canvas(cv::Rect(map_w + gap, 0, view, view)));
    }
  }
  return canvas;
}

}  // namespace vts::domain
