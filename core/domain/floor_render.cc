#include "core/domain/floor_render.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace vts::domain {
namespace {

const cv::Scalar kWall(40, 40, 40), kBand(225, 225, 225), kGoal(120, 210, 120),
    kTrap(110, 110, 230);

}  // namespace

cv::Mat RenderFloor(const FloorPositioning& floor, const MapLayers& layers, int ppu) {
  const int margin = 10;
  const int width = static_cast<int>(FloorPositioning::kWidth * ppu) + 2 * margin;
  const int height = static_cast<int>(FloorPositioning::kHeight * ppu) + 2 * margin;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  // Map y grows upwards, image rows downwards.
  auto px = [&](float x, float y) {
    return cv::Point(margin + static_cast<int>(x * ppu),
                     height - margin - static_cast<int>(y * ppu));
  };
  for (const auto& [lo, hi] : {std::pair{0.0f, 0.1f}, {0.4f, 0.6f}, {0.9f, 1.0f}}) {
    cv::rectangle(image, px(0, hi), px(FloorPositioning::kWidth, lo), kBand, cv::FILLED);
  }
  auto draw_disc = [&](const Disc& d, const cv::Scalar& colour) {
    cv::circle(image, px(d.x, d.y), static_cast<int>(d.radius * ppu), colour, cv::FILLED,
               cv::LINE_AA);
  };
  for (int floor_id = 0; floor_id < 2; ++floor_id) {
    draw_disc(floor.GoalFor(floor_id == 0 ? 0.25f : 0.75f), kGoal);
  }
  for (const Disc& trap : floor.traps()) draw_disc(trap, kTrap);
  cv::rectangle(image, px(0, FloorPositioning::kHeight), px(FloorPositioning::kWidth, 0), kWall, 3);
  cv::line(image, px(0, FloorPositioning::kMiddleWall),
           px(FloorPositioning::kWidth, FloorPositioning::kMiddleWall), kWall, 3);
  for (const auto& w : FloorPositioning::kShortWalls) {
    cv::line(image, px(w.x, w.y_lo), px(w.x, w.y_hi), kWall, 3);
  }
  const std::vector<Eigen::RowVectorXf>& path = layers.path;
  for (size_t t = 1; t < path.size(); ++t) {
    cv::line(image, px(path[t - 1][0], path[t - 1][1]), px(path[t][0], path[t][1]),
             palette::kTrue, 2, cv::LINE_AA);
  }
  if (path.size() > 1) {
    cv::circle(image, px(path.front()[0], path.front()[1]), 6, palette::kTrue, 2, cv::LINE_AA);
  }
  if (!path.empty()) {
    const cv::Point here = px(path.back()[0], path.back()[1]);
    cv::circle(image, here, 6, palette::kTrue, cv::FILLED, cv::LINE_AA);
    if (layers.planned_action.has_value()) {
      const Eigen::VectorXf move = floor.ActionVector(*layers.planned_action);
      DrawMoveArrow(image, here, move[0], move[1], std::max(30, ppu / 9), palette::kPlan, 3);
    }
  }
  // Particles over the true state and the plan: a belief that is right must still be visible.
  if (const ParticleSet* belief = layers.belief) {
    const float w_max = belief->size() > 0 ? belief->weights.maxCoeff() : 0.0f;
    for (int i = 0; i < belief->size(); ++i) {
      cv::circle(image, px(belief->states(i, 0), belief->states(i, 1)),
                 ParticleRadius(belief->weights[i], w_max), palette::kParticle, cv::FILLED,
                 cv::LINE_AA);
    }
  }
  for (const Eigen::RowVectorXf& mean : layers.belief_means) {
    cv::circle(image, px(mean[0], mean[1]), 2, palette::kBeliefMean, cv::FILLED, cv::LINE_AA);
  }
  return image;
}

std::vector<LegendEntry> FloorLegend() {
  return {{"goal (of each floor)", kGoal, LegendMark::kSwatch},
          {"trap", kTrap, LegendMark::kSwatch},
          {"wall band (floors differ)", kBand, LegendMark::kSwatch},
          {"wall", kWall, LegendMark::kLine}};
}

}  // namespace vts::domain
