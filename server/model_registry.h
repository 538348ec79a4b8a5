// File: model_registry.h
// The models a server hosts, and how that set changes while it serves. ListModelSources is the one
// place that decides what is served: the analytic oracle of every domain that has one
// ("floor/oracle"), the bundles models/<name>/<version>/ that the RepositoryPolicy selects
// (core/models/model_repository.h), named "<name>/<version>", and for every world among them
// "<world>/analytic", the analytic model on the world file of its newest selected version (a
// replica keeps the world it loaded it with until it restarts: live sessions need the same one).
//
// ModelRegistry::Load loads and warms (one real plan) every source not loaded yet. One that fails
// is kept with its error, so ListModels shows an operator why a bundle on disk takes no sessions,
// and is tried again when its files change (a version caught half-copied). A version that has
// left the repository is retired: it takes no new sessions but still serves the live ones (a
// session in memory holds its model; a stored one is rebuilt from the registry on each call) until
// no call has used it for `retire_after` (the session idle timeout, after which every session on
// it has expired). "<name>/latest" resolves when a session starts to the highest-numbered version
// loaded, and the session keeps that version. Loading runs on the caller's thread outside the
// registry's lock, so lookups never wait for a load.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/agent/agent.h"
#include "core/domain/domain.h"
#include "core/domain/world_spec.h"
#include "core/models/model_loader.h"
#include "core/models/model_repository.h"

namespace vts::server {

struct ModelSource {
  std::string name;    // the name clients pass to Reset, e.g. "floor/oracle"
  std::string domain;  // DomainSpec::name
  std::string path;    // the bundle folder; empty for an oracle
  // Changes when the bundle's files do (names, sizes, modification times).
  std::string fingerprint;
  std::function<absl::StatusOr<models::LoadedModel>()> load;
};

struct ModelEntry {
  std::string name;
  std::string domain_name;
  std::shared_ptr<const models::ObservationModel> model;
  std::shared_ptr<const domain::Domain> default_domain;  // the domain without task overrides
  // The world file the model plans in (a world bundle or "<world>/analytic"); null for the
  // built-in domains, which MakeDomain makes by name.
  std::shared_ptr<const domain::WorldSpec> world;
  // What a session starts from before its settings: the bundle's agent_defaults over the paper's.
  agent::AgentOptions defaults;
};

// The oracles, then the bundles under `models_dir` that `policy` selects, sorted by name; a
// version the policy names that is missing is a source whose load fails with why. A missing
// directory is logged as an error and serves the oracles only.
std::vector<ModelSource> ListModelSources(const std::string& models_dir,
                                          const models::RepositoryPolicy& policy = {});

// Loads the model and its default domain and runs one Reset/Observe/Plan to warm caches.
absl::StatusOr<ModelEntry> LoadAndWarm(const ModelSource& source);

// A source that was found but did not load or warm up.
struct FailedModel {
  std::string name;
  std::string domain;  // empty when the manifest could not be read
  absl::Status error;
};

// What ListModels shows.
struct RegistryListing {
  struct Served {
    std::shared_ptr<const ModelEntry> entry;
    bool retired = false;
  };
  std::vector<Served> served;                  // by name
  std::vector<FailedModel> failed;             // by name
  std::map<std::string, std::string> aliases;  // "<name>/latest" → the version it gives now
};

class ModelRegistry {
 public:
  explicit ModelRegistry(std::chrono::milliseconds retire_after = std::chrono::minutes(10))
      : retire_after_(retire_after) {}

  struct LoadReport {
    int loaded = 0, failed = 0, retired = 0, dropped = 0;
    int learned_serving = 0;  // learned models that take new sessions afterwards
    absl::Status first_error;
  };
  // Loads and warms each source that is not served yet and did not fail with the same
  // fingerprint, logging each outcome. With `retire_missing` (a reload), also retires served
  // versions that are not among `sources` — except while no version of that name among them
  // loaded (a broken replacement does not take its predecessor down) or when the sources hold no
  // bundle at all (an empty or lost mount) — forgets failures no longer listed and drops retired
  // versions unused for retire_after. Calls are serialized.
  LoadReport Load(const std::vector<ModelSource>& sources, bool retire_missing);

  // The entry a new session starts on: `name` or "<name>/latest". INVALID_ARGUMENT listing the
  // available names for one not served (with its load error if it failed), FAILED_PRECONDITION
  // for a version removed from the repository.
  absl::StatusOr<std::shared_ptr<const ModelEntry>> FindForNewSession(const std::string& name) const;
  // The entry a stored session is rebuilt on, retired versions included. FAILED_PRECONDITION for a
  // version this replica removed, UNAVAILABLE for one it never hosted (another replica may).
  absl::StatusOr<std::shared_ptr<const ModelEntry>> FindForSession(const std::string& name);

  RegistryListing List() const;

 private:
  struct Slot {
    std::shared_ptr<const ModelEntry> entry;
    std::string fingerprint;
    bool retired = false;
    bool kept = false;  // gone from the repository but kept (logged once)
    std::chrono::steady_clock::time_point last_used;  // retired: its retirement or last rebuild
  };
  struct Failure {
    FailedModel failed;
    std::string fingerprint;
  };
  // Served, not retired names; callers hold mutex_.
  std::vector<std::string> ActiveNamesLocked() const;

  const std::chrono::milliseconds retire_after_;
  std::mutex load_mutex_;  // one Load at a time
  mutable std::mutex mutex_;
  std::map<std::string, Slot> served_;
  std::map<std::string, Failure> failed_;
  std::set<std::string> removed_;  // retired and then dropped
};

}  // namespace vts::server
