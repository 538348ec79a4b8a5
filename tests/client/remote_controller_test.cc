// File: remote_controller_test.cc
// The remote path against an in-process server: under one seed a RemoteController plays exactly the
// actions of an in-process LocalController; a spurious trap given at Reset (task overrides) changes
// the plans with the same model, and the agent walks around it.
#include "client/remote_controller.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/domain_factory.h"
#include "core/domain/floor_positioning.h"
#include "core/eval/episode_runner.h"
#include "core/eval/local_controller.h"
#include "core/models/oracle_factory.h"
#include "tests/server/test_server.h"

namespace vts::client {
namespace {

using server::testing::InProcessServer;

TEST(RemoteControllerTest, SameActionsAsInProcessUnderOneSeed) {
  InProcessServer server;
  std::shared_ptr<const domain::Domain> domain = *domain::MakeDomain("floor");
  std::shared_ptr<const models::ObservationModel> model = *models::MakeOracleModel("floor");
  auto agent = agent::Agent::Create(domain, model, {});
  ASSERT_TRUE(agent.ok());
  eval::LocalController local(std::move(*agent));
  RemoteController remote(server.shared_stub(), {});
  for (int episode = 0; episode < 4; ++episode) {
    auto a = eval::RunEpisode(*domain, local, /*seed=*/21, episode);
    auto b = eval::RunEpisode(*domain, remote, /*seed=*/21, episode);
    ASSERT_TRUE(a.ok()) << a.status();
    ASSERT_TRUE(b.ok()) << b.status();
    EXPECT_EQ(a->actions, b->actions) << "episode " << episode;
    EXPECT_EQ(a->success, b->success);
    EXPECT_DOUBLE_EQ(a->particle_dist_mean, b->particle_dist_mean);
  }
}

TEST(RemoteControllerTest, TrapGivenAtResetIsAvoided) {
  InProcessServer server;
  std::shared_ptr<const domain::Domain> plain = *domain::MakeDomain("floor");
  RemoteController baseline(server.shared_stub(), {});
  eval::EpisodeTrace trace;
  auto first = eval::RunEpisode(*plain, baseline, /*seed=*/4, 0, &trace);
  ASSERT_TRUE(first.ok()) << first.status();
  ASSERT_TRUE(first->success);

  // A disc on the walked path, half-way, clear of the start and of the short walls' doorways.
  const Eigen::RowVectorXf start = trace.true_states.front();
  std::optional<Eigen::RowVectorXf> centre;
  for (size_t t = trace.true_states.size() / 3; t + 3 < trace.true_states.size(); ++t) {
    const Eigen::RowVectorXf& s = trace.true_states[t];
    const bool clear_of_walls = std::abs(s[0] - 0.4f) > 0.2f && std::abs(s[0] - 1.2f) > 0.2f;
    const bool clear_of_goal = s[0] > 0.25f && s[0] < 1.75f;
    if (clear_of_walls && clear_of_goal && (s - start).norm() > 0.3f) {
      centre = s;
      break;
    }
  }
  ASSERT_TRUE(centre.has_value()) << "no suitable point on the path";
  domain::TaskOverrides task;
  task.extra_traps.push_back({(*centre)[0], (*centre)[1], 0.08f});
  std::shared_ptr<const domain::Domain> trapped = *domain::MakeDomain("floor", task);

  RemoteOptions options;
  v1::Region* trap = options.task.add_extra_traps();
  trap->set_x((*centre)[0]);
  trap->set_y((*centre)[1]);
  trap->set_radius(0.08f);
  RemoteController careful(server.shared_stub(), options);
  eval::EpisodeTrace careful_trace;
  auto second = eval::RunEpisode(*trapped, careful, /*seed=*/4, 0, &careful_trace);
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_NE(first->actions, second->actions);
  EXPECT_EQ(second->trap_entries, 0);
  for (const Eigen::RowVectorXf& s : careful_trace.true_states) {
    EXPECT_FALSE(domain::InDisc({(*centre)[0], (*centre)[1], 0.08f}, s[0], s[1]))
        << "walked into the trap at (" << s[0] << ", " << s[1] << ")";
  }
}

}  // namespace
}  // namespace vts::client
