#include "core/models/oracle_factory.h"

#include "absl/strings/str_cat.h"
#include "core/models/floor_oracle_model.h"

namespace vts::models {

absl::StatusOr<std::unique_ptr<ObservationModel>> MakeOracleModel(absl::string_view domain) {
  if (domain == "floor") return std::make_unique<FloorOracleModel>();
  return absl::InvalidArgumentError(absl::StrCat("no oracle model for domain '", domain, "'"));
}

}  // namespace vts::models
