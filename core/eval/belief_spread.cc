#include "core/eval/belief_spread.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "absl/strings/str_format.h"
#include "core/domain/map_picture.h"

namespace vts::eval {

double PositionSpread(const ParticleSet& belief) {
  if (belief.size() == 0) return 0.0;
  const Eigen::RowVectorXf mean = belief.Mean();
  double sum = 0.0;
  for (int i = 0; i < belief.size(); ++i) {
    const double dx = belief.states(i, 0) - mean[0], dy = belief.states(i, 1) - mean[1];
    sum += belief.weights[i] * (dx * dx + dy * dy);
  }
  return std::sqrt(sum);
}

BeliefSpread MeasureBeliefSpread(const domain::Domain& domain, const EpisodeTrace& trace) {
  BeliefSpread series;
  for (size_t t = 0; t < trace.beliefs.size() && t < trace.true_states.size(); ++t) {
    series.spread.push_back(PositionSpread(trace.beliefs[t]));
    series.error.push_back(domain.BeliefError(trace.beliefs[t].Mean(), trace.true_states[t]));
  }
  return series;
}

void DrawBeliefSpreadPlot(const BeliefSpread& series, cv::Mat& image, const cv::Rect& area) {
  using domain::PutLabel;
  const int left = 44, right = 10, top = 56, bottom = 24;
  const cv::Rect plot(area.x + left, area.y + top, area.width - left - right,
                      area.height - top - bottom);
  PutLabel(image, "belief over the steps", {area.x, area.y + 14}, 0.45);
  PutLabel(image, "spread: RMS particle distance to the mean", {area.x, area.y + 31},
           0.4, domain::palette::kParticle);
  PutLabel(image, "error: mean's distance to the true state", {area.x, area.y + 47}, 0.4,
           domain::palette::kTrue);
  cv::rectangle(image, plot, cv::Scalar(150, 150, 150), 1);
  const size_t n = std::max(series.spread.size(), series.error.size());
  double y_max = 0.0;
  for (double v : series.spread) y_max = std::max(y_max, v);
  for (double v : series.error) y_max = std::max(y_max, v);
  if (y_max <= 0.0) y_max = 1.0;
  y_max *= 1.05;
  PutLabel(image, absl::StrFormat("%.2f", y_max), {area.x + 2, plot.y + 10}, 0.38);
  PutLabel(image, "0", {area.x + left - 14, plot.y + plot.height}, 0.38);
  PutLabel(image, "step 0", {plot.x, plot.y + plot.height + 16}, 0.38);
  if (n > 1) {
    const std::string last = absl::StrFormat("%d", static_cast<int>(n) - 1);
    PutLabel(image, last, {plot.x + plot.width - 8 * static_cast<int>(last.size()),
                           plot.y + plot.height + 16}, 0.38);
  }
  auto at = [&](size_t t, double v) {
    const double fx = n > 1 ? static_cast<double>(t) / static_cast<double>(n - 1) : 0.0;
    return cv::Point(plot.x + static_cast<int>(std::lround(fx * (plot.width - 1))),
                     plot.y + plot.height - 1 -
                         static_cast<int>(std::lround(v / y_max * (plot.height - 1))));
  };
  for (const auto& [values, colour] : {std::pair{&series.spread, domain::palette::kParticle},
                                       {&series.error, domain::palette::kTrue}}) {
    for (size_t t = 1; t < values->size(); ++t) {
      cv::line(image, at(t - 1, (*values)[t - 1]), at(t, (*values)[t]), colour, 2, cv::LINE_AA);
    }
    if (values->size() == 1) cv::circle(image, at(0, values->front()), 2, colour, cv::FILLED);
  }
}

}  // namespace vts::eval
