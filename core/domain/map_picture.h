// File: map_picture.h
// What every domain's map picture draws and how it is labelled: the layers (true path, weighted
// belief, planned action, belief-mean path), one palette for them so that both domains read alike,
// and the legend box that names each colour. The domain renderers (floor_render, light_dark_render)
// draw the map itself; core/eval/render composes maps, legends and plots into the episode pictures.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/types.h"

namespace vts::domain {

struct MapLayers {
  std::vector<Eigen::RowVectorXf> path;  // true states so far; the last one is the current state
  const ParticleSet* belief = nullptr;   // dot area grows with the particle's weight
  std::optional<int> planned_action;     // an arrow from the current true state
  std::vector<Eigen::RowVectorXf> belief_means;  // the belief's mean per step (summaries)
};

// BGR colours of the layers, shared by both domains.
namespace palette {
inline const cv::Scalar kTrue(200, 80, 0);
inline const cv::Scalar kParticle(0, 140, 255);
inline const cv::Scalar kPlan(200, 0, 200);
inline const cv::Scalar kBeliefMean(120, 120, 0);
inline const cv::Scalar kText(30, 30, 30);
inline const cv::Scalar kPanel(250, 250, 250);
}  // namespace palette

enum class LegendMark { kDot, kLine, kArrow, kSwatch, kDottedLine, kRing };

struct LegendEntry {
  std::string label;
  cv::Scalar colour;
  LegendMark mark = LegendMark::kSwatch;
};

// The entries for the layers that `layers` actually holds, in the shared palette.
std::vector<LegendEntry> LayerLegend(const MapLayers& layers);

// The size of the legend box for `entries`, in pixels.
cv::Size LegendSize(const std::vector<LegendEntry>& entries);

// Draws a framed legend (title and one row per entry) of LegendSize(entries) with its top-left
// corner at `origin`; returns the box it covers.
cv::Rect DrawLegend(cv::Mat& image, cv::Point origin, const std::vector<LegendEntry>& entries);

// A solid arrow of fixed on-screen length from `from` in the direction (dx, dy) of the map
// (y grows up on the map, down in the image).
void DrawMoveArrow(cv::Mat& image, cv::Point from, float dx, float dy, int length,
                   const cv::Scalar& colour, int thickness);

// Text in the pictures' one font; `origin` is the left end of the baseline.
void PutLabel(cv::Mat& image, const std::string& text, cv::Point origin, double scale = 0.45,
              const cv::Scalar& colour = palette::kText);

// Dot radius in pixels for a particle of weight `w` when the heaviest weighs `w_max`.
int ParticleRadius(float w, float w_max);

}  // namespace vts::domain
