// File: model_registry.h
// The models a server hosts. ListModelSources(models_dir) is the one place that decides what is
// served: the analytic oracle of every domain that has one ("floor/oracle") and every bundle
// models/<name>/<version>/manifest.json, named "<name>/<version>" (core/models/model_loader.h).
// Each entry is loaded and warmed (one real plan) before the service reports SERVING; one that fails
// is kept with its error, so ListModels shows an operator why a bundle on disk takes no sessions.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/agent/agent.h"
#include "core/domain/domain.h"
#include "core/models/model_loader.h"

namespace vts::server {

struct ModelSource {
  std::string name;    // the name clients pass to Reset, e.g. "floor/oracle"
  std::string domain;  // DomainSpec::name
  std::function<absl::StatusOr<models::LoadedModel>()> load;
};

struct ModelEntry {
  std::string name;
  std::string domain_name;
  std::shared_ptr<const models::ObservationModel> model;
  std::shared_ptr<const domain::Domain> default_domain;  // the domain without task overrides
  // What a session starts from before its settings: the bundle's agent_defaults over the paper's.
  agent::AgentOptions defaults;
};

// Oracle models, then the bundles under `models_dir` sorted by name (an empty or missing directory
// serves the oracles only).
std::vector<ModelSource> ListModelSources(const std::string& models_dir);

// Loads the model and its default domain and runs one Reset/Observe/Plan to warm caches.
absl::StatusOr<ModelEntry> LoadAndWarm(const ModelSource& source);

// A bundle that was found but did not load or warm up.
struct FailedModel {
  std::string name;
  std::string domain;  // empty when the manifest could not be read
  absl::Status error;
};

class ModelRegistry {
 public:
  void Add(ModelEntry entry) { entries_[entry.name] = std::move(entry); }
  void AddFailed(FailedModel failed) { failed_[failed.name] = std::move(failed); }
  // INVALID_ARGUMENT listing the available names (an unknown field value, not a missing session).
  absl::StatusOr<const ModelEntry*> Find(const std::string& name) const;
  const std::map<std::string, ModelEntry>& entries() const { return entries_; }
  const std::map<std::string, FailedModel>& failed() const { return failed_; }

 private:
  std::map<std::string, ModelEntry> entries_;
  std::map<std::string, FailedModel> failed_;
};

}  // namespace vts::server
