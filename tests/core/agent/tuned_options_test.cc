// File: tuned_options_test.cc
// Each domain's tuned configuration differs from the paper's only where an evaluation chose so.
#include "core/agent/tuned_options.h"

#include <gtest/gtest.h>

namespace vts::agent {
namespace {

TEST(TunedAgentOptionsTest, LightDarkBlendsBackupsAndKeepsProposing) {
  const AgentOptions tuned = TunedAgentOptions("lightdark");
  EXPECT_EQ(tuned.planner.max_backup, 0.75);
  EXPECT_EQ(tuned.filter.min_proposals, 3);
  EXPECT_TRUE(tuned.Validate().ok());
  // Everything else is the paper's.
  const AgentOptions paper;
  EXPECT_EQ(tuned.planner.max_queries, paper.planner.max_queries);
  EXPECT_EQ(tuned.planner.exploration, paper.planner.exploration);
  EXPECT_EQ(tuned.filter.num_particles, paper.filter.num_particles);
  EXPECT_EQ(tuned.filter.proposal_fraction, paper.filter.proposal_fraction);
  EXPECT_EQ(tuned.filter.proposal_decay, paper.filter.proposal_decay);
}

TEST(TunedAgentOptionsTest, FloorAndUnknownDomainsKeepTheSpecsMeanBackup) {
  EXPECT_EQ(TunedAgentOptions("floor").planner.max_backup, 0.0);
  EXPECT_EQ(TunedAgentOptions("floor").filter.min_proposals, 0);
  EXPECT_EQ(TunedAgentOptions("no-such-domain").planner.max_backup, 0.0);
  EXPECT_EQ(TunedAgentOptions("floor").planner.max_queries, 100);
  EXPECT_EQ(TunedAgentOptions("floor").planner.exploration, 10.0);
}

}  // namespace
}  // namespace vts::agent
