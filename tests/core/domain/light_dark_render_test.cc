// File: light_dark_render_test.cc
// The top-down Light-Dark picture: map and camera view side by side at the documented size, the
// view copied pixel for pixel, heavier particles drawn larger.
#include "core/domain/light_dark_render.h"

#include <gtest/gtest.h>

#include "core/util/rng.h"

namespace vts::domain {
namespace {

int CountColour(const cv::Mat& image, const cv::Scalar& colour) {
  cv::Mat mask;
  cv::inRange(image, colour, colour, mask);
  return cv::countNonZero(mask);
}

TEST(LightDarkPictureTest, MapAndViewSideBySide) {
  const LightDark ld;
  Rng rng(1);
  ParticleSet belief;
  ld.SampleInitialStates(rng, 50, belief.states);
  belief.weights.resize(50);
  belief.SetUniformWeights();
  const Eigen::RowVector3f pose(3.0f, 0.4f, 0.0f);
  const Observation view = ld.Sense(pose, rng);
  MapLayers layers;
  layers.path = {pose};
  layers.belief = &belief;
  const cv::Mat picture = DrawLightDark(ld, layers, &view);
  EXPECT_EQ(picture.rows, 192);
  EXPECT_EQ(picture.cols, 1088 + 8 + 192);
  EXPECT_EQ(picture.type(), CV_8UC3);
  const cv::Mat shown = picture(cv::Rect(1088 + 8, 0, 192, 192));
  EXPECT_EQ(cv::norm(shown, ObservationToBgr(view, 6), cv::NORM_INF), 0.0);
  EXPECT_FALSE(DrawLightDark(ld, MapLayers{}, nullptr).empty());
}

TEST(LightDarkPictureTest, HeavierParticlesAreLarger) {
  const LightDark ld;
  auto drawn = [&](float weight) {
    ParticleSet belief;
    belief.Resize(2, 3);
    belief.states << 2.0f, 1.2f, 0.0f, 6.0f, 1.2f, 0.0f;
    belief.weights << 1.0f - weight, weight;
    MapLayers layers;
    layers.belief = &belief;
    const cv::Mat picture = DrawLightDark(ld, layers, nullptr);
    return CountColour(picture(cv::Rect(5 * 128, 0, 3 * 128, 192)), palette::kParticle);
  };
  EXPECT_GT(drawn(0.5f), 2 * drawn(0.05f));
}

}  // namespace
}  // namespace vts::domain
