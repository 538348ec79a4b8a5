// File: snapshot_fuzzer.cc
// fuzz_snapshot: a stored session (vts.internal.v1.SessionSnapshot, server/session_snapshot.h) as
// the Redis store reads it back, damaged or forged. Input: one control byte, then the bytes.
// Control bit 0 clear: the bytes are read as they are (ParseSession: the digest check stops almost
// every damaged input); set: the bytes are a snapshot's body and the digest is appended first, so
// that forged contents reach SessionFromSnapshot's checks and Agent::Restore. Invariants: a
// snapshot is either refused with DATA_LOSS (UNAVAILABLE for a model this process does not host)
// or restores to a session whose belief is finite and normalized, which serializes back to the
// same bytes, then takes an observation and a short plan like any other session, and is stored
// and restored again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_env.h"
#include "core/util/digest.h"

namespace vts::fuzz {
namespace {

void CheckSnapshot(uint8_t control, std::string bytes) {
  if (control & 1) {
    const uint64_t digest = Fnv1a64(bytes);
    bytes.append("\xA1\x06", 2);  // field 100, fixed64
    for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>((digest >> (8 * i)) & 0xff));
  }
  absl::StatusOr<server::Session> session = server::ParseSession("s-fuzz", bytes, AgentFactory());
  CheckCleanError(session.status(), {absl::StatusCode::kDataLoss, absl::StatusCode::kUnavailable},
                  "ParseSession");
  if (!session.ok()) return;
  if (session->id != "s-fuzz" || session->agent == nullptr) Fail("restored session incomplete");
  CheckBelief(*session->agent, "restored");
  const std::string written = server::SerializeSession(*session);
  absl::StatusOr<server::Session> again = server::ParseSession("s-fuzz", written, AgentFactory());
  if (!again.ok() || server::SerializeSession(*again) != written) Fail("snapshot round trip");

  // The restored session carries on: one observation of its domain, then a short plan.
  agent::Agent& agent = *session->agent;
  const domain::Domain& domain = agent.domain();
  Rng rng(1);
  const Observation o = domain.Sense(agent.belief().particles.states.row(0), rng);
  const std::optional<int> action =
      agent.has_observation() ? std::optional<int>(control % domain.spec().num_actions)
                              : std::nullopt;
  const absl::Status observed = agent.Observe(action, o);
  if (!observed.ok()) Fail("a restored session refuses its domain's observation: " + observed.ToString());
  CheckBelief(agent, "observed");
  planner::PlannerWorkspace ws;
  absl::StatusOr<planner::PlanResult> plan = agent.Plan(StopCondition::Queries(16), ws);
  if (!plan.ok()) Fail("a restored session cannot plan: " + plan.status().ToString());
  if (plan->action < 0 || plan->action >= domain.spec().num_actions) Fail("plan action out of range");
  // ... and is stored again.
  absl::StatusOr<server::Session> later =
      server::ParseSession("s-fuzz", server::SerializeSession(*session), AgentFactory());
  if (!later.ok()) Fail("a session that carried on does not restore: " + later.status().ToString());
}

}  // namespace
}  // namespace vts::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) { return vts::fuzz::InitializeTarget(); }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return vts::fuzz::WithControlByte(data, size, vts::fuzz::CheckSnapshot);
}
