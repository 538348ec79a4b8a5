// File: session_ops.cc
// Deadline policy: the planner gets the client's remaining time minus a reserve (a fifth of it, at
// most 5 ms) for converting and sending the reply; below 1 ms of usable time the call fails with
// DEADLINE_EXCEEDED before touching the session, rather than returning a plan the client cannot
// use.
#include "server/session_ops.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/message.h>

#include "absl/strings/str_cat.h"
#include "core/models/timed_observation_model.h"
#include "core/util/status_macros.h"
#include "core/util/digest.h"
#include "wire/proto_convert.h"

namespace vts::server {
namespace {

using std::chrono::microseconds;
constexpr microseconds kMinPlanTime{1000};
constexpr microseconds kMaxReserve{5000};

double Seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

absl::StatusOr<std::unique_ptr<agent::Agent>> MakeSessionAgent(const ModelEntry& entry,
                                                               const domain::TaskOverrides& task,
                                                               const agent::AgentOptions& options,
                                                               uint64_t seed) {
  std::shared_ptr<const domain::Domain> domain = entry.default_domain;  // shared when unchanged
  if (!task.empty()) {
    absl::StatusOr<std::unique_ptr<domain::Domain>> custom =
        domain::MakeDomain(entry.domain_name, task, entry.world);
    if (!custom.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("task: ", custom.status().message()));
    }
    domain = std::move(*custom);
  }
  VTS_ASSIGN_OR_RETURN(std::unique_ptr<agent::Agent> agent,
                       agent::Agent::Create(domain, entry.model, options));
  agent->Reset(seed);
  return agent;
}

absl::Status CheckStillWanted(std::chrono::system_clock::time_point deadline,
                              const std::atomic<bool>* cancelled) {
  if (deadline != std::chrono::system_clock::time_point::max() &&
      std::chrono::system_clock::now() >= deadline) {
    return absl::DeadlineExceededError("the client deadline passed before the request was served");
  }
  if (cancelled != nullptr && cancelled->load(std::memory_order_relaxed)) {
    return absl::CancelledError("the client cancelled the call before it was served");
  }
  return absl::OkStatus();
}

absl::StatusOr<microseconds> UsablePlanTime(microseconds remaining) {
  const microseconds usable = remaining - std::min(remaining / 5, kMaxReserve);
  if (usable < kMinPlanTime) {
    return absl::DeadlineExceededError(
        absl::StrCat("the client deadline leaves ", remaining.count(),
                     " us; planning needs at least ", kMinPlanTime.count(), " us"));
  }
  return usable;
}

absl::StatusOr<PlanSetup> PreparePlan(const Session& session, const v1::PlannerSettings& settings,
                                      std::chrono::system_clock::time_point deadline,
                                      const std::atomic<bool>* cancelled) {
  PlanSetup setup;
  if (wire::HasSettings(settings)) {
    VTS_ASSIGN_OR_RETURN(setup.override_options,
                         wire::ApplyPlannerSettings(settings, session.agent->options().planner));
  }
  setup.stop.WithCancelFlag(cancelled);
  if (deadline != std::chrono::system_clock::time_point::max()) {
    VTS_ASSIGN_OR_RETURN(const microseconds usable,
                         UsablePlanTime(std::chrono::duration_cast<microseconds>(
                             deadline - std::chrono::system_clock::now())));
    setup.stop.WithDeadline(std::chrono::steady_clock::now() + usable);
  }
  return setup;
}

absl::StatusOr<std::optional<int>> ExecutedMove(bool has_first_observation,
                                                std::optional<int> executed_action,
                                                bool reobserve) {
  if (executed_action.has_value() && reobserve) {
    return absl::InvalidArgumentError(
        "executed_action and reobserve: set one (a move was made, or the robot stayed put)");
  }
  if (!executed_action.has_value() && !reobserve && has_first_observation) {
    return absl::InvalidArgumentError(
        "executed_action: is required after the first observation of an episode; set reobserve "
        "to update the belief without a move");
  }
  return executed_action;
}

uint64_t RequestFingerprint(const google::protobuf::Message& request) {
  std::unique_ptr<google::protobuf::Message> copy(request.New());
  copy->CopyFrom(request);
  if (const auto* field = copy->GetDescriptor()->FindFieldByName("session_id")) {
    copy->GetReflection()->ClearField(copy.get(), field);
  }
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    copy->SerializeToCodedStream(&coded);
  }
  return Fnv1a64(bytes);
}

absl::StatusOr<std::optional<std::string>> CheckExpectedStep(const Session& session,
                                                            int expected_step,
                                                            uint64_t fingerprint) {
  if (session.last_call.has_value() && session.last_call->expected_step == expected_step &&
      session.last_call->fingerprint == fingerprint) {
    return session.last_call->response;
  }
  const int step = session.agent->belief().step;
  if (step != expected_step) {
    return absl::FailedPreconditionError(absl::StrCat(
        "expected_step is ", expected_step, " but the session is at step ", step,
        "; this call was not applied (GetBelief tells the session's state)"));
  }
  return std::nullopt;
}

absl::Status ObserveLocked(Session& session, std::optional<int> executed_action,
                           const Observation& observation, ServiceMetrics& metrics,
                           v1::ObserveResponse* response) {
  const auto start = std::chrono::steady_clock::now();
  models::InferenceClock::Take();
  VTS_RETURN_IF_ERROR(session.agent->Observe(executed_action, observation));
  const auto elapsed = std::chrono::steady_clock::now() - start;
  const double inference = Seconds(models::InferenceClock::Take());
  metrics.ObserveBeliefUpdate(Seconds(elapsed));
  metrics.ObserveNetworkInference(inference);
  response->set_inference_ms(inference * 1e3);
  response->set_step(session.agent->belief().step);
  response->set_depleted(session.agent->depleted());
  response->set_update_ms(Seconds(elapsed) * 1e3);
  const Eigen::RowVectorXf mean = session.agent->belief().particles.Mean();
  response->mutable_belief_mean()->Assign(mean.data(), mean.data() + mean.size());
  return absl::OkStatus();
}

absl::Status PlanLocked(Session& session, PlanSetup setup, planner::PlannerWorkspace& workspace,
                        ServiceMetrics& metrics, v1::PlanResponse* response) {
  agent::Agent& agent = *session.agent;
  if (!agent.has_observation()) {
    return absl::FailedPreconditionError(
        "Plan called before the first observation; send Observe (or ObserveAndPlan) first");
  }
  models::InferenceClock::Take();
  absl::StatusOr<planner::PlanResult> plan = agent.Plan(
      setup.stop, workspace,
      setup.override_options.has_value() ? &*setup.override_options : nullptr);
  const double inference = Seconds(models::InferenceClock::Take());
  if (!plan.ok()) return plan.status();
  metrics.ObserveTreeSearch(std::chrono::duration<double>(plan->elapsed).count());
  metrics.ObserveNetworkInference(inference);
  wire::PlanToProto(*plan, agent.domain().ActionVector(plan->action), response);
  response->mutable_diagnostics()->set_inference_ms(inference * 1e3);
  return absl::OkStatus();
}

}  // namespace vts::server
