#include "core/domain/floor_render.h"

#include <opencv2/imgproc.hpp>

namespace vts::domain {

cv::Mat RenderFloor(const FloorPositioning& floor, const std::vector<Eigen::RowVectorXf>& path,
                    const ParticleSet& particles, int ppu) {
  const int margin = 10;
  const int width = static_cast<int>(FloorPositioning::kWidth * ppu) + 2 * margin;
  const int height = static_cast<int>(FloorPositioning::kHeight * ppu) + 2 * margin;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  // Map y grows upwards, image rows downwards.
  auto px = [&](float x, float y) {
    return cv::Point(margin + static_cast<int>(x * ppu),
                     height - margin - static_cast<int>(y * ppu));
  };
  const cv::Scalar wall(40, 40, 40), band(235, 235, 235);
  for (const auto& [lo, hi] : {std::pair{0.0f, 0.1f}, {0.4f, 0.6f}, {0.9f, 1.0f}}) {
    cv::rectangle(image, px(0, hi), px(FloorPositioning::kWidth, lo), band, cv::FILLED);
  }
  auto draw_disc = [&](const Disc& d, const cv::Scalar& colour) {
    cv::circle(image, px(d.x, d.y), static_cast<int>(d.radius * ppu), colour, cv::FILLED,
               cv::LINE_AA);
  };
  for (int floor_id = 0; floor_id < 2; ++floor_id) {
    draw_disc(floor.GoalFor(floor_id == 0 ? 0.25f : 0.75f), cv::Scalar(120, 210, 120));
  }
  for (const Disc& trap : floor.traps()) draw_disc(trap, cv::Scalar(110, 110, 230));
  cv::rectangle(image, px(0, FloorPositioning::kHeight), px(FloorPositioning::kWidth, 0), wall, 3);
  cv::line(image, px(0, FloorPositioning::kMiddleWall),
           px(FloorPositioning::kWidth, FloorPositioning::kMiddleWall), wall, 3);
  for (const auto& w : FloorPositioning::kShortWalls) {
    cv::line(image, px(w.x, w.y_lo), px(w.x, w.y_hi), wall, 3);
  }
  for (int i = 0; i < particles.size(); ++i) {
    cv::circle(image, px(particles.states(i, 0), particles.states(i, 1)), 3,
               cv::Scalar(0, 140, 255), cv::FILLED, cv::LINE_AA);
  }
  for (size_t t = 1; t < path.size(); ++t) {
    cv::line(image, px(path[t - 1][0], path[t - 1][1]), px(path[t][0], path[t][1]),
             cv::Scalar(200, 80, 0), 2, cv::LINE_AA);
  }
  if (!path.empty()) {
    cv::circle(image, px(path.back()[0], path.back()[1]), 6, cv::Scalar(200, 80, 0), cv::FILLED,
               cv::LINE_AA);
  }
  return image;
}

}  // namespace vts::domain
