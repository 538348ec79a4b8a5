#include "core/util/thread_team.h"

#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace vts {
namespace {

TEST(ThreadTeamTest, RunsEveryMemberOnceWithMemberZeroOnTheCaller) {
  ThreadTeam team(3);
  EXPECT_EQ(team.size(), 3);
  for (int round = 0; round < 50; ++round) {
    std::vector<int> runs(3, 0);
    std::vector<std::thread::id> ids(3);
    team.Run(3, [&](int i) {
      ++runs[i];
      ids[i] = std::this_thread::get_id();
    });
    EXPECT_EQ(runs, (std::vector<int>{1, 1, 1}));
    EXPECT_EQ(ids[0], std::this_thread::get_id());
    EXPECT_NE(ids[1], ids[0]);
    EXPECT_NE(ids[2], ids[1]);
  }
}

TEST(ThreadTeamTest, AJobMayUseFewerMembersThanTheTeamHas) {
  ThreadTeam team(4);
  std::atomic<int> calls{0};
  std::vector<int> runs(4, 0);
  team.Run(2, [&](int i) {
    ++runs[i];
    ++calls;
  });
  EXPECT_EQ(calls.load(), 2);
  EXPECT_EQ(runs, (std::vector<int>{1, 1, 0, 0}));
  team.Run(4, [&](int i) { ++runs[i]; });
  EXPECT_EQ(runs, (std::vector<int>{2, 2, 1, 1}));
}

TEST(ThreadTeamTest, ASizeOfOneRunsOnTheCallerAlone) {
  ThreadTeam team(1);
  int runs = 0;
  team.Run(1, [&](int i) {
    EXPECT_EQ(i, 0);
    ++runs;
  });
  EXPECT_EQ(runs, 1);
}

}  // namespace
}  // namespace vts
