// File: world_spec.h
// WorldSpec: a user's own 2-D navigation world, read from a `vts.world/v1` JSON file
// (docs/worlds.md has every field, its range and the rules). ParseWorldSpec checks every rule and
// refuses a file that breaks one with its JSON path and the rule ("walls[3]: x_max 0.2 is below
// x_min 0.5"), so nothing downstream (the World domain, its analytic model, the trainer) ever
// sees an invalid world. Lengths are metres, x right, y up; a rectangle is
// [x_min, y_min, x_max, y_max].
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace vts::domain {

struct WorldRect {
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;
  // Closed: goals, traps, noise regions and start areas.
  bool Contains(double x, double y) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
  }
  // Open: wall interiors, where a robot may never be.
  bool InteriorContains(double x, double y) const {
    return x > x_min && x < x_max && y > y_min && y < y_max;
  }
  double width() const { return x_max - x_min; }
  double height() const { return y_max - y_min; }
};

struct WorldGoal {
  WorldRect rect;
  double reward = 0;  // > 0
};

struct WorldTrap {
  WorldRect rect;
  double reward = 0;      // <= 0, paid on entry
  bool terminal = false;  // entering ends the episode, not as a success
};

struct NoiseRegion {
  WorldRect rect;
  double noise = 0;  // the sensor's `noise` while the robot is inside (first region wins)
};

enum class SensorType { kRange, kImage };

struct RangeSensorSpec {
  std::vector<double> angles;  // radians, counter-clockwise from +x
  double max_range = 0;
  double noise = 0;  // std. dev. of each reading, metres
};

struct ImageSensorSpec {
  std::string map;  // the file name as the world file gives it (relative to the world file)
  int map_width = 0, map_height = 0;
  std::vector<uint8_t> map_rgb;  // map_height rows of map_width RGB pixels, top row first
  std::vector<uint8_t> map_png;  // the map file's bytes, as read (for bundles and GetWorld)
  double view = 0;               // metres on a side of the egocentric crop
  int pixels = 0;                // side of the observation in pixels
  double noise = 0;              // probability that a pixel is replaced by a uniform colour
  double pixel_sigma = 8;        // std. dev. of the other pixels' Gaussian noise, 0-255 units
};

struct WorldSpec {
  std::string name;
  std::string description;  // extension: free text, shown nowhere the planner reads
  WorldRect bounds;
  std::vector<WorldRect> walls;
  std::vector<WorldRect> start;
  std::vector<WorldGoal> goals;
  std::vector<WorldTrap> traps;
  double step_reward = 0;
  double discount = 0;
  int max_steps = 0;
  std::vector<std::array<double, 2>> actions;  // displacement per action, metres
  double motion_noise = 0;
  SensorType sensor = SensorType::kRange;
  RangeSensorSpec range;
  ImageSensorSpec image;
  std::vector<NoiseRegion> noise_regions;
  std::string source;  // the world file's text, exactly as read
};

// Reads a file the world names (its map picture) by the name the world file gives; NOT_FOUND or
// INVALID_ARGUMENT when it cannot.
using WorldFileReader = std::function<absl::StatusOr<std::string>(const std::string& name)>;

// The limits of a world file, in one place (docs/worlds.md lists them).
struct WorldLimits {
  static constexpr int kMaxFileBytes = 1 << 20;
  static constexpr int kMaxMapBytes = 16 << 20;
  static constexpr int kMaxMapSide = 4096;
  static constexpr double kMaxSide = 1000.0;  // metres, each side of the bounds
  static constexpr int kMaxWalls = 256;
  static constexpr int kMaxStartRects = 64;
  static constexpr int kMaxGoals = 16;
  static constexpr int kMaxTraps = 64;
  static constexpr int kMaxNoiseRegions = 64;
  static constexpr int kMaxActions = 32;
  static constexpr int kMaxBeams = 1024;
  static constexpr int kMinPixels = 8;
  static constexpr int kMaxPixels = 64;
  static constexpr int kMaxSteps = 10000;
  static constexpr double kMaxReward = 1e6;
};

// Parses and checks `text` (a vts.world/v1 file); `read` fetches the map picture of an image
// world. INVALID_ARGUMENT naming the JSON path and the rule for the first rule broken.
absl::StatusOr<WorldSpec> ParseWorldSpec(const std::string& text, const WorldFileReader& read);

// ParseWorldSpec of the file at `path`, its map read relative to the file's folder.
absl::StatusOr<WorldSpec> LoadWorldFile(const std::string& path);

// A reader that serves files from a folder: names must be plain relative paths inside it (no
// "..", no absolute paths), at most `max_bytes` long.
WorldFileReader FolderReader(const std::string& folder, int max_bytes);

// 16 hex digits of FNV-1a 64 over the world file's text, then the map picture's bytes: what a
// bundle records and GetWorld sends, so a client knows it simulates the server's world (an
// accident guard, not a cryptographic hash).
std::string WorldDigest(const WorldSpec& world);

// The world names the built-in domains take; a world may not use them.
bool IsReservedWorldName(const std::string& name);

}  // namespace vts::domain
