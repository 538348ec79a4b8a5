// File: model_registry.cc
// Warm-up runs the whole decision path once (filter, encoder, planner) so that the first client
// request does not pay for lazy initialisation; a model that fails it is not served.
#include "server/model_registry.h"


#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/agent/agent.h"
#include "core/agent/tuned_options.h"
#include "core/domain/domain_factory.h"
#include "core/models/model_loader.h"
#include "core/models/timed_observation_model.h"
#include "core/util/status_macros.h"
#include "server/log.h"
#include "wire/client_text.h"

namespace vts::server {

std::vector<ModelSource> ListModelSources(const std::string& models_dir) {
  std::vector<ModelSource> sources;
  for (const std::string domain : {"floor"}) {  // domains with an analytic oracle
    sources.push_back(
        {domain + "/oracle", domain,
         [domain]() { return models::LoadModel("oracle", domain); }});
  }
  if (models_dir.empty()) return sources;
  absl::StatusOr<std::vector<models::BundleInfo>> bundles = models::ListModels(models_dir);
  if (!bundles.ok()) {
    // A missing models directory serves the oracles only (vts-server --require_models refuses
    // to start instead); a broken bundle fails at load.
    LogLine(LogLevel::kError, {{"event", "models"},
                               {"detail", absl::StrCat(bundles.status().message(),
                                                       "; serving oracle models only")}});
    return sources;
  }
  for (const models::BundleInfo& info : *bundles) {
    sources.push_back({info.name, info.domain,
                       [info]() { return models::LoadModel(info.path, info.domain); }});
  }
  return sources;
}

absl::StatusOr<ModelEntry> LoadAndWarm(const ModelSource& source) {
  ModelEntry entry;
  entry.name = source.name;
  entry.domain_name = source.domain;
  VTS_ASSIGN_OR_RETURN(models::LoadedModel loaded, source.load());
  entry.model = std::make_shared<models::TimedObservationModel>(std::move(loaded.model));
  VTS_ASSIGN_OR_RETURN(entry.defaults, agent::TunedAgentOptions(loaded.agent_defaults, source.name));
  VTS_ASSIGN_OR_RETURN(std::unique_ptr<domain::Domain> d, domain::MakeDomain(source.domain));
  entry.default_domain = std::move(d);

  VTS_ASSIGN_OR_RETURN(auto agent,
                       agent::Agent::Create(entry.default_domain, entry.model, entry.defaults));
  agent->Reset(0);
  Rng rng;
  rng.Seed(0);
  StateMatrix start;
  entry.default_domain->SampleInitialStates(rng, 1, start);
  const Observation o = entry.default_domain->Sense(start.row(0), rng);
  VTS_RETURN_IF_ERROR(agent->Observe(std::nullopt, o));
  planner::PlannerWorkspace workspace;
  if (auto plan = agent->Plan(StopCondition(), workspace); !plan.ok()) {
    return absl::InternalError(
        absl::StrCat("warm-up of model '", source.name, "' failed: ", plan.status().message()));
  }
  return entry;
}

absl::StatusOr<const ModelEntry*> ModelRegistry::Find(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::vector<std::string> names;
    for (const auto& [n, e] : entries_) names.push_back(n);
    return absl::InvalidArgumentError(
        absl::StrCat("model: ", wire::QuoteClientText(name),
                     " is not loaded; available: ", absl::StrJoin(names, ", ")));
  }
  return &it->second;
}

}  // namespace vts::server
