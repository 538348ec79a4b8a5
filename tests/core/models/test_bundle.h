// File: test_bundle.h
// MakeTestFloorBundle: a small Floor bundle (hidden width 8) with deterministic pseudo-random
// weights, built without torch, for the bundle and loader tests.
#pragma once

#include <cmath>
#include <string>

#include "core/models/bundle.h"
#include "core/models/mlp_floor_model.h"

namespace vts::models::testing {

inline nlohmann::json TestManifest(const FloorArchitecture& arch) {
  nlohmann::json m;
  m["format_version"] = 1;
  m["domain"] = "floor";
  m["name"] = "floor/test";
  m["architecture"] = arch.ToJson();
  m["normalization"] = FloorNormalization().ToJson();
  return m;
}

// Deterministic pseudo-random tensors of the given shapes, scaled by 1/√fan-in.
inline TensorMap PseudoRandomTensors(const TensorShapes& shapes) {
  TensorMap tensors;
  int counter = 0;
  for (const auto& [name, shape] : shapes) {
    Tensor t;
    t.shape = shape;
    int64_t n = 1;
    for (int64_t d : shape) n *= d;
    const float scale = 1.0f / std::sqrt(static_cast<float>(shape.back()));
    for (int64_t i = 0; i < n; ++i) t.data.push_back(scale * std::sin(0.731f * (counter++)));
    tensors[name] = std::move(t);
  }
  return tensors;
}

inline TensorMap TestTensors(const FloorArchitecture& arch) {
  TensorMap tensors = PseudoRandomTensors(arch.InferenceTensors());
  tensors["g_log_sigma"].data = {-3.0f, -3.0f, -3.0f, -3.0f};
  return tensors;
}

inline FloorArchitecture TestArchitecture() { return FloorArchitecture::WithHiddenWidth(8); }

}  // namespace vts::models::testing
