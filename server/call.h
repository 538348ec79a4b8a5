// File: call.h
// Call: the reactor of one unary RPC. It records the cancellation flag the planner polls (through
// StopCondition), and on Finish writes the request's metrics and its one structured log line
// (server/log.h: rpc, session, code, microseconds, and the message of an error; level warning for
// errors). It deletes itself in OnDone, after gRPC is done with it,
// so a worker may Finish it from any thread and must not touch it afterwards.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "server/log.h"
#include "server/metrics.h"
#include "wire/limits.h"
#include "wire/status_convert.h"

namespace vts::server {

class Call final : public grpc::ServerUnaryReactor {
 public:
  // Only a prefix of the client's session id is kept: an honest id is shorter, a megabyte one must
  // not reach the log whole.
  Call(const char* method, std::string_view session, ServiceMetrics& metrics, bool log)
      : method_(method),
        session_(session.substr(0, wire::kMaxNameBytes)),
        metrics_(metrics),
        log_(log) {
    metrics_.AddInFlight(1);
  }

  void OnCancel() override { cancelled_.store(true, std::memory_order_relaxed); }
  void OnDone() override { delete this; }

  const std::atomic<bool>* cancelled() const { return &cancelled_; }
  void set_session(std::string id) { session_ = std::move(id); }
  // The model the call acts on, once known: a label of its metrics and a field of its log line.
  void set_model(std::string model) { model_ = std::move(model); }
  // The authenticated tenant (server/auth.h); empty when the server takes no tokens.
  const std::string& tenant() const { return tenant_; }
  // The tenant's cap on its live sessions (0: none of its own), for a Reset that creates one.
  int tenant_cap() const { return tenant_cap_; }
  void set_tenant(std::string tenant, int cap) {
    tenant_ = std::move(tenant);
    tenant_cap_ = cap;
  }

  // Finishes the RPC with `status` (mapped through status_convert.h). Call exactly once.
  void Done(const absl::Status& status) {
    const grpc::Status sent = wire::ToGrpcStatus(status);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    metrics_.CountRequest(method_, model_, tenant_, sent.error_code(), seconds);
    metrics_.AddInFlight(-1);
    if (log_) {
      const auto micros = static_cast<int64_t>(seconds * 1e6);
      const std::string code = wire::StatusCodeName(sent.error_code());
      if (sent.ok()) {
        LogLine(LogLevel::kInfo, {{"rpc", method_},
                                  {"session", session_},
                                  {"tenant", tenant_},
                                  {"model", model_},
                                  {"code", code},
                                  {"us", micros}});
      } else {
        LogLine(LogLevel::kWarning, {{"rpc", method_},
                                     {"session", session_},
                                     {"tenant", tenant_},
                                     {"model", model_},
                                     {"code", code},
                                     {"us", micros},
                                     {"message", sent.error_message()}});
      }
    }
    Finish(sent);
  }

 private:
  const char* method_;
  std::string session_;
  std::string tenant_;
  int tenant_cap_ = 0;
  std::string model_;
  ServiceMetrics& metrics_;
  const bool log_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::atomic<bool> cancelled_{false};
};

}  // namespace vts::server
