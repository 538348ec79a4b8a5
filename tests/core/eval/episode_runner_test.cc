#include "core/eval/episode_runner.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/floor_positioning.h"
#include "core/eval/local_controller.h"
#include "core/eval/render.h"
#include "core/eval/report.h"
#include "core/models/floor_oracle_model.h"
#include "tests/testing/status_matchers.h"

namespace vts::eval {
namespace {

using vts::testing::IsOk;

std::unique_ptr<LocalController> MakeController(std::shared_ptr<const domain::Domain> domain,
                                                agent::PlannerKind kind) {
  agent::AgentOptions options;
  options.planner_kind = kind;
  auto agent = agent::Agent::Create(domain, std::make_shared<models::FloorOracleModel>(), options);
  EXPECT_THAT(agent, IsOk());
  return std::make_unique<LocalController>(std::move(agent).value());
}

TEST(EpisodeRunnerTest, OracleVtsSolvesSeededEpisodes) {
  auto floor = std::make_shared<domain::FloorPositioning>();
  auto controller = MakeController(floor, agent::PlannerKind::kVts);
  std::vector<EpisodeResult> results;
  for (int e = 0; e < 10; ++e) {
    auto r = RunEpisode(*floor, *controller, /*seed=*/1, e);
    ASSERT_THAT(r, IsOk());
    results.push_back(*r);
  }
  const Summary s = Summarize(results);
  // Measured: 100% over 1000 episodes (docs/core-engine.md); 10 episodes leave a wide margin.
  EXPECT_GE(s.successes, 9);
  EXPECT_LT(s.steps.mean, 60);
  EXPECT_GT(s.plan_ms.mean, 0.0);
}

TEST(EpisodeRunnerTest, SameSeedSameEpisode) {
  auto floor = std::make_shared<domain::FloorPositioning>();
  auto c1 = MakeController(floor, agent::PlannerKind::kVts);
  auto c2 = MakeController(floor, agent::PlannerKind::kVts);
  auto r1 = RunEpisode(*floor, *c1, 7, 3);
  auto r2 = RunEpisode(*floor, *c2, 7, 3);
  ASSERT_THAT(r1, IsOk());
  ASSERT_THAT(r2, IsOk());
  EXPECT_EQ(r1->actions, r2->actions);
  EXPECT_EQ(r1->reward, r2->reward);
  EXPECT_EQ(r1->particle_dist_mean, r2->particle_dist_mean);
  EXPECT_NE(SeedsForEpisode(7, 3).environment, SeedsForEpisode(7, 4).environment);
}

TEST(EpisodeRunnerTest, TracesEveryDecisionAndRendersOnePicturePerStep) {
  auto floor = std::make_shared<domain::FloorPositioning>();
  auto controller = MakeController(floor, agent::PlannerKind::kVts);
  EpisodeTrace trace;
  auto r = RunEpisode(*floor, *controller, 1, 0, &trace);
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(trace.plans.size(), static_cast<size_t>(r->steps));
  EXPECT_EQ(trace.true_states.size(), trace.plans.size() + 1);
  for (size_t t = 0; t < trace.plans.size(); ++t) {
    EXPECT_EQ(trace.plans[t].action, r->actions[t]);
    EXPECT_FALSE(trace.plans[t].root_actions.empty()) << "step " << t;
  }
  EXPECT_EQ(trace.reached_goal, r->success);
  double reward = 0.0;
  for (double step : trace.rewards) reward += step;
  EXPECT_EQ(reward, r->reward);
  const std::string dir = ::testing::TempDir() + "/vts_render_test";
  std::filesystem::remove_all(dir);
  ASSERT_THAT(RenderEpisode(*floor, trace, 0, dir), IsOk());
  int pngs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    pngs += entry.path().extension() == ".png";
  }
  EXPECT_EQ(pngs, r->steps + 1);
  EXPECT_TRUE(std::filesystem::exists(dir + "/episode_0.png"));
}

TEST(ReportTest, SummaryArithmetic) {
  std::vector<EpisodeResult> episodes(3);
  episodes[0] = {0, true, 100.0, 20, 0, {1.0, 3.0}, 0.1, {}};
  episodes[1] = {1, true, 0.0, 30, 1, {2.0}, 0.3, {}};
  episodes[2] = {2, false, -100.0, 200, 1, {4.0}, 0.5, {}};
  const Summary s = Summarize(episodes);
  EXPECT_EQ(s.successes, 2);
  EXPECT_NEAR(s.success_rate, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.success_rate_se, std::sqrt((2.0 / 3.0) * (1.0 / 3.0) / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.reward.mean, 50.0);
  EXPECT_DOUBLE_EQ(s.reward.se, std::sqrt(5000.0 / 2.0));  // sample sd 70.71 / sqrt(2)
  EXPECT_DOUBLE_EQ(s.steps.mean, 25.0);
  EXPECT_DOUBLE_EQ(s.plan_ms.mean, 2.0);       // episode means 2.0 and 2.0
  EXPECT_DOUBLE_EQ(s.particle_dist.mean, 0.2);
  EXPECT_DOUBLE_EQ(s.reward_all.mean, 0.0);
  EXPECT_DOUBLE_EQ(s.steps_all.mean, 250.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.plan_ms_p50, 2.5);  // decisions 1, 2, 3, 4
  const nlohmann::json j = ToJson(s, episodes, {{"seed", 1}});
  EXPECT_EQ(j["episodes"], 3);
  EXPECT_EQ(j["per_episode"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["particle_dist_mean_all"].get<double>(), 0.3);
}

}  // namespace
}  // namespace vts::eval
