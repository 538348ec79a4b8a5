// File: tuned_options_test.cc
// A bundle's agent_defaults overlay the paper's options key by key; the shipped bundles carry the
// values their evaluations chose; anything else in the section fails naming the bundle and key.
#include "core/agent/tuned_options.h"

#include <fstream>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/models/model_loader.h"
#include "tests/testing/status_matchers.h"

namespace vts::agent {
namespace {

using ::testing::HasSubstr;
using testing::StatusIs;
using Json = nlohmann::json;

Json ShippedDefaults(const std::string& bundle) {
  std::ifstream in(std::string(VTS_SOURCE_DIR) + "/models/" + bundle + "/manifest.json");
  const Json manifest = Json::parse(in);
  return manifest.contains(models::kAgentDefaultsKey) ? manifest[models::kAgentDefaultsKey] : Json();
}

TEST(TunedAgentOptionsTest, ShippedLightDarkBlendsBackupsAndKeepsProposing) {
  absl::StatusOr<AgentOptions> tuned = TunedAgentOptions(ShippedDefaults("lightdark/v3"), "v3");
  ASSERT_TRUE(tuned.ok()) << tuned.status();
  EXPECT_EQ(tuned->planner.max_backup, 0.75);
  EXPECT_EQ(tuned->filter.min_proposals, 3);
  // Everything else is the paper's.
  EXPECT_FALSE(tuned->planner.reward_ordered_widening);
  EXPECT_EQ(tuned->filter.roughening, 0.0);
  const AgentOptions paper;
  EXPECT_EQ(tuned->planner.max_queries, paper.planner.max_queries);
  EXPECT_EQ(tuned->planner.exploration, paper.planner.exploration);
  EXPECT_EQ(tuned->filter.num_particles, paper.filter.num_particles);
  EXPECT_EQ(tuned->filter.proposal_fraction, paper.filter.proposal_fraction);
  EXPECT_EQ(tuned->filter.proposal_decay, paper.filter.proposal_decay);
}

TEST(TunedAgentOptionsTest, ShippedLightDarkV4AlsoOrdersWideningAndRoughens) {
  absl::StatusOr<AgentOptions> tuned = TunedAgentOptions(ShippedDefaults("lightdark/v4"), "v4");
  ASSERT_TRUE(tuned.ok()) << tuned.status();
  EXPECT_EQ(tuned->planner.max_backup, 1.0);
  EXPECT_TRUE(tuned->planner.reward_ordered_widening);
  EXPECT_EQ(tuned->filter.min_proposals, 3);
  EXPECT_EQ(tuned->filter.roughening, 0.05);
  const AgentOptions paper;
  EXPECT_EQ(tuned->planner.max_queries, paper.planner.max_queries);
  EXPECT_EQ(tuned->planner.exploration, paper.planner.exploration);
}

TEST(TunedAgentOptionsTest, ShippedFloorAndOraclesKeepTheSpecsMeanBackup) {
  for (const Json& defaults : {ShippedDefaults("floor/v1"), Json()}) {
    absl::StatusOr<AgentOptions> tuned = TunedAgentOptions(defaults, "floor");
    ASSERT_TRUE(tuned.ok()) << tuned.status();
    EXPECT_EQ(tuned->planner.max_backup, 0.0);
    EXPECT_EQ(tuned->filter.min_proposals, 0);
    EXPECT_EQ(tuned->planner.max_queries, 100);
    EXPECT_EQ(tuned->planner.exploration, 10.0);
    EXPECT_EQ(tuned->filter.hold_goal_particles, 0);
  }
}

TEST(TunedAgentOptionsTest, ShippedFloorV2HoldsGoalParticlesAndIsOtherwiseThePapers) {
  absl::StatusOr<AgentOptions> tuned = TunedAgentOptions(ShippedDefaults("floor/v2"), "v2");
  ASSERT_TRUE(tuned.ok()) << tuned.status();
  EXPECT_EQ(tuned->filter.hold_goal_particles, 1);
  EXPECT_EQ(tuned->planner.max_backup, 0.0);
  EXPECT_EQ(tuned->filter.min_proposals, 0);
  EXPECT_EQ(tuned->planner.max_queries, 100);
}

TEST(TunedAgentOptionsTest, ShippedFloorV3AddsTheMirroredStartAndTheReseedFloor) {
  absl::StatusOr<AgentOptions> tuned = TunedAgentOptions(ShippedDefaults("floor/v3"), "v3");
  ASSERT_TRUE(tuned.ok()) << tuned.status();
  EXPECT_EQ(tuned->filter.hold_goal_particles, 1);
  EXPECT_TRUE(tuned->filter.mirrored_start);
  EXPECT_EQ(tuned->filter.reseed_below, -2.5);
  EXPECT_EQ(tuned->planner.max_backup, 0.0);
  EXPECT_EQ(tuned->planner.max_queries, 100);
  // Every other bundle keeps the spec's start and never re-seeds a belief that has weights.
  for (const char* other : {"floor/v1", "floor/v2", "lightdark/v4"}) {
    tuned = TunedAgentOptions(ShippedDefaults(other), other);
    ASSERT_TRUE(tuned.ok()) << tuned.status();
    EXPECT_FALSE(tuned->filter.mirrored_start) << other;
    EXPECT_EQ(tuned->filter.reseed_below, -std::numeric_limits<double>::infinity()) << other;
  }
}

TEST(TunedAgentOptionsTest, EveryListedKeyReachesItsField) {
  const Json defaults = {
      {"planner",
       {{"max_queries", 7}, {"exploration", 2.5}, {"action_widening_k", 2.0},
        {"action_widening_alpha", 0.5}, {"observation_widening_k", 3.0},
        {"observation_widening_alpha", 0.125}, {"particles_per_node", 50}, {"max_depth", 4},
        {"max_backup", 0.5}, {"reward_ordered_widening", true}}},
      {"filter",
       {{"num_particles", 60}, {"resample_every", 2}, {"proposal_fraction", 0.25},
        {"proposal_decay", 0.5}, {"min_proposals", 1}, {"hold_goal_particles", 1},
        {"roughening", 0.05}, {"mirrored_start", true}, {"reseed_below", -3.5}}}};
  absl::StatusOr<AgentOptions> o = TunedAgentOptions(defaults, "b");
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->planner.max_queries, 7);
  EXPECT_EQ(o->planner.exploration, 2.5);
  EXPECT_EQ(o->planner.action_widening_k, 2.0);
  EXPECT_EQ(o->planner.action_widening_alpha, 0.5);
  EXPECT_EQ(o->planner.observation_widening_k, 3.0);
  EXPECT_EQ(o->planner.observation_widening_alpha, 0.125);
  EXPECT_EQ(o->planner.particles_per_node, 50);
  EXPECT_EQ(o->planner.max_depth, 4);
  EXPECT_EQ(o->planner.max_backup, 0.5);
  EXPECT_TRUE(o->planner.reward_ordered_widening);
  EXPECT_EQ(o->filter.num_particles, 60);
  EXPECT_EQ(o->filter.resample_every, 2);
  EXPECT_EQ(o->filter.proposal_fraction, 0.25);
  EXPECT_EQ(o->filter.proposal_decay, 0.5);
  EXPECT_EQ(o->filter.min_proposals, 1);
  EXPECT_EQ(o->filter.hold_goal_particles, 1);
  EXPECT_EQ(o->filter.roughening, 0.05);
  EXPECT_TRUE(o->filter.mirrored_start);
  EXPECT_EQ(o->filter.reseed_below, -3.5);
}

TEST(TunedAgentOptionsTest, RefusesWhatIsNotAnOptionNamingTheBundleAndKey) {
  const auto refused = [](const Json& defaults, const std::string& fragment) {
    EXPECT_THAT(TunedAgentOptions(defaults, "models/x/v9"),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         ::testing::AllOf(HasSubstr("models/x/v9: agent_defaults"),
                                          HasSubstr(fragment))))
        << defaults.dump();
  };
  refused(Json::array(), "is not an object");
  refused({{"planer", Json::object()}}, "agent_defaults.planer is not a section");
  refused({{"planner", 3}}, "agent_defaults.planner is not an object");
  refused({{"planner", {{"max_bakup", 0.5}}}}, "planner.max_bakup is not an option");
  refused({{"planner", {{"max_backup", "0.75"}}}}, "planner.max_backup is \"0.75\"");
  refused({{"filter", {{"min_proposals", 2.5}}}}, "filter.min_proposals is 2.5");
  refused({{"planner", {{"max_backup", 1.5}}}}, "max_backup is 1.5");
  refused({{"planner", {{"max_queries", 0}}}}, "max_queries is 0");
  refused({{"planner", {{"reward_ordered_widening", 1}}}}, "planner.reward_ordered_widening is 1");
  refused({{"filter", {{"roughening", true}}}}, "filter.roughening is true");
  refused({{"filter", {{"mirrored_start", 1}}}}, "filter.mirrored_start is 1");
  refused({{"filter", {{"roughening", 2.0}}}}, "roughening is 2");
}

// A number of the right kind but past the field's C++ type is refused naming the rule, not
// wrapped (4294967297 read into an int was 1, a valid max_queries) nor made infinite.
TEST(TunedAgentOptionsTest, RefusesNumbersPastTheirFieldsTypeNamingTheRule) {
  const auto refused = [](const Json& defaults, const std::string& fragment) {
    EXPECT_THAT(TunedAgentOptions(defaults, "models/x/v9"),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(fragment)))
        << defaults.dump();
  };
  refused({{"planner", {{"max_queries", (int64_t{1} << 32) + 1}}}},
          "models/x/v9: agent_defaults.planner.max_queries is 4294967297; must be an integer in "
          "[-2147483648, 2147483647]");
  refused({{"filter", {{"num_particles", -(int64_t{1} << 32) + 60}}}},
          "agent_defaults.filter.num_particles is -4294967236; must be an integer in "
          "[-2147483648, 2147483647]");
  refused({{"planner", {{"max_queries", Json::parse("18446744073709551615")}}}},
          "planner.max_queries is 18446744073709551615; must be an integer");
  refused({{"planner", {{"exploration", 1e300}}}},
          "agent_defaults.planner.exploration is 1e+300; must be a finite number");
  refused({{"filter", {{"reseed_below", Json::array({-2.5})}}}},
          "agent_defaults.filter.reseed_below is an array of 1; must be a finite number");
  refused({{"filter", {{"hold_goal_particles", nullptr}}}},
          "agent_defaults.filter.hold_goal_particles is null; must be an integer in");
}

}  // namespace
}  // namespace vts::agent
