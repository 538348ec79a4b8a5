// File: model_source.h
// LoadModel: what --model means on every command line: "oracle" for the domain's analytic model,
// otherwise a model bundle directory.
#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "core/models/observation_model.h"

namespace vts::tools {

absl::StatusOr<std::shared_ptr<const models::ObservationModel>> LoadModel(
    const std::string& model, const std::string& domain);

}  // namespace vts::tools
