// File: world_bundle.h
// A world bundle carries the world it was trained on: the world file (as "world.json") and its
// map picture (under the name the world file gives), with a digest over both in the manifest, so
// that a bundle always plans in the very world its models learned and a client can fetch it
// (GetWorld). Any bundle may carry one; the learned world models and "<world>/analytic" need it.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "absl/status/statusor.h"
#include "core/domain/world_spec.h"

namespace vts::models {

inline constexpr char kWorldKey[] = "world";                // the world file's name in the bundle
inline constexpr char kWorldDigestKey[] = "world_digest";  // domain::WorldDigest of its files
inline constexpr char kWorldFile[] = "world.json";

// Copies the world's file and map picture into `dir` and records both in `manifest` (the
// "domain" key becomes the world's name).
absl::Status WriteBundleWorld(const domain::WorldSpec& world, const std::string& dir,
                              nlohmann::json& manifest);

// The world the bundle in `dir` carries, or nullptr (OK) for a bundle without a "world" key.
// INVALID_ARGUMENT when the files are missing or break a rule of the format, when their digest is
// not the manifest's, or when the manifest's domain is not the world's name.
absl::StatusOr<std::shared_ptr<const domain::WorldSpec>> ReadBundleWorld(
    const std::string& dir, const nlohmann::json& manifest);

}  // namespace vts::models
