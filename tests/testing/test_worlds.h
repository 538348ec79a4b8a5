// File: test_worlds.h
// Small world files for tests: the issue's two-rooms range world (with motion noise, a lit
// strip and a trap) and an image world over a 40x20 map picture made in memory, so that every
// test of the World domain, its analytic model and the service reads the same worlds.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "core/domain/world.h"
#include "core/domain/world_spec.h"

namespace vts::testing {

inline std::string TwoRoomsJson() {
  return R"({
  "format": "vts.world/v1",
  "name": "two_rooms",
  "bounds": [0, 0, 2, 1],
  "walls": [[0.95, 0.0, 1.05, 0.4], [0.95, 0.6, 1.05, 1.0]],
  "start": [[0.1, 0.1, 0.9, 0.9], [1.1, 0.1, 1.9, 0.9]],
  "goals": [{"rect": [0.0, 0.8, 0.1, 1.0], "reward": 100}],
  "traps": [{"rect": [1.9, 0.8, 2.0, 1.0], "reward": -100}],
  "step_reward": -1,
  "discount": 0.95,
  "max_steps": 100,
  "actions": {"directions": 8, "step": 0.05},
  "motion_noise": 0.005,
  "sensor": {"type": "range", "beams": 8, "max_range": 1.0, "noise": 0.02,
             "noise_regions": [{"rect": [0.4, 0.0, 0.6, 1.0], "noise": 0.002}]}
})";
}

// A 40x20 map over [0, 2] x [0, 1]: left half red, right half blue, a green square top left.
inline std::string MapPng() {
  cv::Mat bgr(20, 40, CV_8UC3, cv::Scalar(255, 0, 0));
  bgr(cv::Rect(0, 0, 20, 20)).setTo(cv::Scalar(0, 0, 255));
  bgr(cv::Rect(2, 2, 6, 6)).setTo(cv::Scalar(0, 255, 0));
  std::vector<uint8_t> png;
  cv::imencode(".png", bgr, png);
  return std::string(png.begin(), png.end());
}

inline std::string ImageWorldJson() {
  return R"({
  "format": "vts.world/v1",
  "name": "painted",
  "bounds": [0, 0, 2, 1],
  "walls": [[0.9, 0.3, 1.1, 0.7]],
  "start": [[0.2, 0.2, 1.8, 0.8]],
  "goals": [{"rect": [1.8, 0.0, 2.0, 0.2], "reward": 50}],
  "traps": [{"rect": [0.0, 0.0, 0.1, 0.1], "reward": -10, "terminal": true}],
  "step_reward": -0.5,
  "discount": 0.9,
  "max_steps": 60,
  "actions": [[0.1, 0], [0, 0.1], [-0.1, 0], [0, -0.1]],
  "sensor": {"type": "image", "map": "map.png", "view": 0.4, "pixels": 8, "noise": 0.05,
             "noise_regions": [{"rect": [1.5, 0.0, 2.0, 1.0], "noise": 0.5}]}
})";
}

inline domain::WorldFileReader MapReader() {
  return [](const std::string& name) -> absl::StatusOr<std::string> {
    if (name == "map.png") return MapPng();
    return absl::NotFoundError("no such file: " + name);
  };
}

inline std::shared_ptr<const domain::WorldSpec> ParseOrDie(const std::string& json) {
  absl::StatusOr<domain::WorldSpec> spec = domain::ParseWorldSpec(json, MapReader());
  if (!spec.ok()) {
    fprintf(stderr, "%s\n", std::string(spec.status().message()).c_str());
    abort();
  }
  return std::make_shared<const domain::WorldSpec>(*std::move(spec));
}

inline std::unique_ptr<domain::World> MakeWorld(const std::string& json,
                                                const domain::TaskOverrides& task = {}) {
  absl::StatusOr<std::unique_ptr<domain::World>> w = domain::World::Create(ParseOrDie(json), task);
  if (!w.ok()) {
    fprintf(stderr, "%s\n", std::string(w.status().message()).c_str());
    abort();
  }
  return *std::move(w);
}

struct TwoRoomsWorld {
  static std::unique_ptr<const domain::Domain> Make() { return MakeWorld(TwoRoomsJson()); }
};
struct ImageWorld {
  static std::unique_ptr<const domain::Domain> Make() { return MakeWorld(ImageWorldJson()); }
};

}  // namespace vts::testing
