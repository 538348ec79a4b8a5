#include "core/domain/map_picture.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vts::domain {
namespace {

constexpr int kRow = 18;       // legend row height
constexpr int kTitle = 20;     // legend title height
constexpr int kMarkWidth = 26;
constexpr double kEntryScale = 0.42;

void DrawMark(cv::Mat& image, cv::Point left, const LegendEntry& e) {
  const cv::Point right = left + cv::Point(kMarkWidth - 4, 0);
  const cv::Point centre = left + cv::Point(kMarkWidth / 2 - 2, 0);
  switch (e.mark) {
    case LegendMark::kDot:
      cv::circle(image, centre, 4, e.colour, cv::FILLED, cv::LINE_AA);
      break;
    case LegendMark::kRing:
      cv::circle(image, centre, 5, e.colour, 2, cv::LINE_AA);
      break;
    case LegendMark::kLine:
      cv::line(image, left, right, e.colour, 2, cv::LINE_AA);
      break;
    case LegendMark::kDottedLine:
      for (int x = 0; x <= kMarkWidth - 4; x += 6) {
        cv::circle(image, left + cv::Point(x, 0), 2, e.colour, cv::FILLED, cv::LINE_AA);
      }
      break;
    case LegendMark::kArrow:
      cv::arrowedLine(image, left, right, e.colour, 2, cv::LINE_AA, 0, 0.4);
      break;
    case LegendMark::kSwatch:
      cv::rectangle(image, left + cv::Point(0, -6), right + cv::Point(0, 6), e.colour, cv::FILLED);
      break;
  }
}

}  // namespace

std::vector<LegendEntry> LayerLegend(const MapLayers& layers) {
  std::vector<LegendEntry> entries;
  if (!layers.path.empty()) {
    entries.push_back({"true state", palette::kTrue, LegendMark::kDot});
    if (layers.path.size() > 1) {
      entries.push_back({"true path", palette::kTrue, LegendMark::kLine});
      entries.push_back({"start", palette::kTrue, LegendMark::kRing});
    }
  }
  if (!layers.belief_means.empty()) {
    entries.push_back({"belief mean path", palette::kBeliefMean, LegendMark::kDottedLine});
  }
  if (layers.belief != nullptr) {
    entries.push_back({"particles (area ~ weight)", palette::kParticle, LegendMark::kDot});
  }
  if (layers.planned_action.has_value()) {
    entries.push_back({"planned action", palette::kPlan, LegendMark::kArrow});
  }
  return entries;
}

cv::Size LegendSize(const std::vector<LegendEntry>& entries) {
  int text = 60;  // the title
  for (const LegendEntry& e : entries) {
    int baseline = 0;
    text = std::max(
        text, cv::getTextSize(e.label, cv::FONT_HERSHEY_SIMPLEX, kEntryScale, 1, &baseline).width);
  }
  return {8 + kMarkWidth + 4 + text + 8, kTitle + static_cast<int>(entries.size()) * kRow + 6};
}

cv::Rect DrawLegend(cv::Mat& image, cv::Point origin, const std::vector<LegendEntry>& entries) {
  const cv::Rect box(origin, LegendSize(entries));
  cv::rectangle(image, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(image, box, cv::Scalar(150, 150, 150), 1);
  PutLabel(image, "legend", origin + cv::Point(8, 15), 0.45);
  for (size_t i = 0; i < entries.size(); ++i) {
    const int y = origin.y + kTitle + static_cast<int>(i) * kRow + kRow / 2;
    DrawMark(image, cv::Point(origin.x + 8, y), entries[i]);
    PutLabel(image, entries[i].label, cv::Point(origin.x + 8 + kMarkWidth + 4, y + 5), kEntryScale);
  }
  return box;
}

void DrawMoveArrow(cv::Mat& image, cv::Point from, float dx, float dy, int length,
                   const cv::Scalar& colour, int thickness) {
  const float norm = std::hypot(dx, dy);
  if (norm <= 0.0f) return;
  const cv::Point to(from.x + static_cast<int>(std::lround(length * dx / norm)),
                     from.y - static_cast<int>(std::lround(length * dy / norm)));
  cv::arrowedLine(image, from, to, colour, thickness, cv::LINE_AA, 0, 0.35);
}

void PutLabel(cv::Mat& image, const std::string& text, cv::Point origin, double scale,
              const cv::Scalar& colour) {
  cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

int ParticleRadius(float w, float w_max) {
  const float share = w_max > 0.0f ? std::clamp(w / w_max, 0.0f, 1.0f) : 1.0f;
  return 1 + static_cast<int>(std::lround(3.0f * std::sqrt(share)));
}

}  // namespace vts::domain
