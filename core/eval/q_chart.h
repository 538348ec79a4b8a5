// File: q_chart.h
// What the search thought of each first move: one row per action of the domain (compass name, a
// direction glyph, a bar for the root action's Q value scaled from the lowest to the highest Q, the
// value and the visit count), the chosen
// action in the plan colour. Actions the search never tried say so; a plan without a tree (the
// greedy baseline, a fallback) says that instead of drawing bars.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "core/domain/domain.h"
#include "core/planner/plan_result.h"

namespace vts::eval {

// Rows of the chart for `domain`, and the height it needs.
int RootActionChartHeight(const domain::Domain& domain);

// Draws the chart with its top-left corner at `origin`, `width` pixels wide.
void DrawRootActionChart(const domain::Domain& domain, const planner::PlanResult& plan,
                         cv::Mat& image, cv::Point origin, int width);

// "E", "NE", ... for the direction of the action's displacement.
std::string CompassName(const domain::Domain& domain, int action);

}  // namespace vts::eval
