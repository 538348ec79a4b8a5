// File: metrics.cc
// Buckets span 50 µs to 10 s: a Floor decision with the oracle takes about a millisecond, a learned
// model's or a time-budgeted one up to seconds.
#include "server/metrics.h"

#include "wire/status_convert.h"

#ifndef VTS_GIT_VERSION
#define VTS_GIT_VERSION "unknown"
#endif

namespace vts::server {
namespace {

prometheus::Histogram::BucketBoundaries LatencyBuckets() {
  return {5e-5, 1e-4, 2.5e-4, 5e-4, 1e-3, 2.5e-3, 5e-3, 1e-2, 2.5e-2,
          5e-2, 0.1,  0.25,   0.5,  1,    2.5,    5,    10};
}

prometheus::Histogram* Stage(prometheus::Registry& registry, const std::string& name,
                             const std::string& help) {
  return &prometheus::BuildHistogram().Name(name).Help(help).Register(registry).Add(
      {}, LatencyBuckets());
}

}  // namespace

ServiceMetrics::ServiceMetrics() : registry_(std::make_shared<prometheus::Registry>()) {
  requests_ = &prometheus::BuildCounter()
                   .Name("vts_requests_total")
                   .Help("RPCs answered, by method, model, tenant and status code")
                   .Register(*registry_);
  latency_ = &prometheus::BuildHistogram()
                  .Name("vts_request_latency_seconds")
                  .Help("Server-side RPC latency, from handler entry to Finish")
                  .Register(*registry_);
  in_flight_ = &prometheus::BuildGauge()
                    .Name("vts_requests_in_flight")
                    .Help("RPCs between handler entry and Finish")
                    .Register(*registry_)
                    .Add({});
  queue_depth_ = &prometheus::BuildGauge()
                      .Name("vts_queue_depth")
                      .Help("Requests waiting for a planning worker (--queue_capacity bounds it)")
                      .Register(*registry_)
                      .Add({});
  prometheus::BuildGauge()
      .Name("vts_build_info")
      .Help("Always 1; the version label is the server build's git describe")
      .Register(*registry_)
      .Add({{"version", BuildVersion()}})
      .Set(1);
  queue_wait_ = Stage(*registry_, "vts_queue_wait_seconds", "Time a request waited for a worker");
  belief_update_ = Stage(*registry_, "vts_belief_update_seconds", "Particle filter update time");
  tree_search_ = Stage(*registry_, "vts_tree_search_seconds", "PFT-DPW search time per decision");
  network_inference_ =
      Stage(*registry_, "vts_network_inference_seconds",
            "Observation-model time (Z, P, G) per belief update or decision, also counted in those");
  active_ = &prometheus::BuildGauge()
                 .Name("vts_sessions_active")
                 .Help("Live sessions (across the fleet with a shared session store)")
                 .Register(*registry_)
                 .Add({});
  active_by_model_ = &prometheus::BuildGauge()
                          .Name("vts_sessions_active_by_model")
                          .Help("Live sessions by model (across the fleet with a shared store)")
                          .Register(*registry_);
  expired_ = &prometheus::BuildCounter()
                  .Name("vts_sessions_expired_total")
                  .Help("Sessions removed after the idle timeout")
                  .Register(*registry_)
                  .Add({});
  rejected_ = &prometheus::BuildCounter()
                   .Name("vts_sessions_rejected_total")
                   .Help("Session creations refused at the session cap or the tenant's, by tenant")
                   .Register(*registry_);
}

void ServiceMetrics::CountRequest(const std::string& method, const std::string& model,
                                  const std::string& tenant, grpc::StatusCode code,
                                  double seconds) {
  requests_
      ->Add({{"method", method},
             {"model", model},
             {"tenant", tenant},
             {"code", wire::StatusCodeName(code)}})
      .Increment();
  latency_->Add({{"method", method}, {"model", model}, {"tenant", tenant}}, LatencyBuckets())
      .Observe(seconds);
}

void ServiceMetrics::SetActiveSessionsByModel(const std::map<std::string, int>& by_model) {
  for (const auto& [model, n] : by_model) active_by_model_->Add({{"model", model}}).Set(n);
}

const char* BuildVersion() { return VTS_GIT_VERSION; }

}  // namespace vts::server
