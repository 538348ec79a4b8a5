// File: oracle_factory.h
// MakeOracleModel: the analytic observation model of a domain, by domain name.
#pragma once

#include <memory>
#include "absl/strings/string_view.h"

#include "absl/status/statusor.h"
#include "core/models/observation_model.h"

namespace vts::models {

absl::StatusOr<std::unique_ptr<ObservationModel>> MakeOracleModel(absl::string_view domain);

}  // namespace vts::models
