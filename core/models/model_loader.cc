#include "core/models/model_loader.h"

#include "absl/strings/str_cat.h"
#include "core/models/lightdark_model.h"
#include "core/models/mlp_floor_model.h"
#include "core/models/oracle_factory.h"

namespace vts::models {

absl::StatusOr<std::shared_ptr<const ObservationModel>> LoadObservationModel(
    const std::string& path_or_oracle, const std::string& domain) {
  if (path_or_oracle == "oracle") {
    auto oracle = MakeOracleModel(domain);
    if (!oracle.ok()) return oracle.status();
    return std::shared_ptr<const ObservationModel>(std::move(*oracle));
  }
  auto bundle = ReadBundle(path_or_oracle, domain);
  if (!bundle.ok()) return bundle.status();
  const std::string type =
      bundle->manifest.contains("architecture") && bundle->manifest["architecture"].is_object()
          ? bundle->manifest["architecture"].value("type", "")
          : "";
  if (type == kFloorArchitectureType) {
    auto model = MlpFloorModel::FromBundle(*bundle);
    if (!model.ok()) return model.status();
    return std::shared_ptr<const ObservationModel>(std::move(*model));
  }
  if (type == kLightDarkArchitectureType) {
    auto model = LightDarkModel::FromBundle(*bundle);
    if (!model.ok()) return model.status();
    return std::shared_ptr<const ObservationModel>(std::move(*model));
  }
  return absl::InvalidArgumentError(absl::StrCat("model bundle ", path_or_oracle,
                                                 " has unknown architecture type '", type, "'"));
}

}  // namespace vts::models
