// File: session.h
// Session: one episode as the service holds it — the Agent (belief, random state) plus what is
// needed to rebuild that Agent anywhere (model name, task overrides; the effective options live in
// the Agent) and the record that makes a retried observation safe. A plain value: the session
// stores (session_store.h) own sessions and hand them to one call at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "core/agent/agent.h"
#include "core/domain/domain_factory.h"

namespace vts::server {

// The last applied call that carried expected_step (see planner.proto, ObserveRequest).
struct AppliedCall {
  int expected_step = 0;
  uint64_t fingerprint = 0;  // RequestFingerprint of the request
  std::string response;      // serialized response message
};

struct Session {
  std::string id;
  std::string tenant;  // owner; empty without authentication
  std::string model;   // the registry name it was reset with
  domain::TaskOverrides task;
  std::unique_ptr<agent::Agent> agent;
  std::optional<AppliedCall> last_call;
};

}  // namespace vts::server
