#include "core/models/model_loader.h"

#include <filesystem>

#include "absl/strings/str_cat.h"
#include "core/models/lightdark_model.h"
#include "core/models/manifest_fields.h"
#include "core/models/mlp_floor_model.h"
#include "core/models/oracle_factory.h"
#include "core/models/world_analytic_model.h"
#include "core/models/world_bundle.h"
#include "core/models/world_mlp_model.h"
#include "core/util/status_macros.h"

namespace vts::models {

absl::StatusOr<LoadedModel> LoadModel(const std::string& path_or_oracle,
                                      const std::string& domain) {
  LoadedModel loaded;
  if (path_or_oracle == "oracle") {
    VTS_ASSIGN_OR_RETURN(loaded.model, MakeOracleModel(domain));
    return loaded;
  }
  VTS_ASSIGN_OR_RETURN(const Bundle bundle, ReadBundle(path_or_oracle, domain));
  VTS_ASSIGN_OR_RETURN(loaded.world, ReadBundleWorld(bundle.path, bundle.manifest));
  if (bundle.manifest.contains(kAgentDefaultsKey)) {
    loaded.agent_defaults = bundle.manifest[kAgentDefaultsKey];
  }
  VTS_ASSIGN_OR_RETURN(const std::string type, ArchitectureType(bundle.manifest));
  if (type == kFloorArchitectureType) {
    VTS_ASSIGN_OR_RETURN(loaded.model, MlpFloorModel::FromBundle(bundle));
  } else if (type == kLightDarkArchitectureType) {
    VTS_ASSIGN_OR_RETURN(loaded.model, LightDarkModel::FromBundle(bundle));
  } else if (type == kWorldArchitectureType) {
    VTS_ASSIGN_OR_RETURN(loaded.model, WorldMlpModel::FromBundle(bundle, loaded.world));
  } else {
    return absl::InvalidArgumentError(absl::StrCat("model bundle ", path_or_oracle,
                                                   " has unknown architecture type '", type, "'"));
  }
  return loaded;
}

absl::StatusOr<std::string> BundleDomain(const std::string& path) {
  VTS_ASSIGN_OR_RETURN(const Bundle bundle, ReadBundle(path));
  const auto domain = bundle.manifest.find("domain");
  if (domain == bundle.manifest.end() || !domain->is_string()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": manifest.json has no domain string"));
  }
  return domain->get<std::string>();
}

absl::StatusOr<LoadedModel> LoadAnalyticWorldModel(const std::string& bundle_path,
                                                   const std::string& name) {
  // The manifest and the world alone: the analytic model needs no weights, so a world keeps its
  // baseline while a broken learned version of it fails on its own.
  VTS_ASSIGN_OR_RETURN(const nlohmann::json manifest,
                       ParseManifest((std::filesystem::path(bundle_path) / kManifestFile).string()));
  LoadedModel loaded;
  VTS_ASSIGN_OR_RETURN(loaded.world, ReadBundleWorld(bundle_path, manifest));
  if (loaded.world == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("model bundle ", bundle_path, " carries no world file"));
  }
  loaded.model = std::make_shared<WorldAnalyticModel>(loaded.world, name);
  return loaded;
}

absl::StatusOr<std::shared_ptr<const ObservationModel>> LoadObservationModel(
    const std::string& path_or_oracle, const std::string& domain) {
  VTS_ASSIGN_OR_RETURN(LoadedModel loaded, LoadModel(path_or_oracle, domain));
  return std::move(loaded.model);
}

}  // namespace vts::models
