// File: model_loader.h
// One entry point for everything that needs an ObservationModel by name (vts-eval's --model, the
// server's sessions): "oracle" gives the domain's analytic model, anything else is a bundle folder
// (models/<name>/<version>) read and validated by ReadBundle and built by its architecture type.
// The result is shared and immutable, so many sessions can use one loaded bundle.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "absl/status/statusor.h"
#include "core/domain/world_spec.h"
#include "core/models/bundle.h"
#include "core/models/observation_model.h"

namespace vts::models {

// A model and the per-model configuration its bundle carries: the manifest's "agent_defaults"
// (planner and filter values the model was tuned with, read by agent::TunedAgentOptions; null
// for an oracle or a bundle without one).
struct LoadedModel {
  std::shared_ptr<const ObservationModel> model;
  nlohmann::json agent_defaults;
  // The world the bundle carries (world_bundle.h); null for the built-in domains' models.
  std::shared_ptr<const domain::WorldSpec> world;
};

// `path_or_oracle`: "oracle" or a bundle folder. `domain`: the DomainSpec::name the caller will use
// the model with; a bundle for another domain is INVALID_ARGUMENT. Other errors as ReadBundle.
absl::StatusOr<LoadedModel> LoadModel(const std::string& path_or_oracle,
                                      const std::string& domain = "floor");

// The analytic model (world_analytic_model.h) of the world that the bundle in `bundle_path`
// carries, named `name` ("<world>/analytic"), read from its manifest and world files only (the
// weights may be broken); INVALID_ARGUMENT for a bundle without a world.
absl::StatusOr<LoadedModel> LoadAnalyticWorldModel(const std::string& bundle_path,
                                                   const std::string& name);

// The manifest's domain of the bundle in `path` (a world bundle's is its world's name).
absl::StatusOr<std::string> BundleDomain(const std::string& path);

// LoadModel's model alone, for callers that run no agent (inference tests, training checks).
absl::StatusOr<std::shared_ptr<const ObservationModel>> LoadObservationModel(
    const std::string& path_or_oracle, const std::string& domain = "floor");

// The bundles under `models_dir` (models/<name>/<version>/manifest.json), for list-models.
inline absl::StatusOr<std::vector<BundleInfo>> ListModels(const std::string& models_dir) {
  return ListBundles(models_dir);
}

}  // namespace vts::models
