// File: model_registry.cc
// Warm-up runs the whole decision path once (filter, encoder, planner) so that the first client
// request does not pay for lazy initialisation; a model that fails it is not served.
#include "server/model_registry.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/agent/tuned_options.h"
#include "core/domain/domain_factory.h"
#include "core/models/timed_observation_model.h"
#include "core/util/status_macros.h"
#include "server/log.h"
#include "wire/client_text.h"

namespace vts::server {
namespace {

namespace fs = std::filesystem;

// The files of a bundle folder with their sizes and modification times.
std::string Fingerprint(const std::string& dir) {
  std::vector<std::string> parts;
  std::error_code ec;
  for (const auto& file : fs::directory_iterator(dir, ec)) {
    std::error_code size_ec, time_ec;
    const auto size = file.file_size(size_ec);
    const auto time = file.last_write_time(time_ec);
    parts.push_back(absl::StrCat(file.path().filename().string(), ":", size_ec ? 0 : size, ":",
                                 time_ec ? 0 : time.time_since_epoch().count()));
  }
  std::sort(parts.begin(), parts.end());
  return absl::StrJoin(parts, ";");
}

bool Learned(const ModelEntry& entry) { return entry.model->specs().learned; }

}  // namespace

std::vector<ModelSource> ListModelSources(const std::string& models_dir,
                                          const models::RepositoryPolicy& policy) {
  std::vector<ModelSource> sources;
  for (const std::string domain : {"floor"}) {  // domains with an analytic oracle
    sources.push_back({domain + "/oracle", domain, "", "oracle",
                       [domain]() { return models::LoadModel("oracle", domain); }});
  }
  const size_t oracles = sources.size();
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
  const models::Selection selection = models::SelectBundles(*bundles, policy);
  for (const models::BundleInfo& info : selection.serve) {
    sources.push_back({info.name, info.domain, info.path, Fingerprint(info.path),
                       [info]() { return models::LoadModel(info.path, info.domain); }});
  }
  // Each world's analytic model, on the world file of its newest version.
  std::map<std::string, const models::BundleInfo*> newest;
  for (const models::BundleInfo& info : selection.serve) {
    const auto split = models::SplitModelName(info.name);
    if (!split || domain::IsReservedWorldName(info.domain) || info.domain.empty()) continue;
    const auto n = models::VersionNumber(split->second);
    const auto it = newest.find(split->first);
    if (n && (it == newest.end() ||
              *n > *models::VersionNumber(models::SplitModelName(it->second->name)->second))) {
      newest[split->first] = &info;
    }
  }
  for (const auto& [world, info] : newest) {
    const std::string name = absl::StrCat(world, "/", models::kAnalyticVersion);
    sources.push_back({name, info->domain, info->path, Fingerprint(info->path),
                       [name, path = info->path]() {
                         return models::LoadAnalyticWorldModel(path, name);
                       }});
  }
  for (const auto& [name, error] : selection.errors) {
    sources.push_back({name, "", "", error.ToString(),
                       [error = error]() -> absl::StatusOr<models::LoadedModel> { return error; }});
  }
  std::sort(sources.begin() + oracles, sources.end(),
            [](const ModelSource& a, const ModelSource& b) { return a.name < b.name; });
  return sources;
}

namespace {

absl::StatusOr<ModelEntry> LoadAndWarmUnguarded(const ModelSource& source) {
  ModelEntry entry;
  entry.name = source.name;
  entry.domain_name = source.domain;
  VTS_ASSIGN_OR_RETURN(models::LoadedModel loaded, source.load());
  entry.model = std::make_shared<models::TimedObservationModel>(std::move(loaded.model));
  VTS_ASSIGN_OR_RETURN(entry.defaults, agent::TunedAgentOptions(loaded.agent_defaults, source.name));
  entry.world = loaded.world;
  VTS_ASSIGN_OR_RETURN(std::unique_ptr<domain::Domain> d,
                       domain::MakeDomain(source.domain, {}, entry.world));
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

}  // namespace

// The bundle-reading boundary. Every reader of a manifest (ReadBundle, the models' FromBundle,
// TunedAgentOptions) goes through core/models/manifest_fields.h and throws nothing; this catch is
// the last line of defence against a check someone forgets: such a bundle fails its load like any
// other (logged, listed with its error) instead of its exception ending the server, from the
// reload thread or at start-up.
absl::StatusOr<ModelEntry> LoadAndWarm(const ModelSource& source) {
  try {
    return LoadAndWarmUnguarded(source);
  } catch (const nlohmann::json::exception& e) {
    return absl::InternalError(
        absl::StrCat("reading the bundle threw (a manifest check is missing): ", e.what()));
  }
}

ModelRegistry::LoadReport ModelRegistry::Load(const std::vector<ModelSource>& sources,
                                              bool retire_missing) {
  std::lock_guard<std::mutex> serial(load_mutex_);
  LoadReport report;
  for (const ModelSource& source : sources) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto served = served_.find(source.name);
      if (served != served_.end() && !served->second.retired) continue;
      auto failed = failed_.find(source.name);
      if (failed != failed_.end() && failed->second.fingerprint == source.fingerprint) continue;
    }
    absl::StatusOr<ModelEntry> entry = LoadAndWarm(source);  // unlocked: lookups go on
    std::lock_guard<std::mutex> lock(mutex_);
    if (!entry.ok()) {
      absl::Status error(entry.status().code(),
                         absl::StrCat("model '", source.name, "': ", entry.status().message()));
      LogLine(LogLevel::kError,
              {{"event", "model_failed"}, {"model", source.name}, {"detail", error.ToString()}});
      if (report.first_error.ok()) report.first_error = error;
      ++report.failed;
      failed_[source.name] = {{source.name, source.domain, std::move(error)}, source.fingerprint};
      continue;
    }
    LogLine(LogLevel::kInfo, {{"event", "model_loaded"}, {"model", source.name},
                              {"domain", source.domain}});
    ++report.loaded;
    failed_.erase(source.name);
    removed_.erase(source.name);
    served_[source.name] = {std::make_shared<const ModelEntry>(std::move(*entry)),
                            source.fingerprint, false, false, {}};
  }

  std::lock_guard<std::mutex> lock(mutex_);
  const bool lists_bundles = std::any_of(sources.begin(), sources.end(),
                                         [](const ModelSource& s) { return !s.path.empty(); });
  if (retire_missing && !lists_bundles) {
    LogLine(LogLevel::kError,
            {{"event", "models"},
             {"detail", "the repository lists no bundle (an empty or lost mount?): the loaded "
                        "versions stay served"}});
  } else if (retire_missing) {
    std::set<std::string> listed;
    for (const ModelSource& s : sources) listed.insert(s.name);
    // Model names with a listed version that is served: their unlisted versions may retire.
    std::set<std::string> replaced;
    for (const std::string& name : listed) {
      auto it = served_.find(name);
      auto split = models::SplitModelName(name);
      if (it != served_.end() && !it->second.retired && split) replaced.insert(split->first);
    }
    const auto now = std::chrono::steady_clock::now();
    // Versions retired by an earlier look first, so that one retired now gets its full time.
    for (auto it = served_.begin(); it != served_.end();) {
      if (it->second.retired && now - it->second.last_used >= retire_after_) {
        LogLine(LogLevel::kInfo, {{"event", "model_dropped"}, {"model", it->first},
                                  {"detail", "retired and unused for the idle timeout"}});
        removed_.insert(it->first);
        ++report.dropped;
        it = served_.erase(it);
      } else {
        ++it;
      }
    }
    for (auto& [name, slot] : served_) {
      if (slot.retired || listed.count(name) > 0) continue;
      auto split = models::SplitModelName(name);
      const bool name_listed = std::any_of(listed.begin(), listed.end(), [&](const std::string& l) {
        auto s = models::SplitModelName(l);
        return s && split && s->first == split->first;
      });
      if (name_listed && split && replaced.count(split->first) == 0) {
        if (!slot.kept) {
          LogLine(LogLevel::kError,
                  {{"event", "model_kept"}, {"model", name},
                   {"detail", "left the repository, but no listed version of its name loaded: "
                              "still served"}});
        }
        slot.kept = true;
        continue;
      }
      slot.retired = true;
      slot.last_used = now;
      ++report.retired;
      LogLine(LogLevel::kInfo,
              {{"event", "model_retired"}, {"model", name},
               {"detail", "left the repository: no new sessions, live ones go on"}});
    }
    for (auto it = failed_.begin(); it != failed_.end();) {
      it = listed.count(it->first) > 0 ? std::next(it) : failed_.erase(it);
    }
  }
  for (const auto& [name, slot] : served_) {
    report.learned_serving += !slot.retired && Learned(*slot.entry);
  }
  return report;
}

std::vector<std::string> ModelRegistry::ActiveNamesLocked() const {
  std::vector<std::string> names;
  for (const auto& [name, slot] : served_) {
    if (!slot.retired) names.push_back(name);
  }
  return names;
}

absl::StatusOr<std::shared_ptr<const ModelEntry>> ModelRegistry::FindForNewSession(
    const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::vector<std::string> active = ActiveNamesLocked();
  std::string resolved = name;
  const auto split = models::SplitModelName(name);
  if (split.has_value() && split->second == models::kLatestVersion) {
    if (auto latest = models::LatestVersionOf(active, split->first); latest.has_value()) {
      resolved = *latest;
    }
  }
  if (auto it = served_.find(resolved); it != served_.end()) {
    if (!it->second.retired) return it->second.entry;
  }
  if (served_.count(resolved) > 0 || removed_.count(resolved) > 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("model: ", wire::QuoteClientText(name),
                     " was removed from the model repository; it takes no new sessions"));
  }
  std::string why = " is not loaded";
  if (auto it = failed_.find(resolved); it != failed_.end()) {
    why = absl::StrCat(" failed to load (", it->second.failed.error.message(), ")");
  }
  std::vector<std::string> available = active;
  for (const std::string& n : active) {
    auto s = models::SplitModelName(n);
    if (s && models::VersionNumber(s->second)) {
      available.push_back(absl::StrCat(s->first, "/", models::kLatestVersion));
    }
  }
  std::sort(available.begin(), available.end());
  available.erase(std::unique(available.begin(), available.end()), available.end());
  return absl::InvalidArgumentError(absl::StrCat("model: ", wire::QuoteClientText(name), why,
                                                 "; available: ", absl::StrJoin(available, ", ")));
}

absl::StatusOr<std::shared_ptr<const ModelEntry>> ModelRegistry::FindForSession(
    const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = served_.find(name); it != served_.end()) {
    if (it->second.retired) it->second.last_used = std::chrono::steady_clock::now();
    return it->second.entry;
  }
  if (removed_.count(name) > 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("the session's model '", name,
                     "' was removed from this replica's model repository"));
  }
  // A stored session of a model this replica does not host: another replica may.
  return absl::UnavailableError(absl::StrCat("this replica does not host model '", name, "'"));
}

RegistryListing ModelRegistry::List() const {
  std::lock_guard<std::mutex> lock(mutex_);
  RegistryListing listing;
  for (const auto& [name, slot] : served_) listing.served.push_back({slot.entry, slot.retired});
  for (const auto& [name, failure] : failed_) listing.failed.push_back(failure.failed);
  const std::vector<std::string> active = ActiveNamesLocked();
  for (const std::string& name : active) {
    auto split = models::SplitModelName(name);
    if (!split) continue;
    if (auto latest = models::LatestVersionOf(active, split->first); latest.has_value()) {
      listing.aliases[absl::StrCat(split->first, "/", models::kLatestVersion)] = *latest;
    }
  }
  return listing;
}

}  // namespace vts::server
