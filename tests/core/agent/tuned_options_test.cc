// File: tuned_options_test.cc
// Each domain's tuned configuration differs from the paper's only where an evaluation chose so.
#include "core/agent/tuned_options.h"

#include <gtest/gtest.h>

namespace vts::agent {
namespace {

TEST(TunedAgentOptionsTest, LightDarkBlendsTheBestActionIntoBackups) {
  const AgentOptions tuned = TunedAgentOptions("lightdark");
  EXPECT_EQ(tuned.planner.max_backup, 0.75);
  EXPECT_TRUE(tuned.Validate().ok());
  // Everything else is the paper's.
  AgentOptions expected;
  expected.planner.max_backup = 0.75;
  EXPECT_EQ(tuned.planner.max_queries, expected.planner.max_queries);
  EXPECT_EQ(tuned.planner.exploration, expected.planner.exploration);
  EXPECT_EQ(tuned.filter.num_particles, expected.filter.num_particles);
  EXPECT_EQ(tuned.filter.min_proposals, expected.filter.min_proposals);
}

TEST(TunedAgentOptionsTest, FloorAndUnknownDomainsKeepTheSpecsMeanBackup) {
  EXPECT_EQ(TunedAgentOptions("floor").planner.max_backup, 0.0);
  EXPECT_EQ(TunedAgentOptions("no-such-domain").planner.max_backup, 0.0);
  EXPECT_EQ(TunedAgentOptions("floor").planner.max_queries, 100);
  EXPECT_EQ(TunedAgentOptions("floor").planner.exploration, 10.0);
}

}  // namespace
}  // namespace vts::agent
