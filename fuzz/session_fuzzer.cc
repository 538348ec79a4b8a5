// File: session_fuzzer.cc
// fuzz_session: sessions in the in-memory store driven by a fuzzed sequence of calls, each one
// doing what its PlanningService handler and worker do, in the same order and with the same
// functions (wire/ conversions and checks, server/session_ops.h, the store's leases), without the
// gRPC plumbing (reactors, worker pool, deadlines: the planning service tests cover those).
//
// Input: records of one op byte, a 2-byte little-endian length and that many bytes of the op's
// request message. Op (low 3 bits): 0 Reset, 1 Observe, 2 Plan, 3 ObserveAndPlan, 4 GetBelief,
// 5 CloseSession, 6 ObserveAndPlan with the observation replaced by one the session's domain
// senses at its first particle (so beliefs move as in an episode); bit 7: the call comes from a
// second tenant (capped at 2 sessions of the store's 4). A session_id of one byte b names the
// (b mod n)-th session created so far (ids count up, so that runs repeat). To keep one input
// fast, plans stop after 16 simulations, and a session has at most 32 particles in its belief and
// per tree node (32 when the Reset leaves them unset; calls asking for more are skipped). Plans
// have no time budget and one search thread (fuzz_env.h, WithoutClockOrThreads).
//
// Invariants, after every call: errors are clean statuses of the expected codes; a failed call
// leaves its session exactly as it was (its snapshot bytes are unchanged), except that
// ObserveAndPlan keeps an observation whose plan failed; a session's belief stays finite and
// normalized; a plan's action is in range; every session survives a snapshot round trip byte for
// byte.
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "absl/strings/str_format.h"
#include "fuzz/fuzz_env.h"
#include "server/memory_session_store.h"
#include "wire/client_text.h"

namespace vts::fuzz {
namespace {

using absl::StatusCode;
using server::Session;
using server::SessionLease;

constexpr int kMaxSessions = 4;
// The second tenant has a cap of its own (2 sessions); the first has none but the store's.
int TenantCap(const std::string& tenant) { return tenant.empty() ? 0 : 2; }
constexpr int kMaxParticles = 32;  // belief and tree nodes
constexpr int64_t kPlanQueries = 16;

class Driver {
 public:
  // Session ids count up ("s-" and 32 hex digits, like NewSessionId's): random ones would make
  // the store's map and the comparisons libFuzzer traces differ from run to run.
  Driver()
      : store_(kMaxSessions, std::chrono::minutes(10),
               [this] { return absl::StrFormat("s-%032x", ++made_); }) {}

  void Run(int op, const std::string& tenant, const uint8_t* data, size_t size);

 private:
  std::string ResolveId(const std::string& id) const {
    if (id.size() != 1 || ids_.empty()) return id;
    return ids_[static_cast<uint8_t>(id[0]) % ids_.size()];
  }
  absl::Status Reset(v1::ResetRequest req, const std::string& tenant);
  // Observe and ObserveAndPlan (settings non-null): PlanningService::ObserveWork.
  template <typename Request>
  absl::Status ObserveWork(const Request& req, const v1::PlannerSettings* settings, bool sensed,
                           const std::string& tenant);
  absl::Status Plan(const v1::PlanRequest& req, const std::string& tenant);
  absl::Status GetBelief(const v1::GetBeliefRequest& req, const std::string& tenant);

  void CheckSession(const Session& session, const char* where);
  // Snapshot bytes of the session (empty when it is unknown to `tenant`).
  std::string Snapshot(const std::string& id, const std::string& tenant) {
    absl::StatusOr<SessionLease> lease = store_.Acquire(id, tenant);
    return lease.ok() ? server::SerializeSession(**lease) : std::string();
  }

  static server::ServiceMetrics& Metrics() {
    static server::ServiceMetrics* metrics = new server::ServiceMetrics();
    return *metrics;
  }

  int made_ = 0;  // sessions created
  server::MemorySessionStore store_;
  planner::PlannerWorkspace workspace_;
  std::vector<std::string> ids_;  // created, in order (closed ones included)
  bool observed_ = false;         // the failed call applied its observation (ObserveAndPlan)
};

absl::Status CheckSessionCall(const std::string& id) {
  if (id.empty()) return absl::InvalidArgumentError("session_id: is empty");
  return wire::CheckNameLength("session_id", id);
}

void Driver::CheckSession(const Session& session, const char* where) {
  CheckBelief(*session.agent, where);
  const std::string bytes = server::SerializeSession(session);
  absl::StatusOr<Session> restored = server::ParseSession(session.id, bytes, AgentFactory());
  if (!restored.ok()) Fail(absl::StrCat(where, ": snapshot does not restore: ", restored.status().ToString()));
  if (server::SerializeSession(*restored) != bytes) Fail(absl::StrCat(where, ": snapshot round trip"));
}

absl::Status Driver::Reset(v1::ResetRequest req, const std::string& tenant) {
  VTS_RETURN_IF_ERROR(wire::CheckNameLength("model", req.model()));
  VTS_RETURN_IF_ERROR(wire::CheckNameLength("session_id", req.session_id()));
  VTS_ASSIGN_OR_RETURN(std::shared_ptr<const server::ModelEntry> entry,
                       Registry().FindForNewSession(req.model()));
  VTS_RETURN_IF_ERROR(wire::ApplySettings(req.settings(), req.filter(), entry->defaults).status());
  VTS_ASSIGN_OR_RETURN(const domain::TaskOverrides task, wire::TaskFromProto(req.task(), "task"));
  const bool restart = !req.session_id().empty();
  if (!restart) VTS_RETURN_IF_ERROR(store_.CheckRoom(tenant, TenantCap(tenant)));
  // The session keeps the version Reset resolved ("floor/latest" is a name for new sessions
  // only): the fuzzer found that this harness, keeping the alias, could not build its agent.
  VTS_ASSIGN_OR_RETURN(std::unique_ptr<agent::Agent> agent,
                       MakeAgent(*entry, req.settings(), req.filter(), task, req.seed()));
  std::optional<SessionLease> lease;
  if (restart) {
    VTS_ASSIGN_OR_RETURN(lease, store_.Acquire(req.session_id(), tenant));
    Session& session = **lease;
    session.model = entry->name;
    session.task = task;
    session.agent = std::move(agent);
    session.last_call.reset();
    VTS_RETURN_IF_ERROR(store_.Commit(*lease));
  } else {
    Session session;
    session.tenant = tenant;
    session.model = entry->name;
    session.task = task;
    session.agent = std::move(agent);
    VTS_ASSIGN_OR_RETURN(lease, store_.Create(std::move(session), TenantCap(tenant)));
    ids_.push_back((*lease)->id);
  }
  CheckSession(**lease, "Reset");
  return absl::OkStatus();
}

template <typename Request>
absl::Status Driver::ObserveWork(const Request& req, const v1::PlannerSettings* settings,
                                 bool sensed, const std::string& tenant) {
  VTS_RETURN_IF_ERROR(CheckSessionCall(req.session_id()));
  VTS_ASSIGN_OR_RETURN(SessionLease lease, store_.Acquire(req.session_id(), tenant));
  Session& session = *lease;
  const domain::Domain& domain = session.agent->domain();
  Observation observation;
  if (sensed) {
    Rng rng(static_cast<uint64_t>(session.agent->belief().step));
    observation = domain.Sense(session.agent->belief().particles.states.row(0), rng);
  } else {
    VTS_ASSIGN_OR_RETURN(observation, wire::ObservationFromProto(req.observation(), domain.spec()));
  }
  std::optional<int> executed, expected;
  if (req.has_executed_action()) executed = req.executed_action();
  if (req.has_expected_step()) expected = req.expected_step();
  const uint64_t fingerprint = expected.has_value() ? server::RequestFingerprint(req) : 0;
  if (expected.has_value()) {
    VTS_ASSIGN_OR_RETURN(std::optional<std::string> stored,
                         server::CheckExpectedStep(session, *expected, fingerprint));
    if (stored.has_value()) {
      const bool readable = settings != nullptr ? v1::ObserveAndPlanResponse().ParseFromString(*stored)
                                                : v1::ObserveResponse().ParseFromString(*stored);
      if (!readable) {
        return absl::DataLossError("the stored response of the retried call cannot be read");
      }
      return absl::OkStatus();
    }
  }
  VTS_ASSIGN_OR_RETURN(const std::optional<int> move,
                       server::ExecutedMove(session.agent->has_observation(), executed,
                                            req.reobserve()));
  std::optional<server::PlanSetup> setup;
  if (settings != nullptr) {
    VTS_ASSIGN_OR_RETURN(setup, server::PreparePlan(session, *settings,
                                                    std::chrono::system_clock::time_point::max(),
                                                    nullptr));
    setup->stop = StopCondition::Queries(kPlanQueries);
    if (setup->override_options.has_value()) WithoutClockOrThreads(*setup->override_options);
  }
  v1::ObserveAndPlanResponse resp;
  server::ServiceMetrics& metrics = Metrics();
  VTS_RETURN_IF_ERROR(server::ObserveLocked(session, move, observation, metrics,
                                            resp.mutable_observe()));
  observed_ = true;
  absl::Status planned = absl::OkStatus();
  if (setup.has_value()) {
    planned = server::PlanLocked(session, std::move(*setup), workspace_, metrics,
                                 resp.mutable_plan());
    if (planned.ok() && (resp.plan().action() < 0 ||
                         resp.plan().action() >= domain.spec().num_actions)) {
      Fail("plan action out of range");
    }
  }
  if (expected.has_value() && planned.ok()) {
    session.last_call = server::AppliedCall{*expected, fingerprint, resp.SerializeAsString()};
  }
  VTS_RETURN_IF_ERROR(store_.Commit(lease));
  CheckSession(session, settings != nullptr ? "ObserveAndPlan" : "Observe");
  return planned;
}

absl::Status Driver::Plan(const v1::PlanRequest& req, const std::string& tenant) {
  VTS_RETURN_IF_ERROR(CheckSessionCall(req.session_id()));
  VTS_ASSIGN_OR_RETURN(SessionLease lease, store_.Acquire(req.session_id(), tenant));
  VTS_ASSIGN_OR_RETURN(server::PlanSetup setup,
                       server::PreparePlan(*lease, req.settings(),
                                           std::chrono::system_clock::time_point::max(), nullptr));
  setup.stop = StopCondition::Queries(kPlanQueries);
  if (setup.override_options.has_value()) WithoutClockOrThreads(*setup.override_options);
  v1::PlanResponse resp;
  VTS_RETURN_IF_ERROR(server::PlanLocked(*lease, std::move(setup), workspace_, Metrics(), &resp));
  const domain::DomainSpec& spec = lease->agent->domain().spec();
  if (resp.action() < 0 || resp.action() >= spec.num_actions ||
      resp.action_vector_size() != spec.action_dim) {
    Fail("plan action out of range");
  }
  VTS_RETURN_IF_ERROR(store_.Commit(lease));
  CheckSession(*lease, "Plan");
  return absl::OkStatus();
}

absl::Status Driver::GetBelief(const v1::GetBeliefRequest& req, const std::string& tenant) {
  VTS_RETURN_IF_ERROR(CheckSessionCall(req.session_id()));
  VTS_ASSIGN_OR_RETURN(SessionLease lease, store_.Acquire(req.session_id(), tenant));
  v1::GetBeliefResponse resp;
  wire::BeliefToProto(lease->agent->belief(), &resp);
  absl::StatusOr<ParticleSet> back = wire::BeliefFromProto(resp);
  if (!back.ok() || back->states != lease->agent->belief().particles.states) {
    Fail("GetBelief does not read back");
  }
  return absl::OkStatus();
}

template <typename Message>
bool Parse(const uint8_t* data, size_t size, Message* message) {
  return message->ParseFromArray(data, static_cast<int>(size));
}

void Driver::Run(int op, const std::string& tenant, const uint8_t* data, size_t size) {
  std::string id;  // the session the call names, resolved
  absl::Status status;
  std::string before;
  observed_ = false;
  auto start = [&](auto& req) {
    req.set_session_id(ResolveId(req.session_id()));
    id = req.session_id();
    before = Snapshot(id, tenant);
  };
  switch (op) {
    case 0: {
      v1::ResetRequest req;
      if (!Parse(data, size, &req)) return;
      if (req.filter().num_particles() > kMaxParticles ||
          req.settings().particles_per_node() > kMaxParticles) {
        return;
      }
      // Unset, the service's defaults (100 particles each): kept small here for speed.
      if (!req.filter().has_num_particles()) req.mutable_filter()->set_num_particles(kMaxParticles);
      if (!req.settings().has_particles_per_node()) {
        req.mutable_settings()->set_particles_per_node(kMaxParticles);
      }
      start(req);
      status = Reset(req, tenant);
      break;
    }
    case 1: {
      v1::ObserveRequest req;
      if (!Parse(data, size, &req)) return;
      start(req);
      status = ObserveWork(req, nullptr, false, tenant);
      break;
    }
    case 2: {
      v1::PlanRequest req;
      if (!Parse(data, size, &req) || req.settings().particles_per_node() > kMaxParticles) return;
      start(req);
      status = Plan(req, tenant);
      break;
    }
    case 3:
    case 6: {
      v1::ObserveAndPlanRequest req;
      if (!Parse(data, size, &req) || req.settings().particles_per_node() > kMaxParticles) return;
      start(req);
      status = ObserveWork(req, &req.settings(), op == 6, tenant);
      break;
    }
    case 4: {
      v1::GetBeliefRequest req;
      if (!Parse(data, size, &req)) return;
      start(req);
      status = GetBelief(req, tenant);
      break;
    }
    case 5: {
      v1::CloseSessionRequest req;
      if (!Parse(data, size, &req)) return;
      start(req);
      status = CheckSessionCall(req.session_id());
      if (status.ok()) status = store_.Close(req.session_id(), tenant);
      if (status.ok() && !Snapshot(id, tenant).empty()) Fail("a closed session is still there");
      if (status.ok()) return;
      break;
    }
    default:
      return;
  }
  CheckCleanError(status,
                  {StatusCode::kInvalidArgument, StatusCode::kFailedPrecondition,
                   StatusCode::kNotFound, StatusCode::kResourceExhausted},
                  "call");
  if (!status.ok() && !observed_ && Snapshot(id, tenant) != before) {
    Fail("a failed call changed its session: " + status.ToString());
  }
}

// The input's records, one call each, in one fresh store; returns libFuzzer's 0.
int RunCalls(const uint8_t* data, size_t size) {
  Driver driver;
  while (size >= 3) {
    const uint8_t op = data[0];
    const size_t length = std::min<size_t>(data[1] | (size_t{data[2]} << 8), size - 3);
    driver.Run(op & 7, (op & 0x80) ? "tenant-b" : "", data + 3, length);
    data += 3 + length;
    size -= 3 + length;
  }
  return 0;
}

}  // namespace
}  // namespace vts::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) { return vts::fuzz::InitializeTarget(); }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return vts::fuzz::RunCalls(data, size);
}
