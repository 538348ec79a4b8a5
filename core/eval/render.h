// File: render.h
// The pictures of one traced episode. A step picture shows the map (true path so far, the weighted
// belief, the planned action as an arrow; Light-Dark: the camera image beside it) over a panel with
// the step, the reward so far, the search's root actions (Q and visits) and a legend. The summary
// shows the whole true path, the belief mean's path and the last belief, over a panel with the
// outcome, a legend and the belief's spread and error per step. RenderEpisode writes them as
// episode_<k>_step_<t>.png (one per decision) and episode_<k>.png (the summary).
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/domain/domain.h"
#include "core/eval/episode_runner.h"

namespace vts::eval {

inline constexpr int kPanelHeight = 230;  // the panel under every map

struct Picture {
  cv::Mat image;     // BGR8: the map's width, the map's height + kPanelHeight
  cv::Rect legend;   // where the legend box is
};

// Step `t` (0-based, a decision) of `episode`.
absl::StatusOr<Picture> RenderStep(const domain::Domain& domain, const EpisodeTrace& trace,
                                   int episode, size_t t);
absl::StatusOr<Picture> RenderSummary(const domain::Domain& domain, const EpisodeTrace& trace,
                                      int episode);

absl::Status RenderEpisode(const domain::Domain& domain, const EpisodeTrace& trace, int episode,
                           const std::string& directory);

}  // namespace vts::eval
