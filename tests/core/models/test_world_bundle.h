// File: test_world_bundle.h
// WriteTestWorldBundle: a world_mlp_v1 bundle with deterministic pseudo-random weights for a
// world file (tests/testing/test_worlds.h), written without torch into a folder with its world
// file and map, as vts-train writes one: for the world model's conformance and refusal tests and
// anything else that needs a learned world bundle without training.
#pragma once

#include <string>

#include "core/domain/world_spec.h"
#include "core/models/bundle.h"
#include "core/models/world_bundle.h"
#include "core/models/world_mlp_model.h"
#include "core/util/status_macros.h"
#include "tests/core/models/test_bundle.h"

namespace vts::models::testing {

inline nlohmann::json TestWorldManifest(const domain::WorldSpec& world,
                                        const WorldArchitecture& arch) {
  WorldNormalization norm = WorldNormalization::ForBounds(world);
  const bool image = world.sensor == domain::SensorType::kImage;
  for (float& v : norm.obs_mean) v = image ? 128.0f : 0.5f;
  for (float& v : norm.obs_scale) v = image ? 80.0f : 0.3f;
  nlohmann::json m;
  m["format_version"] = 1;
  m["name"] = world.name + "/test";
  m["architecture"] = arch.ToJson();
  m["normalization"] = norm.ToJson();
  return m;
}

inline TensorMap TestWorldTensors(const WorldArchitecture& arch) {
  TensorMap tensors = PseudoRandomTensors(arch.InferenceTensors());
  for (float& v : tensors["g_log_sigma"].data) v = -2.0f;
  return tensors;
}

// Writes the bundle of `world` (hidden width `width`) into `dir`.
inline absl::Status WriteTestWorldBundle(const std::string& dir, const domain::WorldSpec& world,
                                         int width = 8) {
  const WorldArchitecture arch = WorldArchitecture::ForWorld(world, width);
  nlohmann::json manifest = TestWorldManifest(world, arch);
  VTS_RETURN_IF_ERROR(WriteBundleWorld(world, dir, manifest));
  return WriteBundle(dir, manifest, TestWorldTensors(arch));
}

}  // namespace vts::models::testing
