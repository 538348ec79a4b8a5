// File: light_dark_render.cc
// Draws the top-down Light-Dark picture. Map y grows north, image rows grow down, so the map is
// flipped: row = (kWidth - y)·ppm.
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

const cv::Scalar kLight(235, 235, 235), kDark(165, 165, 165), kWall(30, 30, 30),
    kGoal(60, 200, 60), kTrap(60, 60, 220), kHeading(0, 0, 0);

}  // namespace

cv::Mat ObservationToBgr(const Observation& image, int scale) {
  if (!image.is_image() || image.channels != 3) return cv::Mat();
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (scale > 1) cv::resize(bgr, bgr, cv::Size(), scale, scale, cv::INTER_NEAREST);
  return bgr;
}

cv::Mat DrawLightDark(const LightDark& domain, const MapLayers& layers, const Observation* image,
                      const LightDarkPictureOptions& options) {
  const MapFrame f{options.pixels_per_metre};
  const int map_w = static_cast<int>(std::lround(Hallway::kLength * f.ppm));
  const int map_h = static_cast<int>(std::lround(Hallway::kWidth * f.ppm));
  const int view = LightDark::kImageSize * options.image_scale;
  const int gap = 8;
  cv::Mat canvas(std::max(map_h, view), map_w + gap + view, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::Mat map = canvas(cv::Rect(0, 0, map_w, map_h));
  map.setTo(kLight);
  // Dark region (y <= 0.75), then the solid band and the pockets cut into it.
  map(f.Box(Rect{0, 0, Hallway::kLength, LightDark::kDarkY})).setTo(kDark);
  map(f.Box(Rect{0, 0, Hallway::kLength, Hallway::kBand})).setTo(kWall);
  for (const Hallway::Pocket& p : Hallway::kPockets) {
    map(f.Box(Rect{p.x0, 0, p.x1 - p.x0, Hallway::kBand}))
        .setTo(p.kind == Hallway::PocketKind::kGoal ? kGoal : kTrap);
  }
  for (size_t k = 2; k < domain.traps().size(); ++k) {  // the extra (spurious) traps
    cv::rectangle(map, f.Box(domain.traps()[k]), kTrap, 2);
  }
  cv::rectangle(map, f.Box(domain.task().goal), cv::Scalar(0, 140, 0), 2);
  const std::vector<Eigen::RowVectorXf>& path = layers.path;
  for (size_t t = 1; t < path.size(); ++t) {
    cv::line(map, f.At(path[t - 1][0], path[t - 1][1]), f.At(path[t][0], path[t][1]),
             palette::kTrue, 2, cv::LINE_AA);
  }
  if (path.size() > 1) {
    cv::circle(map, f.At(path.front()[0], path.front()[1]), 6, palette::kTrue, 2, cv::LINE_AA);
  }
  if (!path.empty()) {
    const Eigen::RowVectorXf& pose = path.back();
    const cv::Point here = f.At(pose[0], pose[1]);
    cv::circle(map, here, 6, palette::kTrue, cv::FILLED, cv::LINE_AA);
    DrawMoveArrow(map, here, std::cos(pose[2]), std::sin(pose[2]), 16, kHeading, 2);
    if (layers.planned_action.has_value()) {
      const Eigen::VectorXf move = domain.ActionVector(*layers.planned_action);
      DrawMoveArrow(map, here, move[0], move[1], 40, palette::kPlan, 3);
    }
  }
  // Particles over the true state and the plan: a belief that is right must still be visible.
  if (const ParticleSet* belief = layers.belief) {
    const float w_max = belief->size() > 0 ? belief->weights.maxCoeff() : 0.0f;
    for (int i = 0; i < belief->size(); ++i) {
      cv::circle(map, f.At(belief->states(i, 0), belief->states(i, 1)),
                 ParticleRadius(belief->weights[i], w_max), palette::kParticle, cv::FILLED,
                 cv::LINE_AA);
    }
  }
  for (const Eigen::RowVectorXf& mean : layers.belief_means) {
    cv::circle(map, f.At(mean[0], mean[1]), 2, palette::kBeliefMean, cv::FILLED, cv::LINE_AA);
  }
  if (image != nullptr) {
    const cv::Mat bgr = ObservationToBgr(*image, options.image_scale);
    if (!bgr.empty() && bgr.rows == view && bgr.cols == view) {
      bgr.copyTo(canvas(cv::Rect(map_w + gap, 0, view, view)));
    }
  }
  return canvas;
}

std::vector<LegendEntry> LightDarkLegend() {
  return {{"goal pocket", kGoal, LegendMark::kSwatch},
          {"trap", kTrap, LegendMark::kSwatch},
          {"dark (noisy camera)", kDark, LegendMark::kSwatch},
          {"solid wall", kWall, LegendMark::kSwatch},
          {"heading (camera)", kHeading, LegendMark::kArrow}};
}

}  // namespace vts::domain
