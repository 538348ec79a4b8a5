// File: session_calls.h
// What every client of ours sends for a session's decision and its end, so that vts-client (through
// RemoteController) and vts-loadgen speak the protocol alike. DecisionRequest: one ObserveAndPlan
// with the session's step as last seen as expected_step, so that a retry after a lost reply is
// answered from the server's record and never applied twice. CloseSession: best effort; a session
// not closed expires on the server.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "core/types.h"
#include "vts/v1/planner.grpc.pb.h"

namespace vts::client {

v1::ObserveAndPlanRequest DecisionRequest(const std::string& session_id,
                                          std::optional<int> executed_action, int expected_step,
                                          const Observation& observation);

void CloseSession(v1::PlannerService::StubInterface& stub, const std::string& session_id,
                  std::chrono::system_clock::time_point deadline);

}  // namespace vts::client
