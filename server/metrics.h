// File: metrics.h
// ServiceMetrics: the Prometheus metrics of the planning service (prometheus-cpp, scraped through
// MetricsHttpServer on --metrics_address): requests by method, model, tenant and code, request
// latency by method, model and tenant (model "" where the call named none or it failed before the
// lookup; tenant "" without --auth_tokens_file or before the token was checked, so both label sets
// are bounded: by the hosted models and by the tenants of the tokens file), requests in flight,
// the planning queue's depth, latency split into queue wait, belief update, network inference and
// tree search; live sessions in all and by model, expired sessions, sessions refused at a cap by
// tenant; vts_build_info{version}. Network inference (every observation-model call, timed by
// models::TimedObservationModel) is also part of the belief-update and tree-search times it
// happened in. Every method is thread safe.
#pragma once

#include <grpcpp/support/status.h>
#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <map>
#include <memory>
#include <string>

namespace vts::server {

class ServiceMetrics {
 public:
  ServiceMetrics();

  const std::shared_ptr<prometheus::Registry>& registry() const { return registry_; }

  void CountRequest(const std::string& method, const std::string& model, const std::string& tenant,
                    grpc::StatusCode code, double seconds);
  // Calls between handler entry and Finish (queued, running or waiting to be admitted).
  void AddInFlight(double delta) { in_flight_->Increment(delta); }
  void SetQueueDepth(int n) { queue_depth_->Set(n); }
  void ObserveQueueWait(double seconds) { queue_wait_->Observe(seconds); }
  void ObserveBeliefUpdate(double seconds) { belief_update_->Observe(seconds); }
  void ObserveTreeSearch(double seconds) { tree_search_->Observe(seconds); }
  void ObserveNetworkInference(double seconds) { network_inference_->Observe(seconds); }
  void SetActiveSessions(int n) { active_->Set(n); }
  void SetActiveSessionsByModel(const std::map<std::string, int>& by_model);
  void AddExpiredSessions(int n) { expired_->Increment(n); }
  void AddRejectedSession(const std::string& tenant) { rejected_->Add({{"tenant", tenant}}).Increment(); }

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* latency_;
  prometheus::Gauge* in_flight_;
  prometheus::Gauge* queue_depth_;
  prometheus::Histogram* queue_wait_;
  prometheus::Histogram* belief_update_;
  prometheus::Histogram* tree_search_;
  prometheus::Histogram* network_inference_;
  prometheus::Gauge* active_;
  prometheus::Family<prometheus::Gauge>* active_by_model_;
  prometheus::Counter* expired_;
  prometheus::Family<prometheus::Counter>* rejected_;
};

// The build's `git describe` (CMake's VTS_GIT_VERSION), as vts_build_info reports it.
const char* BuildVersion();

}  // namespace vts::server
