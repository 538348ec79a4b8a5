// File: call.h
// Call: the reactor of one unary RPC. It records the cancellation flag the planner polls (through
// StopCondition), and on Finish writes the request's metrics and its one structured log line
// (method, session, status, microseconds). It deletes itself in OnDone, after gRPC is done with it,
// so a worker may Finish it from any thread and must not touch it afterwards.
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>

#include "absl/status/status.h"
#include "server/metrics.h"
#include "server/status_convert.h"

namespace vts::server {

class Call final : public grpc::ServerUnaryReactor {
 public:
  Call(const char* method, std::string session, ServiceMetrics& metrics, bool log)
      : method_(method), session_(std::move(session)), metrics_(metrics), log_(log) {}

  void OnCancel() override { cancelled_.store(true, std::memory_order_relaxed); }
  void OnDone() override { delete this; }

  const std::atomic<bool>* cancelled() const { return &cancelled_; }
  void set_session(std::string id) { session_ = std::move(id); }

  // Finishes the RPC with `status` (mapped through status_convert.h). Call exactly once.
  void Done(const absl::Status& status) {
    const grpc::Status wire = ToGrpcStatus(status);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    metrics_.CountRequest(method_, wire.error_code(), seconds);
    if (log_) {
      // One fprintf per line, so concurrent lines do not interleave.
      std::fprintf(stderr,
                   "{\"rpc\":\"%s\",\"session\":\"%s\",\"code\":\"%s\",\"us\":%lld%s%s%s}\n",
                   method_, session_.c_str(), StatusCodeName(wire.error_code()),
                   static_cast<long long>(seconds * 1e6), wire.ok() ? "" : ",\"message\":\"",
                   wire.ok() ? "" : Escape(wire.error_message()).c_str(), wire.ok() ? "" : "\"");
    }
    Finish(wire);
  }

 private:
  static std::string Escape(const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '"' || c == '\\') out.push_back('\\');
      out.push_back(c == '\n' ? ' ' : c);
    }
    return out;
  }

  const char* method_;
  std::string session_;
  ServiceMetrics& metrics_;
  const bool log_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::atomic<bool> cancelled_{false};
};

}  // namespace vts::server
