// File: belief_spread.h
// How the belief narrowed over an episode, for the summary picture: per decision, the spread of the
// particles' positions (weighted RMS distance to their mean) and the distance of that mean from the
// true state (Domain::BeliefError), and a small line plot of both over the steps.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/domain/domain.h"
#include "core/eval/episode_runner.h"

namespace vts::eval {

struct BeliefSpread {
  std::vector<double> spread;  // one per decision, in map units (metres for Light-Dark)
  std::vector<double> error;
};

BeliefSpread MeasureBeliefSpread(const domain::Domain& domain, const EpisodeTrace& trace);

// The weighted RMS distance of the particles' (x, y) to their weighted mean.
double PositionSpread(const ParticleSet& belief);

// Draws the plot (axes, both series, their names) inside `area` of `image`.
void DrawBeliefSpreadPlot(const BeliefSpread& series, cv::Mat& image, const cv::Rect& area);

}  // namespace vts::eval
