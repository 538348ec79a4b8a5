// File: render_test.cc
// The episode pictures of both domains: the map's width and the map's height plus the panel, a
// legend that names the layers in their colours, the planned action drawn on the map and as the
// highlighted bar of the root-action chart, the belief plot of the summary, and one file per
// decision plus the summary.
#include "core/eval/render.h"

#include <filesystem>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/floor_positioning.h"
#include "core/domain/light_dark.h"
#include "core/domain/map_picture.h"
#include "tests/testing/status_matchers.h"

namespace vts::eval {
namespace {

// The built-in domains' moves are deterministic and draw nothing from their Rng.
Rng move_rng(0);

using vts::testing::IsOk;
using vts::testing::StatusIs;

// A short walk east from `start`: each belief is a cluster on the truth plus one stray particle;
// every plan tried all actions and chose `chosen`.
EpisodeTrace WalkEast(const domain::Domain& domain, Eigen::RowVectorXf state, int steps,
                      int chosen) {
  EpisodeTrace trace;
  Rng rng(3);
  for (int t = 0; t < steps; ++t) {
    trace.true_states.push_back(state);
    trace.observations.push_back(domain.Sense(state, rng));
    ParticleSet belief;
    belief.Resize(12, static_cast<int>(state.size()));
    for (int i = 0; i < belief.size(); ++i) {
      belief.states.row(i) = state;
      belief.states(i, 0) += 0.01f * static_cast<float>(i % 4);
    }
    belief.states(11, 0) += 0.5f;
    belief.SetUniformWeights();
    trace.beliefs.push_back(belief);
    planner::PlanResult plan;
    plan.action = chosen;
    plan.queries = 100;
    for (int a = 0; a < domain.spec().num_actions; ++a) {
      plan.root_actions.push_back({a, a == chosen ? 50.0 : 10.0 - a, a == chosen ? 60 : 5});
    }
    trace.plans.push_back(plan);
    domain.Step(state, 0, move_rng);
    trace.rewards.push_back(t + 1 == steps ? 100.0 : 0.0);
  }
  trace.true_states.push_back(state);
  trace.reached_goal = true;
  return trace;
}

int CountColour(const cv::Mat& image, const cv::Rect& area, const cv::Scalar& colour) {
  int n = 0;
  const cv::Vec3b want(static_cast<uint8_t>(colour[0]), static_cast<uint8_t>(colour[1]),
                       static_cast<uint8_t>(colour[2]));
  for (int r = area.y; r < area.y + area.height; ++r) {
    for (int c = area.x; c < area.x + area.width; ++c) n += image.at<cv::Vec3b>(r, c) == want;
  }
  return n;
}

// Text and marks: pixels clearly darker or more saturated than the white/grey backgrounds.
int CountInk(const cv::Mat& image, const cv::Rect& area) {
  int n = 0;
  for (int r = area.y; r < area.y + area.height; ++r) {
    for (int c = area.x; c < area.x + area.width; ++c) {
      const cv::Vec3b p = image.at<cv::Vec3b>(r, c);
      n += std::min({p[0], p[1], p[2]}) < 200;
    }
  }
  return n;
}

struct Case {
  std::string name;
  std::shared_ptr<const domain::Domain> domain;
  Eigen::RowVectorXf start;
  cv::Size map;
};

class RenderTest : public ::testing::TestWithParam<int> {
 protected:
  Case Get() const {
    if (GetParam() == 0) {
      return {"floor", std::make_shared<domain::FloorPositioning>(),
              Eigen::RowVector2f(0.6f, 0.75f), cv::Size(820, 420)};
    }
    return {"lightdark", std::make_shared<domain::LightDark>(),
            Eigen::RowVector3f(3.0f, 0.9f, 0.0f), cv::Size(1088 + 8 + 192, 192)};
  }
};

TEST_P(RenderTest, StepShowsMapPanelLegendAndPlan) {
  const Case c = Get();
  const int chosen = 2;  // north: away from where the path goes
  const EpisodeTrace trace = WalkEast(*c.domain, c.start, 4, chosen);
  auto picture = RenderStep(*c.domain, trace, 0, 2);
  ASSERT_THAT(picture, IsOk());
  const cv::Mat& image = picture->image;
  EXPECT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(image.cols, c.map.width);
  EXPECT_EQ(image.rows, c.map.height + kPanelHeight);

  const cv::Rect& legend = picture->legend;
  ASSERT_EQ(legend & cv::Rect(0, c.map.height, image.cols, kPanelHeight), legend)
      << "the legend lies in the panel";
  EXPECT_GT(legend.area(), 0);
  EXPECT_GT(CountInk(image, legend), 500);
  EXPECT_GT(CountColour(image, legend, domain::palette::kPlan), 20);
  EXPECT_GT(CountColour(image, legend, domain::palette::kParticle), 10);
  EXPECT_GT(CountColour(image, legend, domain::palette::kTrue), 10);

  const cv::Rect map(0, 0, c.map.width, c.map.height);
  EXPECT_GT(CountColour(image, map, domain::palette::kPlan), 30) << "the planned action's arrow";
  EXPECT_GT(CountColour(image, map, domain::palette::kParticle), 10);
  const cv::Rect chart(0, c.map.height, legend.x, kPanelHeight);
  EXPECT_GT(CountColour(image, chart, domain::palette::kPlan), 200) << "the chosen action's bar";
}

TEST_P(RenderTest, SummaryShowsPathLegendAndBeliefPlot) {
  const Case c = Get();
  const EpisodeTrace trace = WalkEast(*c.domain, c.start, 5, 0);
  auto picture = RenderSummary(*c.domain, trace, 0);
  ASSERT_THAT(picture, IsOk());
  const cv::Mat& image = picture->image;
  EXPECT_EQ(image.cols, c.map.width);
  EXPECT_EQ(image.rows, c.map.height + kPanelHeight);
  const cv::Rect& legend = picture->legend;
  ASSERT_EQ(legend & cv::Rect(0, c.map.height, image.cols, kPanelHeight), legend);
  EXPECT_GT(CountInk(image, legend), 500);
  EXPECT_GT(CountColour(image, legend, domain::palette::kBeliefMean), 10);
  EXPECT_EQ(CountColour(image, legend, domain::palette::kPlan), 0) << "no plan in a summary";
  const cv::Rect plot(legend.br().x, c.map.height, image.cols - legend.br().x, kPanelHeight);
  EXPECT_GT(CountColour(image, plot, domain::palette::kParticle), 50) << "the spread line";
  const cv::Rect map(0, 0, c.map.width, c.map.height);
  EXPECT_GT(CountColour(image, map, domain::palette::kTrue), 100) << "the true path";
}

TEST_P(RenderTest, EpisodeWritesOnePicturePerDecisionAndTheSummary) {
  const Case c = Get();
  const EpisodeTrace trace = WalkEast(*c.domain, c.start, 3, 0);
  const std::string dir = ::testing::TempDir() + "/vts_render_" + c.name;
  std::filesystem::remove_all(dir);
  ASSERT_THAT(RenderEpisode(*c.domain, trace, 4, dir), IsOk());
  for (const char* name : {"episode_4_step_000.png", "episode_4_step_001.png",
                           "episode_4_step_002.png", "episode_4.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + name)) << name;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 4);
}

TEST_P(RenderTest, InconsistentTraceIsRefused) {
  const Case c = Get();
  EpisodeTrace trace = WalkEast(*c.domain, c.start, 3, 0);
  trace.rewards.pop_back();
  EXPECT_THAT(RenderStep(*c.domain, trace, 0, 0), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(RenderStep(*c.domain, WalkEast(*c.domain, c.start, 3, 0), 0, 3),
              StatusIs(absl::StatusCode::kOutOfRange));
  EXPECT_THAT(RenderSummary(*c.domain, EpisodeTrace{}, 0),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

INSTANTIATE_TEST_SUITE_P(BothDomains, RenderTest, ::testing::Values(0, 1),
                         [](const auto& info) { return info.param == 0 ? "Floor" : "LightDark"; });

}  // namespace
}  // namespace vts::eval
