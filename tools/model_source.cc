#include "tools/model_source.h"

#include "absl/strings/str_cat.h"
#include "core/models/oracle_factory.h"

namespace vts::tools {

absl::StatusOr<std::shared_ptr<const models::ObservationModel>> LoadModel(
    const std::string& model, const std::string& domain) {
  if (model == "oracle") {
    auto oracle = models::MakeOracleModel(domain);
    if (!oracle.ok()) return oracle.status();
    return std::shared_ptr<const models::ObservationModel>(std::move(*oracle));
  }
  return absl::UnimplementedError(
      absl::StrCat("model bundles are not supported yet; use --model oracle (got '", model, "')"));
}

}  // namespace vts::tools
