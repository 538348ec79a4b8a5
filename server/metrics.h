// File: metrics.h
// ServiceMetrics: the Prometheus metrics of the planning service (prometheus-cpp, scraped through
// MetricsHttpServer on --metrics_port): requests by method and code, request latency, and
// latency split into queue wait, belief update, network inference and tree search; active, expired
// and rejected sessions. Network inference (every observation-model call, timed by
// models::TimedObservationModel) is also part of the belief-update and tree-search times it
// happened in. Every method is thread safe.
#pragma once

#include <grpcpp/support/status.h>
#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <memory>
#include <string>

namespace vts::server {

class ServiceMetrics {
 public:
  ServiceMetrics();

  const std::shared_ptr<prometheus::Registry>& registry() const { return registry_; }

  void CountRequest(const std::string& method, grpc::StatusCode code, double seconds);
  void ObserveQueueWait(double seconds) { queue_wait_->Observe(seconds); }
  void ObserveBeliefUpdate(double seconds) { belief_update_->Observe(seconds); }
  void ObserveTreeSearch(double seconds) { tree_search_->Observe(seconds); }
  void ObserveNetworkInference(double seconds) { network_inference_->Observe(seconds); }
  void SetActiveSessions(int n) { active_->Set(n); }
  void AddExpiredSessions(int n) { expired_->Increment(n); }
  void AddRejectedSession() { rejected_->Increment(); }

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* latency_;
  prometheus::Histogram* queue_wait_;
  prometheus::Histogram* belief_update_;
  prometheus::Histogram* tree_search_;
  prometheus::Histogram* network_inference_;
  prometheus::Gauge* active_;
  prometheus::Counter* expired_;
  prometheus::Counter* rejected_;
};

// "OK", "INVALID_ARGUMENT", ...: the canonical names used in metric labels and log lines.
const char* StatusCodeName(grpc::StatusCode code);

}  // namespace vts::server
