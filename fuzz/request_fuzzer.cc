// File: request_fuzzer.cc
// fuzz_request: every vts.v1 message a server or a client parses from the network, through the
// conversions and checks wire/ and the handlers apply to it. Input: one byte choosing the message
// type (modulo the number of types), then the message's serialized bytes. A server request is
// validated as its handler does on the gRPC thread, and its observation is converted against every
// hosted model's shape as the worker does; a response (GetBelief, Plan) is converted as a client
// does. Invariants: errors are clean INVALID_ARGUMENT statuses with short messages; what converts
// converts back to the same value; a request's fingerprint ignores its session id.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz/fuzz_env.h"
#include "wire/client_text.h"
#include "wire/limits.h"

namespace vts::fuzz {
namespace {

using absl::StatusCode;

void CheckInvalid(const absl::Status& status, const char* where) {
  CheckCleanError(status, {StatusCode::kInvalidArgument}, where);
}

void CheckName(absl::string_view field, const std::string& value) {
  const absl::Status st = wire::CheckNameLength(field, value);
  CheckInvalid(st, "CheckNameLength");
  if (st.ok() != (value.size() <= wire::kMaxNameBytes)) Fail("CheckNameLength: wrong verdict");
  if (wire::QuoteClientText(value).size() > 4 * wire::kQuotedPrefixChars + 40) {
    Fail("QuoteClientText: quote too long");
  }
}

void CheckPlannerSettings(const v1::PlannerSettings& settings,
                          const planner::PlannerOptions& base) {
  absl::StatusOr<planner::PlannerOptions> options = wire::ApplyPlannerSettings(settings, base);
  CheckInvalid(options.status(), "ApplyPlannerSettings");
  if (!options.ok()) return;
  // What SettingsToProto writes, the Apply functions read back unchanged (a stored session's
  // effective settings are restored this way).
  v1::PlannerSettings written;
  wire::SettingsToProto(*options, &written);
  absl::StatusOr<planner::PlannerOptions> again =
      wire::ApplyPlannerSettings(written, planner::PlannerOptions());
  if (!again.ok()) Fail("planner settings do not read back: " + again.status().ToString());
  v1::PlannerSettings rewritten;
  wire::SettingsToProto(*again, &rewritten);
  if (rewritten.SerializeAsString() != written.SerializeAsString()) {
    Fail("planner settings change on a round trip: " + written.ShortDebugString() + " -> " +
         rewritten.ShortDebugString());
  }
}

void CheckReset(const v1::ResetRequest& req) {
  CheckName("model", req.model());
  CheckName("session_id", req.session_id());
  absl::StatusOr<domain::TaskOverrides> task = wire::TaskFromProto(req.task(), "task");
  CheckInvalid(task.status(), "TaskFromProto");
  if (task.ok()) {
    v1::TaskOverrides written;
    wire::TaskToProto(*task, &written);
    absl::StatusOr<domain::TaskOverrides> again = wire::TaskFromProto(written);
    if (!again.ok()) Fail("task does not read back: " + again.status().ToString());
    v1::TaskOverrides rewritten;
    wire::TaskToProto(*again, &rewritten);
    if (rewritten.SerializeAsString() != written.SerializeAsString()) Fail("task round trip");
  }
  for (const std::shared_ptr<const server::ModelEntry>& hosted : HostedModels()) {
    const server::ModelEntry& entry = *hosted;
    absl::StatusOr<agent::AgentOptions> options = wire::ApplySettings(
        req.settings(), req.filter(), entry.defaults);
    CheckInvalid(options.status(), "ApplySettings");
    CheckPlannerSettings(req.settings(), entry.defaults.planner);
    if (options.ok()) {
      v1::FilterSettings written;
      wire::FilterSettingsToProto(options->filter, &written);
      absl::StatusOr<belief::FilterOptions> again =
          wire::ApplyFilterSettings(written, options->filter);
      if (!again.ok() || again->num_particles != options->filter.num_particles ||
          again->min_proposals != options->filter.min_proposals) {
        Fail("filter settings round trip");
      }
    }
    // The domain judges a task (traps outside the map, a goal in a wall) as MakeSessionAgent asks.
    if (task.ok() && !task->empty()) {
      CheckInvalid(domain::MakeDomain(entry.domain_name, *task).status(), "MakeDomain");
    }
  }
}

// As the worker converts an observation against the session's model, for every hosted shape.
void CheckObservation(const v1::Observation& proto) {
  for (const std::shared_ptr<const server::ModelEntry>& hosted : HostedModels()) {
    const server::ModelEntry& entry = *hosted;
    const domain::DomainSpec& spec = entry.default_domain->spec();
    absl::StatusOr<Observation> o = wire::ObservationFromProto(proto, spec);
    CheckInvalid(o.status(), "ObservationFromProto");
    if (!o.ok()) continue;
    if (o->is_image()) {
      if (o->height != spec.image_height || o->width != spec.image_width ||
          o->channels != spec.image_channels ||
          o->pixels.size() != static_cast<size_t>(o->height) * o->width * o->channels) {
        Fail("an accepted image has the wrong shape");
      }
    } else if (o->values.size() > static_cast<size_t>(wire::kMaxObservationValues)) {
      Fail("an accepted vector is too long");
    }
    v1::Observation written;
    wire::ObservationToProto(*o, &written);
    absl::StatusOr<Observation> again = wire::ObservationFromProto(written, spec);
    if (!again.ok()) Fail("observation does not read back: " + again.status().ToString());
    if (again->pixels != o->pixels || again->height != o->height) Fail("observation round trip");
    // Values compare bitwise: NaN is the domain's to refuse, and must survive the trip.
    if (again->values.size() != o->values.size() ||
        (!o->values.empty() && std::memcmp(again->values.data(), o->values.data(),
                                           o->values.size() * sizeof(float)) != 0)) {
      Fail("observation values round trip");
    }
    // The agent's own check: a malformed observation is refused, never encoded.
    const absl::Status valid = entry.default_domain->ValidateObservation(*o);
    CheckInvalid(valid, "ValidateObservation");
  }
}

template <typename Request>
void CheckFingerprint(const Request& req) {
  Request other = req;
  other.set_session_id(req.session_id() + "x");
  if (server::RequestFingerprint(req) != server::RequestFingerprint(other)) {
    Fail("the fingerprint depends on the session id");
  }
}

template <typename Request>
void CheckObserveRequest(const Request& req) {
  CheckName("session_id", req.session_id());
  for (bool first_done : {false, true}) {
    CheckInvalid(server::ExecutedMove(first_done,
                                      req.has_executed_action()
                                          ? std::optional<int>(req.executed_action())
                                          : std::nullopt,
                                      req.reobserve())
                     .status(),
                 "ExecutedMove");
  }
  CheckObservation(req.observation());
  CheckFingerprint(req);
}

void CheckPlanSettings(const v1::PlannerSettings& settings) {
  if (!wire::HasSettings(settings)) return;
  for (const std::shared_ptr<const server::ModelEntry>& hosted : HostedModels()) {
    const server::ModelEntry& entry = *hosted;
    CheckPlannerSettings(settings, entry.defaults.planner);
  }
}

template <typename Message>
bool Parse(const std::string& bytes, Message* message) {
  return message->ParseFromString(bytes);
}

// kind modulo 9 chooses the message type.
void CheckMessage(uint8_t kind, const std::string& bytes) {
  switch (kind % 9) {
    case 0: {
      v1::ResetRequest req;
      if (Parse(bytes, &req)) CheckReset(req);
      break;
    }
    case 1: {
      v1::ObserveRequest req;
      if (Parse(bytes, &req)) CheckObserveRequest(req);
      break;
    }
    case 2: {
      v1::PlanRequest req;
      if (!Parse(bytes, &req)) break;
      CheckName("session_id", req.session_id());
      CheckPlanSettings(req.settings());
      break;
    }
    case 3: {
      v1::ObserveAndPlanRequest req;
      if (!Parse(bytes, &req)) break;
      CheckObserveRequest(req);
      CheckPlanSettings(req.settings());
      break;
    }
    case 4: {
      v1::CloseSessionRequest req;
      if (Parse(bytes, &req)) CheckName("session_id", req.session_id());
      break;
    }
    case 5: {
      v1::GetBeliefRequest req;
      if (Parse(bytes, &req)) CheckName("session_id", req.session_id());
      break;
    }
    case 6: {
      v1::ListModelsRequest req;
      Parse(bytes, &req);
      break;
    }
    case 7: {  // what a client makes of a server's GetBelief answer
      v1::GetBeliefResponse resp;
      if (!Parse(bytes, &resp)) break;
      absl::StatusOr<ParticleSet> set = wire::BeliefFromProto(resp);
      CheckInvalid(set.status(), "BeliefFromProto");
      if (set.ok() && (set->size() != resp.num_particles() || set->dim() != resp.state_dim())) {
        Fail("BeliefFromProto: wrong shape");
      }
      break;
    }
    case 8: {  // what a client makes of a server's Plan answer
      v1::PlanResponse resp;
      if (!Parse(bytes, &resp)) break;
      const planner::PlanResult plan = wire::PlanFromProto(resp);
      if (plan.root_actions.size() != static_cast<size_t>(resp.diagnostics().root_actions_size())) {
        Fail("PlanFromProto: root actions lost");
      }
      break;
    }
  }
}

}  // namespace
}  // namespace vts::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) { return vts::fuzz::InitializeTarget(); }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return vts::fuzz::WithControlByte(data, size, vts::fuzz::CheckMessage);
}
