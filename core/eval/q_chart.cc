#include "core/eval/q_chart.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "absl/strings/str_format.h"
#include "core/domain/map_picture.h"

namespace vts::eval {
namespace {

constexpr int kTitle = 22;
constexpr int kRow = 17;
constexpr int kLabelWidth = 30;  // compass name
constexpr int kGlyphWidth = 22;  // direction arrow
constexpr int kValueWidth = 118;  // "-123.4  n 1234"
constexpr int kMaxBarWidth = 220;
const cv::Scalar kOtherBar(175, 175, 175);

const planner::RootActionStats* Find(const planner::PlanResult& plan, int action) {
  for (const auto& r : plan.root_actions) {
    if (r.action == action) return &r;
  }
  return nullptr;
}

}  // namespace

std::string CompassName(const domain::Domain& domain, int action) {
  static constexpr std::array<const char*, 8> kNames{"E", "NE", "N", "NW", "W", "SW", "S", "SE"};
  const Eigen::VectorXf move = domain.ActionVector(action);
  if (move.size() < 2 || (move[0] == 0.0f && move[1] == 0.0f)) {
    return absl::StrFormat("a%d", action);
  }
  const double sector = std::atan2(move[1], move[0]) / (M_PI / 4.0);
  return kNames[static_cast<size_t>((std::lround(sector) % 8 + 8) % 8)];
}

int RootActionChartHeight(const domain::Domain& domain) {
  return kTitle + domain.spec().num_actions * kRow;
}

void DrawRootActionChart(const domain::Domain& domain, const planner::PlanResult& plan,
                         cv::Mat& image, cv::Point origin, int width) {
  using domain::PutLabel;
  PutLabel(image, "root actions: Q value, visits n", origin + cv::Point(0, 14), 0.45);
  const int actions = domain.spec().num_actions;
  if (plan.root_actions.empty()) {
    PutLabel(image, plan.fallback ? "no simulation finished: greedy fallback"
                                  : "no search tree (greedy planner)",
             origin + cv::Point(0, kTitle + 14), 0.42);
    return;
  }
  // Bars span the lowest to the highest Q (the lowest keeps a stub): the values that matter are
  // often close together and far from zero (Light-Dark's all lie near the goal reward).
  double lo = plan.root_actions.front().q, hi = lo;
  for (const auto& r : plan.root_actions) lo = std::min(lo, r.q), hi = std::max(hi, r.q);
  const double range = std::max(hi - lo, 1e-6);
  lo -= 0.1 * range;
  const int bar_x = origin.x + kLabelWidth + kGlyphWidth;
  const int bar_w = std::clamp(width - kLabelWidth - kGlyphWidth - kValueWidth, 20, kMaxBarWidth);
  auto length = [&](double q) {
    return std::max(2, static_cast<int>(std::lround((q - lo) / (hi - lo) * bar_w)));
  };
  const int top = origin.y + kTitle;
  for (int a = 0; a < actions; ++a) {
    const int y = top + a * kRow;
    const bool chosen = a == plan.action;
    const cv::Scalar colour = chosen ? domain::palette::kPlan : domain::palette::kText;
    PutLabel(image, CompassName(domain, a), {origin.x, y + 12}, 0.42, colour);
    const Eigen::VectorXf move = domain.ActionVector(a);
    domain::DrawMoveArrow(image, {origin.x + kLabelWidth + 2, y + 7}, move[0], move[1], 9, colour,
                          1);
    const planner::RootActionStats* stats = Find(plan, a);
    const cv::Point value_at(bar_x + bar_w + 6, y + 12);
    if (stats == nullptr) {
      PutLabel(image, "not tried", value_at, 0.4, cv::Scalar(120, 120, 120));
      continue;
    }
    cv::rectangle(image, cv::Rect(bar_x, y + 2, length(stats->q), 11),
                  chosen ? domain::palette::kPlan : kOtherBar, cv::FILLED);
    PutLabel(image, absl::StrFormat("%.1f  n %d", stats->q, stats->visits), value_at, 0.4, colour);
  }
}

}  // namespace vts::eval
