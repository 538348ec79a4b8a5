// File: session_calls_test.cc
// The decision request every client sends: the session, the action executed since the last one
// (absent at an episode's start), the step as last seen and the observation.
#include "client/session_calls.h"

#include <gtest/gtest.h>

namespace vts::client {
namespace {

TEST(DecisionRequestTest, CarriesTheSessionStepActionAndObservation) {
  Observation o;
  o.values = {0.25f, 1.5f};
  const v1::ObserveAndPlanRequest req = DecisionRequest("s-1", 3, 7, o);
  EXPECT_EQ(req.session_id(), "s-1");
  ASSERT_TRUE(req.has_executed_action());
  EXPECT_EQ(req.executed_action(), 3);
  EXPECT_EQ(req.expected_step(), 7);
  ASSERT_EQ(req.observation().vector().values_size(), 2);
  EXPECT_EQ(req.observation().vector().values(0), 0.25f);
  EXPECT_EQ(req.observation().vector().values(1), 1.5f);
}

TEST(DecisionRequestTest, TheFirstDecisionHasNoExecutedAction) {
  Observation o;
  o.values = {1.0f};
  const v1::ObserveAndPlanRequest req = DecisionRequest("s-2", std::nullopt, 0, o);
  EXPECT_FALSE(req.has_executed_action());
  EXPECT_EQ(req.expected_step(), 0);
}

}  // namespace
}  // namespace vts::client
