#include "client/session_calls.h"

#include <grpcpp/grpcpp.h>

#include "wire/proto_convert.h"

namespace vts::client {

v1::ObserveAndPlanRequest DecisionRequest(const std::string& session_id,
                                          std::optional<int> executed_action, int expected_step,
                                          const Observation& observation) {
  v1::ObserveAndPlanRequest req;
  req.set_session_id(session_id);
  if (executed_action.has_value()) req.set_executed_action(*executed_action);
  req.set_expected_step(expected_step);
  wire::ObservationToProto(observation, req.mutable_observation());
  return req;
}

void CloseSession(v1::PlannerService::StubInterface& stub, const std::string& session_id,
                  std::chrono::system_clock::time_point deadline) {
  grpc::ClientContext ctx;
  ctx.set_deadline(deadline);
  v1::CloseSessionRequest req;
  req.set_session_id(session_id);
  v1::CloseSessionResponse resp;
  stub.CloseSession(&ctx, req, &resp).ok();
}

}  // namespace vts::client
