// File: planning_service.cc
// Handlers of vts.v1.PlannerService. Each one checks what it can on the gRPC thread (cheap, never
// blocking: readiness, the request's own fields) and queues the rest on the worker pool; the
// worker leases the session from the store (calls on one session wait for each other on a
// replica, and lose with ABORTED across replicas, see session_store.h), converts an observation
// against the session's model (an image must have its shape before it is decoded), calls the
// Agent through session_ops, commits what changed and finishes the call. A call that fails
// changes nothing.
#include "server/planning_service.h"

#include "absl/strings/str_cat.h"
#include "core/models/world_bundle.h"
#include "core/util/status_macros.h"
#include "server/auth.h"
#include "server/call.h"
#include "server/log.h"
#include "server/memory_session_store.h"
#include "server/session_ops.h"
#include "wire/client_text.h"
#include "wire/proto_convert.h"

namespace vts::server {
namespace {

}  // namespace

PlanningService::PlanningService(ServiceOptions options)
    : PlanningService(options, nullptr) {}

PlanningService::PlanningService(ServiceOptions options, StoreFactory make_store)
    : options_(options),
      registry_(options.idle_timeout),
      pool_(options.workers, options.queue_capacity) {
  SessionAgentFactory make_agent = [this](const std::string& model,
                                          const v1::PlannerSettings& settings,
                                          const v1::FilterSettings& filter,
                                          const domain::TaskOverrides& task)
      -> absl::StatusOr<std::unique_ptr<agent::Agent>> {
    VTS_ASSIGN_OR_RETURN(std::shared_ptr<const ModelEntry> entry, registry_.FindForSession(model));
    return MakeAgent(*entry, settings, filter, task, 0);
  };
  store_ = make_store ? make_store(std::move(make_agent))
                      : std::make_unique<MemorySessionStore>(options.max_sessions,
                                                             options.idle_timeout);
  store_->on_counts_changed = [this] { RefreshSessionGauges(); };
  store_->on_expired = [this](int n) { metrics_.AddExpiredSessions(n); };
  store_->on_rejected = [this](const std::string& tenant) { metrics_.AddRejectedSession(tenant); };
  store_->StartExpiry();
}

PlanningService::~PlanningService() { pool_.Shutdown(); }

void PlanningService::RefreshSessionGauges() {
  std::lock_guard<std::mutex> lock(gauges_mutex_);
  if (absl::StatusOr<int> n = store_->Count(); n.ok()) metrics_.SetActiveSessions(*n);
  if (auto by_model = store_->CountByModel(); by_model.ok()) {
    metrics_.SetActiveSessionsByModel(*by_model);
  }
}

absl::Status PlanningService::LoadModels(const std::vector<ModelSource>& sources) {
  const ModelRegistry::LoadReport report = registry_.Load(sources, /*retire_missing=*/false);
  if (options_.require_models && !report.first_error.ok()) return report.first_error;
  if (options_.require_models && report.learned_serving == 0) {
    return absl::FailedPreconditionError(
        "--require_models: no learned model bundle loaded, only the analytic oracles");
  }
  ready_.store(true, std::memory_order_release);
  return absl::OkStatus();
}

void PlanningService::ReloadModels(const std::vector<ModelSource>& sources) {
  const ModelRegistry::LoadReport report = registry_.Load(sources, /*retire_missing=*/true);
  if (report.loaded + report.failed + report.retired + report.dropped == 0) return;
  LogLine(LogLevel::kInfo,
          {{"event", "models_reloaded"},
           {"detail", absl::StrCat(report.loaded, " loaded, ", report.failed, " failed, ",
                                   report.retired, " retired, ", report.dropped, " dropped; ",
                                   report.learned_serving, " learned models take sessions")}});
}

bool PlanningService::Admit(const grpc::CallbackServerContext& ctx, Call* call) {
  if (options_.tokens == nullptr) return true;
  absl::StatusOr<Tenant> tenant = options_.tokens->Authenticate(ctx);
  if (!tenant.ok()) {
    call->Done(tenant.status());
    return false;
  }
  // The tenant owns the sessions it creates: the stores answer NOT_FOUND to any other tenant.
  const int cap = tenant->max_sessions > 0 ? tenant->max_sessions : options_.max_sessions_per_tenant;
  call->set_tenant(std::move(tenant->name), cap);
  return true;
}

absl::Status PlanningService::CheckReady() const {
  if (!ready()) return absl::UnavailableError("the server is still loading and warming its models");
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<agent::Agent>> PlanningService::MakeAgent(
    const ModelEntry& entry, const v1::PlannerSettings& settings,
    const v1::FilterSettings& filter, const domain::TaskOverrides& task, uint64_t seed) const {
  VTS_ASSIGN_OR_RETURN(agent::AgentOptions options,
                       wire::ApplySettings(settings, filter, BaseOptions(entry)));
  VTS_RETURN_IF_ERROR(CheckSearchThreads(options.planner));
  return MakeSessionAgent(entry, task, options, seed);
}

agent::AgentOptions PlanningService::BaseOptions(const ModelEntry& entry) const {
  agent::AgentOptions options = entry.defaults;
  options.planner.threads = options_.search_threads;
  return options;
}

absl::Status PlanningService::CheckSearchThreads(const planner::PlannerOptions& options) const {
  if (options.threads <= options_.search_threads) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(
      "settings.threads: is ", options.threads, "; this server plans with at most ",
      options_.search_threads, " search threads per decision (--search_threads)"));
}

void PlanningService::Submit(
    Call* call,
    std::function<absl::Status(planner::PlannerWorkspace&, std::chrono::microseconds)> work) {
  const bool queued =
      pool_.TrySubmit([this, call, work = std::move(work)](planner::PlannerWorkspace& ws,
                                                           std::chrono::microseconds waited) {
        metrics_.ObserveQueueWait(std::chrono::duration<double>(waited).count());
        metrics_.SetQueueDepth(pool_.queued());
        call->Done(work(ws, waited));
      });
  metrics_.SetQueueDepth(pool_.queued());
  if (!queued) {
    call->Done(absl::ResourceExhaustedError(
        "the planning queue is full; retry with backoff or add workers (--queue_capacity)"));
  }
}

// Checks on the gRPC thread, before anything queues.
bool PlanningService::AdmitSessionCall(const grpc::CallbackServerContext& ctx, Call* call,
                                       const std::string& session_id) {
  if (!Admit(ctx, call)) return false;
  absl::Status st = CheckReady();
  if (st.ok() && session_id.empty()) st = absl::InvalidArgumentError("session_id: is empty");
  if (st.ok()) st = wire::CheckNameLength("session_id", session_id);
  if (!st.ok()) call->Done(st);
  return st.ok();
}

grpc::ServerUnaryReactor* PlanningService::Reset(grpc::CallbackServerContext* ctx,
                                                 const v1::ResetRequest* req,
                                                 v1::ResetResponse* resp) {
  Call* call = new Call("Reset", req->session_id(), metrics_, options_.log_requests);
  if (!Admit(*ctx, call)) return call;
  absl::Status st = CheckReady();
  if (st.ok()) st = wire::CheckNameLength("model", req->model());
  if (st.ok()) st = wire::CheckNameLength("session_id", req->session_id());
  // Resolved here ("<name>/latest" to a version): the session keeps this model object.
  absl::StatusOr<std::shared_ptr<const ModelEntry>> entry = absl::UnknownError("");
  absl::StatusOr<domain::TaskOverrides> task = absl::UnknownError("");
  if (st.ok()) st = (entry = registry_.FindForNewSession(req->model())).status();
  if (st.ok()) call->set_model((*entry)->name);
  if (st.ok()) {
    absl::StatusOr<agent::AgentOptions> options =
        wire::ApplySettings(req->settings(), req->filter(), BaseOptions(**entry));
    st = options.ok() ? CheckSearchThreads(options->planner) : options.status();
  }
  if (st.ok()) st = (task = wire::TaskFromProto(req->task(), "task")).status();
  const bool restart = !req->session_id().empty();
  if (st.ok() && !restart && draining_) {
    st = absl::UnavailableError("the server is draining and accepts no new sessions");
  } else if (st.ok() && !restart) {
    st = store_->CheckRoom(call->tenant(), call->tenant_cap());
  }
  if (!st.ok()) {
    call->Done(st);
    return call;
  }
  Submit(call, [this, call, req, resp, restart, task = *task, entry = *entry](
                   planner::PlannerWorkspace&, std::chrono::microseconds) -> absl::Status {
    VTS_ASSIGN_OR_RETURN(std::unique_ptr<agent::Agent> agent,
                         MakeAgent(*entry, req->settings(), req->filter(), task, req->seed()));
    const std::string& tenant = call->tenant();
    std::optional<SessionLease> lease;
    if (restart) {
      VTS_ASSIGN_OR_RETURN(lease, store_->Acquire(req->session_id(), tenant));
      Session& session = **lease;
      session.model = entry->name;
      session.task = task;
      session.agent = std::move(agent);
      session.last_call.reset();
      VTS_RETURN_IF_ERROR(store_->Commit(*lease));
    } else {
      Session session;
      session.tenant = tenant;
      session.model = entry->name;
      session.task = task;
      session.agent = std::move(agent);
      VTS_ASSIGN_OR_RETURN(lease, store_->Create(std::move(session), call->tenant_cap()));
      call->set_session((*lease)->id);
    }
    const Session& session = **lease;
    const domain::DomainSpec& spec = session.agent->domain().spec();
    resp->set_session_id(session.id);
    resp->set_model(session.model);
    resp->set_domain(spec.name);
    resp->set_num_actions(spec.num_actions);
    resp->set_observation_dim(spec.observation_dim);
    resp->set_state_dim(spec.state_dim);
    resp->set_image_height(spec.image_height);
    resp->set_image_width(spec.image_width);
    resp->set_image_channels(spec.image_channels);
    for (int a = 0; a < spec.num_actions; ++a) {
      const Eigen::VectorXf v = session.agent->domain().ActionVector(a);
      resp->add_action_vectors()->mutable_values()->Assign(v.data(), v.data() + v.size());
    }
    resp->mutable_state_lower()->Assign(spec.state_lower.data(),
                                        spec.state_lower.data() + spec.state_lower.size());
    resp->mutable_state_upper()->Assign(spec.state_upper.data(),
                                        spec.state_upper.data() + spec.state_upper.size());
    if (entry->world != nullptr) resp->set_world_digest(domain::WorldDigest(*entry->world));
    wire::SettingsToProto(session.agent->options().planner, resp->mutable_settings());
    wire::FilterSettingsToProto(session.agent->options().filter, resp->mutable_filter());
    return absl::OkStatus();
  });
  return call;
}

// Observe and ObserveAndPlan: the belief update, the plan when `plan` is given, the safe-retry
// record, and one commit of it all.
template <typename Request>
absl::Status PlanningService::ObserveWork(grpc::CallbackServerContext* ctx, Call* call,
                                          const Request& request,
                                          const v1::PlannerSettings* settings,
                                          planner::PlannerWorkspace& ws,
                                          std::chrono::microseconds waited,
                                          google::protobuf::Message* whole_resp,
                                          const ResponseParts& parts) {
  std::optional<int> executed_action, expected_step;
  if (request.has_executed_action()) executed_action = request.executed_action();
  if (request.has_expected_step()) expected_step = request.expected_step();
  VTS_ASSIGN_OR_RETURN(SessionLease lease, store_->Acquire(request.session_id(), call->tenant()));
  call->set_model(lease->model);
  Session& session = *lease;
  // Nothing changes before the deadline, the settings and the retry record are checked.
  VTS_RETURN_IF_ERROR(CheckStillWanted(ctx->deadline(), call->cancelled()));
  // Decoded here, on the lease: the image must have the session's model's shape.
  VTS_ASSIGN_OR_RETURN(
      const Observation observation,
      wire::ObservationFromProto(request.observation(), session.agent->domain().spec()));
  const uint64_t fingerprint = expected_step.has_value() ? RequestFingerprint(request) : 0;
  if (expected_step.has_value()) {
    VTS_ASSIGN_OR_RETURN(std::optional<std::string> stored,
                         CheckExpectedStep(session, *expected_step, fingerprint));
    if (stored.has_value()) {
      if (!whole_resp->ParseFromString(*stored)) {
        return absl::DataLossError("the stored response of the retried call cannot be read");
      }
      parts.observe()->set_replayed(true);
      return absl::OkStatus();
    }
  }
  VTS_ASSIGN_OR_RETURN(
      const std::optional<int> move,
      ExecutedMove(session.agent->has_observation(), executed_action, request.reobserve()));
  std::optional<PlanSetup> setup;
  if (settings != nullptr) {
    VTS_ASSIGN_OR_RETURN(setup,
                         PreparePlan(session, *settings, ctx->deadline(), call->cancelled()));
    if (setup->override_options) VTS_RETURN_IF_ERROR(CheckSearchThreads(*setup->override_options));
  }
  VTS_RETURN_IF_ERROR(
      ObserveLocked(session, move, observation, metrics_, parts.observe()));
  absl::Status planned = absl::OkStatus();
  if (setup.has_value()) {
    v1::PlanResponse* plan = parts.plan();
    plan->mutable_diagnostics()->set_queue_ms(waited.count() / 1000.0);
    planned = PlanLocked(session, std::move(*setup), ws, metrics_, plan);
  }
  if (expected_step.has_value() && planned.ok()) {
    session.last_call = AppliedCall{*expected_step, fingerprint, whole_resp->SerializeAsString()};
  }
  // The observation stays applied even when the plan failed, as on a single replica.
  VTS_RETURN_IF_ERROR(store_->Commit(lease));
  return planned;
}

template <typename Request>
grpc::ServerUnaryReactor* PlanningService::ObserveCall(const char* rpc,
                                                       grpc::CallbackServerContext* ctx,
                                                       const Request* req,
                                                       google::protobuf::Message* whole_resp,
                                                       const v1::PlannerSettings* settings,
                                                       ResponseParts parts) {
  Call* call = new Call(rpc, req->session_id(), metrics_, options_.log_requests);
  if (!AdmitSessionCall(*ctx, call, req->session_id())) return call;
  Submit(call, [this, ctx, call, req, whole_resp, settings, parts = std::move(parts)](
                   planner::PlannerWorkspace& ws, std::chrono::microseconds waited) {
    return ObserveWork(ctx, call, *req, settings, ws, waited, whole_resp, parts);
  });
  return call;
}

grpc::ServerUnaryReactor* PlanningService::Observe(grpc::CallbackServerContext* ctx,
                                                   const v1::ObserveRequest* req,
                                                   v1::ObserveResponse* resp) {
  return ObserveCall("Observe", ctx, req, resp, nullptr, {[resp] { return resp; }, nullptr});
}

grpc::ServerUnaryReactor* PlanningService::ObserveAndPlan(grpc::CallbackServerContext* ctx,
                                                          const v1::ObserveAndPlanRequest* req,
                                                          v1::ObserveAndPlanResponse* resp) {
  return ObserveCall("ObserveAndPlan", ctx, req, resp, &req->settings(),
                     {[resp] { return resp->mutable_observe(); },
                      [resp] { return resp->mutable_plan(); }});
}

grpc::ServerUnaryReactor* PlanningService::Plan(grpc::CallbackServerContext* ctx,
                                                const v1::PlanRequest* req,
                                                v1::PlanResponse* resp) {
  Call* call = new Call("Plan", req->session_id(), metrics_, options_.log_requests);
  if (!AdmitSessionCall(*ctx, call, req->session_id())) return call;
  Submit(call, [this, ctx, call, req, resp](planner::PlannerWorkspace& ws,
                                            std::chrono::microseconds waited) -> absl::Status {
    VTS_ASSIGN_OR_RETURN(SessionLease lease, store_->Acquire(req->session_id(), call->tenant()));
    call->set_model(lease->model);
    VTS_ASSIGN_OR_RETURN(PlanSetup setup,
                         PreparePlan(*lease, req->settings(), ctx->deadline(), call->cancelled()));
    if (setup.override_options) VTS_RETURN_IF_ERROR(CheckSearchThreads(*setup.override_options));
    resp->mutable_diagnostics()->set_queue_ms(waited.count() / 1000.0);
    VTS_RETURN_IF_ERROR(PlanLocked(*lease, std::move(setup), ws, metrics_, resp));
    // A plan draws from the session's random state; later decisions depend on it.
    return store_->Commit(lease);
  });
  return call;
}

grpc::ServerUnaryReactor* PlanningService::CloseSession(grpc::CallbackServerContext* ctx,
                                                        const v1::CloseSessionRequest* req,
                                                        v1::CloseSessionResponse* resp) {
  Call* call = new Call("CloseSession", req->session_id(), metrics_, options_.log_requests);
  if (!AdmitSessionCall(*ctx, call, req->session_id())) return call;
  // On a worker: closing waits for a call in flight on the session (memory) or for Redis.
  Submit(call, [this, call, req](planner::PlannerWorkspace&, std::chrono::microseconds) {
    return store_->Close(req->session_id(), call->tenant());
  });
  return call;
}

grpc::ServerUnaryReactor* PlanningService::GetBelief(grpc::CallbackServerContext* ctx,
                                                     const v1::GetBeliefRequest* req,
                                                     v1::GetBeliefResponse* resp) {
  Call* call = new Call("GetBelief", req->session_id(), metrics_, options_.log_requests);
  if (!AdmitSessionCall(*ctx, call, req->session_id())) return call;
  Submit(call, [this, call, req, resp](planner::PlannerWorkspace&,
                                      std::chrono::microseconds) -> absl::Status {
    VTS_ASSIGN_OR_RETURN(SessionLease lease, store_->Acquire(req->session_id(), call->tenant()));
    wire::BeliefToProto(lease->agent->belief(), resp);
    return absl::OkStatus();
  });
  return call;
}

grpc::ServerUnaryReactor* PlanningService::ListModels(grpc::CallbackServerContext* ctx,
                                                      const v1::ListModelsRequest* req,
                                                      v1::ListModelsResponse* resp) {
  Call* call = new Call("ListModels", "", metrics_, options_.log_requests);
  if (!Admit(*ctx, call)) return call;
  absl::Status st = CheckReady();
  if (st.ok()) {
    const RegistryListing listing = registry_.List();
    std::map<std::string, const ModelEntry*> by_name;
    const auto add = [resp](const std::string& name, const ModelEntry& entry) {
      const domain::DomainSpec& spec = entry.default_domain->spec();
      v1::ModelInfo* info = resp->add_models();
      info->set_name(name);
      info->set_domain(spec.name);
      info->set_learned(entry.model->specs().learned);
      info->set_num_actions(spec.num_actions);
      info->set_state_dim(spec.state_dim);
      info->set_observation_dim(spec.observation_dim);
      info->set_image_height(spec.image_height);
      info->set_image_width(spec.image_width);
      info->set_image_channels(spec.image_channels);
      info->mutable_state_lower()->Assign(spec.state_lower.data(),
                                          spec.state_lower.data() + spec.state_lower.size());
      info->mutable_state_upper()->Assign(spec.state_upper.data(),
                                          spec.state_upper.data() + spec.state_upper.size());
      for (int a = 0; a < spec.num_actions; ++a) {
        const Eigen::VectorXf v = entry.default_domain->ActionVector(a);
        info->add_action_vectors()->mutable_values()->Assign(v.data(), v.data() + v.size());
      }
      if (entry.world != nullptr) info->set_world_digest(domain::WorldDigest(*entry.world));
      return info;
    };
    for (const RegistryListing::Served& served : listing.served) {
      add(served.entry->name, *served.entry)->set_retired(served.retired);
      by_name[served.entry->name] = served.entry.get();
    }
    for (const auto& [alias, target] : listing.aliases) {
      add(alias, *by_name.at(target))->set_alias_of(target);
    }
    for (const FailedModel& failed : listing.failed) {
      const std::string& name = failed.name;
      v1::ModelInfo* info = resp->add_models();
      info->set_name(name);
      info->set_domain(failed.domain);
      info->set_error(failed.error.ToString());
    }
  }
  call->Done(st);
  return call;
}

grpc::ServerUnaryReactor* PlanningService::GetWorld(grpc::CallbackServerContext* ctx,
                                                    const v1::GetWorldRequest* req,
                                                    v1::GetWorldResponse* resp) {
  Call* call = new Call("GetWorld", "", metrics_, options_.log_requests);
  if (!Admit(*ctx, call)) return call;
  absl::Status st = CheckReady();
  if (st.ok()) st = wire::CheckNameLength("model", req->model());
  absl::StatusOr<std::shared_ptr<const ModelEntry>> entry = absl::UnknownError("");
  if (st.ok()) st = (entry = registry_.FindForNewSession(req->model())).status();
  if (st.ok() && (*entry)->world == nullptr) {
    st = absl::FailedPreconditionError(
        absl::StrCat("model: ", wire::QuoteClientText(req->model()), " plans in the built-in domain '",
                     (*entry)->domain_name, "', which has no world file"));
  }
  if (st.ok()) {
    const domain::WorldSpec& world = *(*entry)->world;
    resp->set_model((*entry)->name);
    resp->set_world_json(world.source);
    if (world.sensor == domain::SensorType::kImage) {
      resp->set_map_name(world.image.map);
      resp->set_map_png(world.image.map_png.data(), world.image.map_png.size());
    }
    resp->set_digest(domain::WorldDigest(world));
  }
  call->Done(st);
  return call;
}

}  // namespace vts::server
