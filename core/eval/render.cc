#include "core/eval/render.h"

#include <filesystem>
#include <numeric>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/domain/floor_render.h"
#include "core/domain/light_dark_render.h"
#include "core/domain/map_picture.h"
#include "core/domain/world_render.h"
#include "core/eval/belief_spread.h"
#include "core/eval/q_chart.h"
#include "core/util/status_macros.h"

namespace vts::eval {
namespace {

using domain::PutLabel;

constexpr int kMargin = 10;
constexpr int kTextWidth = 230;  // the panel's first column: step, reward, plan or outcome
constexpr int kLine = 19;

absl::StatusOr<cv::Mat> DrawMap(const domain::Domain& domain, const domain::MapLayers& layers,
                                const Observation* observation) {
  if (const auto* floor = dynamic_cast<const domain::FloorPositioning*>(&domain)) {
    return domain::RenderFloor(*floor, layers);
  }
  if (const auto* light_dark = dynamic_cast<const domain::LightDark*>(&domain)) {
    return domain::DrawLightDark(*light_dark, layers, observation);
  }
  if (const auto* world = dynamic_cast<const domain::World*>(&domain)) {
    return domain::RenderWorld(*world, layers, observation);
  }
  return absl::UnimplementedError(
      absl::StrCat("no renderer for domain '", domain.spec().name, "'"));
}

std::vector<domain::LegendEntry> Legend(const domain::Domain& domain,
                                        const domain::MapLayers& layers) {
  std::vector<domain::LegendEntry> entries = domain::LayerLegend(layers);
  std::vector<domain::LegendEntry> own;
  if (dynamic_cast<const domain::FloorPositioning*>(&domain) != nullptr) {
    own = domain::FloorLegend();
  } else if (const auto* world = dynamic_cast<const domain::World*>(&domain)) {
    own = domain::WorldLegend(*world);
  } else {
    own = domain::LightDarkLegend();
  }
  entries.insert(entries.end(), own.begin(), own.end());
  return entries;
}

// The map over an empty panel of kPanelHeight.
cv::Mat WithPanel(const cv::Mat& map) {
  cv::Mat image(map.rows + kPanelHeight, map.cols, CV_8UC3, domain::palette::kPanel);
  map.copyTo(image(cv::Rect(0, 0, map.cols, map.rows)));
  cv::line(image, {0, map.rows}, {map.cols, map.rows}, cv::Scalar(150, 150, 150), 1);
  return image;
}

void PutLines(cv::Mat& image, cv::Point origin, const std::vector<std::string>& lines) {
  for (size_t i = 0; i < lines.size(); ++i) {
    PutLabel(image, lines[i], origin + cv::Point(0, static_cast<int>(i) * kLine),
             i == 0 ? 0.55 : 0.45);
  }
}

absl::Status CheckTrace(const EpisodeTrace& trace) {
  const size_t n = trace.plans.size();
  if (n == 0) return absl::InvalidArgumentError("empty episode trace");
  if (trace.beliefs.size() != n || trace.observations.size() != n || trace.rewards.size() != n ||
      trace.true_states.size() < n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "inconsistent episode trace: %d plans, %d beliefs, %d observations, %d rewards, %d states",
        n, trace.beliefs.size(), trace.observations.size(), trace.rewards.size(),
        trace.true_states.size()));
  }
  return absl::OkStatus();
}

std::vector<std::string> SearchLines(const planner::PlanResult& plan) {
  if (plan.root_actions.empty()) return {plan.fallback ? "search: none finished" : "no search"};
  return {absl::StrFormat("search: %d simulations%s", plan.queries,
                          plan.truncated ? " (cut)" : ""),
          absl::StrFormat("tree: %d nodes, depth %d", plan.belief_nodes, plan.max_depth)};
}

}  // namespace

absl::StatusOr<Picture> RenderStep(const domain::Domain& domain, const EpisodeTrace& trace,
                                   int episode, size_t t) {
  VTS_RETURN_IF_ERROR(CheckTrace(trace));
  if (t >= trace.plans.size()) {
    return absl::OutOfRangeError(
        absl::StrFormat("step %d of an episode with %d decisions", t, trace.plans.size()));
  }
  const planner::PlanResult& plan = trace.plans[t];
  domain::MapLayers layers;
  layers.path.assign(trace.true_states.begin(), trace.true_states.begin() + t + 1);
  layers.belief = &trace.beliefs[t];
  layers.planned_action = plan.action;
  VTS_ASSIGN_OR_RETURN(cv::Mat map, DrawMap(domain, layers, &trace.observations[t]));
  Picture picture{WithPanel(map), {}};
  cv::Mat& image = picture.image;
  const int top = map.rows + kMargin;
  const double reward = std::accumulate(trace.rewards.begin(), trace.rewards.begin() + t, 0.0);
  std::vector<std::string> lines = {
      absl::StrFormat("episode %d, step %d", episode, t),
      absl::StrFormat("reward so far: %g", reward),
      absl::StrFormat("planned: %s (action %d)", CompassName(domain, plan.action), plan.action),
      absl::StrFormat("belief: %d particles", trace.beliefs[t].size())};
  for (const std::string& line : SearchLines(plan)) lines.push_back(line);
  if (trace.observations[t].is_image()) lines.push_back("right of the map: the camera");
  PutLines(image, {kMargin, top + 16}, lines);

  const std::vector<domain::LegendEntry> legend = Legend(domain, layers);
  const cv::Size legend_size = domain::LegendSize(legend);
  picture.legend = domain::DrawLegend(
      image, {image.cols - kMargin - legend_size.width, top}, legend);
  const int chart_x = kMargin + kTextWidth;
  DrawRootActionChart(domain, plan, image, {chart_x, top},
                      picture.legend.x - kMargin - chart_x);
  return picture;
}

absl::StatusOr<Picture> RenderSummary(const domain::Domain& domain, const EpisodeTrace& trace,
                                      int episode) {
  VTS_RETURN_IF_ERROR(CheckTrace(trace));
  domain::MapLayers layers;
  layers.path = trace.true_states;
  layers.belief = &trace.beliefs.back();
  for (const ParticleSet& belief : trace.beliefs) layers.belief_means.push_back(belief.Mean());
  VTS_ASSIGN_OR_RETURN(cv::Mat map, DrawMap(domain, layers, &trace.observations.back()));
  Picture picture{WithPanel(map), {}};
  cv::Mat& image = picture.image;
  const int top = map.rows + kMargin;
  const double reward = std::accumulate(trace.rewards.begin(), trace.rewards.end(), 0.0);
  const auto traps = std::count_if(trace.rewards.begin(), trace.rewards.end(),
                                   [](double r) { return r < 0; });
  PutLines(image, {kMargin, top + 16},
           {absl::StrFormat("episode %d", episode),
            trace.reached_goal ? "reached the goal" : "did not reach the goal",
            absl::StrFormat("%d steps, reward %g", trace.plans.size(), reward),
            absl::StrFormat("trap entries: %d", traps),
            trace.observations.back().is_image() ? "particles, camera: last step"
                                                 : "particles: the last step's"});
  const std::vector<domain::LegendEntry> legend = Legend(domain, layers);
  picture.legend = domain::DrawLegend(image, {kMargin + kTextWidth, top}, legend);
  const int plot_x = picture.legend.br().x + 2 * kMargin;
  DrawBeliefSpreadPlot(MeasureBeliefSpread(domain, trace), image,
                       cv::Rect(plot_x, top, image.cols - kMargin - plot_x,
                                kPanelHeight - 2 * kMargin));
  return picture;
}

absl::Status RenderEpisode(const domain::Domain& domain, const EpisodeTrace& trace, int episode,
                           const std::string& directory) {
  VTS_RETURN_IF_ERROR(CheckTrace(trace));
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot create render directory '", directory, "': ", ec.message()));
  }
  auto write = [&](const Picture& picture, const std::string& name) -> absl::Status {
    const std::string path = (std::filesystem::path(directory) / name).string();
    if (!cv::imwrite(path, picture.image, {cv::IMWRITE_PNG_COMPRESSION, 6})) {
      return absl::InternalError(absl::StrCat("failed to write '", path, "'"));
    }
    return absl::OkStatus();
  };
  for (size_t t = 0; t < trace.plans.size(); ++t) {
    VTS_ASSIGN_OR_RETURN(Picture step, RenderStep(domain, trace, episode, t));
    VTS_RETURN_IF_ERROR(write(step, absl::StrFormat("episode_%d_step_%03d.png", episode, t)));
  }
  VTS_ASSIGN_OR_RETURN(Picture summary, RenderSummary(domain, trace, episode));
  return write(summary, absl::StrFormat("episode_%d.png", episode));
}

}  // namespace vts::eval
