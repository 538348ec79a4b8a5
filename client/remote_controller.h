// File: remote_controller.h
// RemoteController: an eval::Controller backed by a planning session on a vts-server, so that
// vts-client runs the very episode loop and report of vts-eval with the decisions made remotely.
// Reset → Reset RPC (the first creates the session, later ones restart it), Decide → one
// ObserveAndPlan RPC, Belief → GetBelief. plan_ms is the server's belief update + search time; the
// round trip of every Decide is kept separately for the service-overhead figure. Calls that fail
// UNAVAILABLE or ABORTED are retried (retry.h); Decide sends expected_step, so a retry after a
// lost reply or a replica's death gets the decision the session already made, never a second one.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "client/retry.h"
#include "core/eval/controller.h"
#include "vts/v1/planner.grpc.pb.h"

namespace vts::client {

struct RemoteOptions {
  std::string model = "floor/oracle";
  v1::PlannerSettings settings;
  v1::TaskOverrides task;
  std::chrono::milliseconds deadline{0};  // per Decide attempt; 0: none
  RetryPolicy retry;
};

class RemoteController final : public eval::Controller {
 public:
  RemoteController(std::shared_ptr<v1::PlannerService::StubInterface> stub, RemoteOptions options);
  ~RemoteController() override;  // closes the session

  absl::Status Reset(uint64_t seed) override;
  absl::StatusOr<eval::Decision> Decide(std::optional<int> executed_action,
                                        const Observation& observation) override;
  absl::StatusOr<ParticleSet> Belief() override;

  const std::string& session_id() const { return session_id_; }
  const std::vector<double>& round_trip_ms() const { return round_trip_ms_; }
  int retries() const { return retries_; }

 private:
  std::shared_ptr<v1::PlannerService::StubInterface> stub_;
  RemoteOptions options_;
  std::string session_id_;
  int step_ = 0;  // the session's step as last seen: expected_step of the next Decide
  std::vector<double> round_trip_ms_;
  int retries_ = 0;
};

}  // namespace vts::client
