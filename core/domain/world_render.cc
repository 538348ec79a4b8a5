#include "core/domain/world_render.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace vts::domain {
namespace {

const cv::Scalar kWall(40, 40, 40), kGoal(120, 210, 120), kTrap(110, 110, 230),
    kTerminalTrap(40, 40, 170), kNoise(200, 235, 250), kFloor(255, 255, 255);

}  // namespace

cv::Mat RenderWorld(const World& domain, const MapLayers& layers, const Observation* observation,
                    int long_side) {
  const WorldSpec& w = domain.world();
  const int margin = 10;
  const double scale = long_side / std::max(w.bounds.width(), w.bounds.height());
  const int map_w = static_cast<int>(w.bounds.width() * scale + 0.5);
  const int map_h = static_cast<int>(w.bounds.height() * scale + 0.5);
  const bool camera = observation != nullptr && observation->is_image();
  const int view = camera ? std::min(map_h, 256) : 0;
  cv::Mat canvas(map_h + 2 * margin, map_w + 2 * margin + (camera ? view + margin : 0), CV_8UC3,
                 kFloor);
  cv::Mat map = canvas(cv::Rect(margin, margin, map_w, map_h));
  // Map y grows upwards, image rows downwards.
  const auto at = [&](double x, double y) {
    return cv::Point(static_cast<int>((x - w.bounds.x_min) * scale),
                     static_cast<int>((w.bounds.y_max - y) * scale));
  };
  const auto box = [&](const WorldRect& r) { return cv::Rect(at(r.x_min, r.y_max), at(r.x_max, r.y_min)); };
  if (w.sensor == SensorType::kImage) {
    cv::Mat rgb(w.image.map_height, w.image.map_width, CV_8UC3,
                const_cast<uint8_t*>(w.image.map_rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::resize(bgr, map, map.size(), 0, 0, cv::INTER_NEAREST);
  }
  for (const NoiseRegion& region : w.noise_regions) {
    if (w.sensor == SensorType::kImage) {
      cv::rectangle(map, box(region.rect), kNoise, 2);
    } else {
      cv::rectangle(map, box(region.rect), kNoise, cv::FILLED);
    }
  }
  for (const WorldGoal& g : w.goals) cv::rectangle(map, box(g.rect), kGoal, cv::FILLED);
  for (const WorldTrap& t : w.traps) {
    cv::rectangle(map, box(t.rect), t.terminal ? kTerminalTrap : kTrap, cv::FILLED);
  }
  for (const WorldRect& wall : w.walls) cv::rectangle(map, box(wall), kWall, cv::FILLED);
  cv::rectangle(map, cv::Rect(0, 0, map_w, map_h), kWall, 3);
  const std::vector<Eigen::RowVectorXf>& path = layers.path;
  for (size_t t = 1; t < path.size(); ++t) {
    cv::line(map, at(path[t - 1][0], path[t - 1][1]), at(path[t][0], path[t][1]), palette::kTrue,
             2, cv::LINE_AA);
  }
  if (path.size() > 1) {
    cv::circle(map, at(path.front()[0], path.front()[1]), 6, palette::kTrue, 2, cv::LINE_AA);
  }
  if (!path.empty()) {
    const cv::Point here = at(path.back()[0], path.back()[1]);
    cv::circle(map, here, 6, palette::kTrue, cv::FILLED, cv::LINE_AA);
    if (layers.planned_action.has_value()) {
      const Eigen::VectorXf move = domain.ActionVector(*layers.planned_action);
      DrawMoveArrow(map, here, move[0], move[1], 40, palette::kPlan, 3);
    }
  }
  // Particles over the true state and the plan: a belief that is right must still be visible.
  if (const ParticleSet* belief = layers.belief) {
    const float w_max = belief->size() > 0 ? belief->weights.maxCoeff() : 0.0f;
    for (int i = 0; i < belief->size(); ++i) {
      cv::circle(map, at(belief->states(i, 0), belief->states(i, 1)),
                 ParticleRadius(belief->weights[i], w_max), palette::kParticle, cv::FILLED,
                 cv::LINE_AA);
    }
  }
  for (const Eigen::RowVectorXf& mean : layers.belief_means) {
    cv::circle(map, at(mean[0], mean[1]), 2, palette::kBeliefMean, cv::FILLED, cv::LINE_AA);
  }
  if (camera) {
    cv::Mat rgb(observation->height, observation->width, CV_8UC3,
                const_cast<uint8_t*>(observation->pixels.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::resize(bgr, canvas(cv::Rect(map_w + 2 * margin, margin, view, view)), cv::Size(view, view),
               0, 0, cv::INTER_NEAREST);
  }
  return canvas;
}

std::vector<LegendEntry> WorldLegend(const World& world) {
  std::vector<LegendEntry> entries = {{"goal", kGoal, LegendMark::kSwatch},
                                      {"trap", kTrap, LegendMark::kSwatch}};
  bool terminal = false;
  for (const WorldTrap& t : world.world().traps) terminal = terminal || t.terminal;
  if (terminal) entries.push_back({"trap that ends the episode", kTerminalTrap, LegendMark::kSwatch});
  if (!world.world().noise_regions.empty()) {
    entries.push_back({"noise region", kNoise, LegendMark::kSwatch});
  }
  entries.push_back({"wall", kWall, LegendMark::kSwatch});
  return entries;
}

}  // namespace vts::domain
