// File: floor_render_test.cc
// The Floor Positioning map picture: its documented size, heavier particles drawn larger, the
// planned action's arrow pointing the action's way.
#include "core/domain/floor_render.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace vts::domain {
namespace {

cv::Mat Mask(const cv::Mat& image, const cv::Scalar& colour) {
  cv::Mat mask;
  cv::inRange(image, colour, colour, mask);
  return mask;
}

TEST(FloorPictureTest, SizeFollowsThePixelsPerUnit) {
  const FloorPositioning floor;
  const cv::Mat picture = RenderFloor(floor, MapLayers{}, 100);
  EXPECT_EQ(picture.cols, 220);
  EXPECT_EQ(picture.rows, 120);
}

TEST(FloorPictureTest, HeavierParticlesAreLarger) {
  const FloorPositioning floor;
  auto drawn = [&](float weight) {
    ParticleSet belief;
    belief.Resize(2, 2);
    belief.states << 0.6f, 0.75f, 1.6f, 0.75f;
    belief.weights << 1.0f - weight, weight;
    MapLayers layers;
    layers.belief = &belief;
    const cv::Mat picture = RenderFloor(floor, layers);
    return cv::countNonZero(Mask(picture(cv::Rect(410, 0, 410, 420)), palette::kParticle));
  };
  EXPECT_GT(drawn(0.5f), 2 * drawn(0.05f));
}

TEST(FloorPictureTest, PlannedActionArrowPointsItsWay) {
  const FloorPositioning floor;
  MapLayers layers;
  layers.path = {Eigen::RowVector2f(1.0f, 0.75f)};
  for (const auto& [action, x_sign] : {std::pair{0, 1}, {4, -1}}) {  // E, W
    layers.planned_action = action;
    const cv::Mat mask = Mask(RenderFloor(floor, layers), palette::kPlan);
    const cv::Moments m = cv::moments(mask, true);
    ASSERT_GT(m.m00, 20) << "action " << action;
    const double centre_x = m.m10 / m.m00, here_x = 10 + 1.0 * 400;
    EXPECT_GT((centre_x - here_x) * x_sign, 10) << "action " << action;
  }
}

}  // namespace
}  // namespace vts::domain
