// world_golden: the C++ World domain's answers written down, so that the Python package's
// vts_client.World (client/python/vts_client/world.py) can be checked against them exactly
// (client/python/tests/test_world_golden.py; ctest client_python_world_golden). Three commands:
//
//   world_golden test-worlds DIR      writes tests/testing/test_worlds.h's worlds as files:
//                                     DIR/two_rooms.json, DIR/painted.json and DIR/map.png
//   world_golden cases WORLD OUT      JSON lines for the world file WORLD (below)
//   world_golden parse IN FOLDER      for each JSON line {"text": "..."} of IN, ParseWorldSpec's
//                                     verdict on that text (its map read from FOLDER), one line
//                                     {"error": "..."} or {"error": null} each, on stdout
//   world_golden decode PNG...        what cv::imdecode(IMREAD_UNCHANGED), as ParseWorldSpec
//                                     calls it, makes of each file: one line {"width", "height",
//                                     "channels", "bits", "rgb": base64 for 8-bit 3-channel
//                                     pictures} (or {"error": "does not decode"}) each, on stdout
//
// `cases` writes a header {"k": "world", ...: the parsed actions, beam angles, the decoded map,
// the bundle digest}
// and then, with every noise draw in the line:
//   {"k": "move", "s": from, "a": action, "n": [noise_x, noise_y] (metres), "e": the stored end
//    state, "r": reward, "g": goal, "end": ended, "te": trap entries, "b": blocked, "nudged": the
//    stored end is not the plain float of the double end point}  — World::Apply. Some moves
//    come from World::Step with a seeded Rng ("seed"); their noise is the Rng's first two normals
//    scaled by motion_noise, replayed here on a twin Rng and checked against Step.
//   {"k": "sense", "s": state, "clean": the noise-free reading, "z": the standard normals,
//    "o": the observation} for range sensors; for images "replace" (a 0/1 string, one per
//    pixel), "colours" (base64 of pixels*pixels*3 bytes, the uniform colours of replaced pixels,
//    0 elsewhere), "z" (pixels*pixels*3 standard normals, 0 for replaced pixels) and "clean"/"o"
//    as base64 bytes. The draws are replayed on a twin of the Rng World::Sense used, in its order.
// States: every free point of a grid built from the world's own edges (bounds, walls, goals,
// traps, start areas and noise regions, each ± 0, 1e-7, half a step and a step), every action
// from each without noise; then random free states with random long moves, seeded Steps, and
// sensor readings on a subset of the grid and at random states.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "absl/strings/escaping.h"
#include "core/domain/world.h"
#include "core/domain/world_geometry.h"
#include "core/domain/world_spec.h"
#include "core/util/digest.h"
#include "core/util/rng.h"
#include "tests/testing/test_worlds.h"

namespace {

using Json = nlohmann::json;
using vts::Rng;
using vts::domain::World;
using vts::domain::WorldRect;
using vts::domain::WorldSpec;

[[noreturn]] void Die(const std::string& message) {
  std::cerr << "world_golden: " << message << "\n";
  std::exit(1);
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  if (!out) Die("cannot write " + path);
}

std::string Base64(const uint8_t* data, size_t size) {
  return absl::Base64Escape(std::string(reinterpret_cast<const char*>(data), size));
}

Json State(const Eigen::Vector2f& s) { return Json::array({s[0], s[1]}); }

// The digest a world bundle records and GetWorld sends (WorldDigest: FNV-1a 64 over the file's
// text, then the map's bytes, as 16 hex digits), from core/util/digest.h's Fnv1a64.
std::string Digest(const WorldSpec& w) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx",
                static_cast<unsigned long long>(vts::Fnv1a64(
                    w.source + std::string(w.image.map_png.begin(), w.image.map_png.end()))));
  return hex;
}

// The world's edge coordinates along one axis, each with small and step-sized offsets.
std::vector<double> EdgeCoordinates(const WorldSpec& w, bool x_axis, double step) {
  std::set<double> base;
  const auto add = [&](const WorldRect& r) {
    base.insert(x_axis ? r.x_min : r.y_min);
    base.insert(x_axis ? r.x_max : r.y_max);
  };
  add(w.bounds);
  for (const WorldRect& r : w.walls) add(r);
  for (const WorldRect& r : w.start) add(r);
  for (const auto& g : w.goals) add(g.rect);
  for (const auto& t : w.traps) add(t.rect);
  for (const auto& n : w.noise_regions) add(n.rect);
  std::set<double> out;
  for (const double v : base) {
    for (const double d : {0.0, 1e-7, 0.5 * step, step}) {
      out.insert(v + d);
      out.insert(v - d);
    }
  }
  return {out.begin(), out.end()};
}

Json MoveCase(const World& world, const Eigen::Vector2f& from, int action, double nx, double ny) {
  const WorldSpec& w = world.world();
  const World::Move m = world.Apply(from, action, nx, ny);
  const double dx = w.actions[action][0] + nx, dy = w.actions[action][1] + ny;
  const double t = vts::domain::TravelFraction(w, from[0], from[1], dx, dy);
  const Eigen::Vector2f plain(static_cast<float>(from[0] + t * dx),
                              static_cast<float>(from[1] + t * dy));
  return {{"k", "move"},   {"s", State(from)},     {"a", action},
          {"n", {nx, ny}}, {"e", State(m.state)},  {"r", m.reward},
          {"g", m.goal},   {"end", m.ended},       {"te", m.trap_entries},
          {"b", m.blocked}, {"nudged", plain != m.state}};
}

Json SenseCase(const World& world, const Eigen::Vector2f& s, uint64_t seed) {
  const WorldSpec& w = world.world();
  const vts::domain::WorldSensor& sensor = world.sensor();
  Rng rng(seed), twin(seed);
  Eigen::RowVectorXf row(2);
  row << s[0], s[1];
  const vts::Observation o = world.Sense(row, rng);
  std::vector<float> clean(sensor.feature_dim());
  sensor.Clean(s[0], s[1], clean.data());
  Json c = {{"k", "sense"}, {"s", State(s)}, {"seed", seed}};
  if (w.sensor == vts::domain::SensorType::kRange) {
    std::vector<double> z(clean.size());
    for (double& v : z) v = twin.Normal();
    c["clean"] = clean;
    c["z"] = z;
    c["o"] = o.values;
    return c;
  }
  const int n = sensor.feature_dim();
  std::string replace;
  std::vector<uint8_t> colours(n, 0), clean_bytes(n);
  std::vector<double> z(n, 0.0);
  const double rho = sensor.NoiseAt(s[0], s[1]);
  for (int p = 0; p < n; p += 3) {
    const bool replaced = twin.Bernoulli(rho);
    replace.push_back(replaced ? '1' : '0');
    for (int ch = 0; ch < 3; ++ch) {
      if (replaced) {
        colours[p + ch] = static_cast<uint8_t>(twin.UniformInt(256));
      } else {
        z[p + ch] = twin.Normal();
      }
    }
  }
  for (int k = 0; k < n; ++k) clean_bytes[k] = static_cast<uint8_t>(clean[k]);
  c["clean"] = Base64(clean_bytes.data(), clean_bytes.size());
  c["replace"] = replace;
  c["colours"] = Base64(colours.data(), colours.size());
  c["z"] = z;
  c["o"] = Base64(o.pixels.data(), o.pixels.size());
  return c;
}

int Cases(const std::string& world_path, const std::string& out_path) {
  absl::StatusOr<WorldSpec> spec = vts::domain::LoadWorldFile(world_path);
  if (!spec.ok()) Die(std::string(spec.status().message()));
  auto created = World::Create(std::make_shared<const WorldSpec>(*std::move(spec)));
  if (!created.ok()) Die(std::string(created.status().message()));
  const World& world = **created;
  const WorldSpec& w = world.world();
  std::ofstream out(out_path);
  const auto emit = [&](const Json& j) { out << j.dump() << "\n"; };

  Json header = {{"k", "world"}, {"name", w.name}, {"actions", w.actions},
                 {"max_steps", w.max_steps}, {"motion_noise", w.motion_noise},
                 {"digest", Digest(w)}};
  if (w.sensor == vts::domain::SensorType::kRange) {
    header["angles"] = w.range.angles;
  } else {
    header["map_width"] = w.image.map_width;
    header["map_height"] = w.image.map_height;
    header["map_rgb"] = Base64(w.image.map_rgb.data(), w.image.map_rgb.size());
  }
  emit(header);

  const double step = world.step_length();
  const std::vector<double> xs = EdgeCoordinates(w, true, step);
  const std::vector<double> ys = EdgeCoordinates(w, false, step);
  std::vector<Eigen::Vector2f> grid;
  for (const double x : xs) {
    for (const double y : ys) {
      const Eigen::Vector2f s(static_cast<float>(x), static_cast<float>(y));
      if (vts::domain::IsFreePoint(w, s[0], s[1])) grid.push_back(s);
    }
  }
  // At most ~3000 grid states (every k-th), every action from each.
  const size_t stride = std::max<size_t>(1, grid.size() / 3000 + (grid.size() % 3000 != 0));
  int moves = 0;
  for (size_t i = 0; i < grid.size(); i += stride) {
    for (int a = 0; a < world.spec().num_actions; ++a) {
      emit(MoveCase(world, grid[i], a, 0.0, 0.0));
      ++moves;
    }
  }

  Rng rng(20240611);
  const auto random_free_state = [&]() {
    while (true) {
      const Eigen::Vector2f s(static_cast<float>(rng.Uniform(w.bounds.x_min, w.bounds.x_max)),
                              static_cast<float>(rng.Uniform(w.bounds.y_min, w.bounds.y_max)));
      if (vts::domain::IsFreePoint(w, s[0], s[1])) return s;
    }
  };
  // Long moves with arbitrary noise: across walls, seams and corners.
  const double reach = 0.5 * std::hypot(w.bounds.width(), w.bounds.height());
  for (int i = 0; i < 1500; ++i) {
    const Eigen::Vector2f s = random_free_state();
    const int a = rng.UniformInt(world.spec().num_actions);
    const double scale = i % 3 == 0 ? reach : i % 3 == 1 ? step : 1e-3;
    emit(MoveCase(world, s, a, rng.Uniform(-scale, scale), rng.Uniform(-scale, scale)));
  }
  // Steps with the domain's own noise draws (dx, then dy).
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2f s = i % 2 == 0 ? random_free_state() : grid[rng.UniformInt(
                                                                  static_cast<int>(grid.size()))];
    const int a = rng.UniformInt(world.spec().num_actions);
    const uint64_t seed = 1000 + i;
    Rng step_rng(seed), twin(seed);
    Eigen::RowVectorXf row(2);
    row << s[0], s[1];
    const vts::domain::EnvStep env = world.Step(row, a, step_rng);
    const double sigma = w.motion_noise;
    const double nx = sigma > 0 ? twin.Normal(0.0, sigma) : 0.0;
    const double ny = sigma > 0 ? twin.Normal(0.0, sigma) : 0.0;
    Json c = MoveCase(world, s, a, nx, ny);
    if (c["e"] != State(Eigen::Vector2f(row[0], row[1])) || c["r"] != env.reward ||
        c["g"] != env.reached_goal || c["end"] != env.ended || c["te"] != env.trap_entries ||
        c["b"] != env.blocked) {
      Die("World::Step differs from World::Apply with its replayed noise: " + c.dump());
    }
    c["seed"] = seed;
    emit(c);
  }
  // Sensor readings: on the grid (near every edge, so image crops overhang the map) and at random.
  const bool image = w.sensor == vts::domain::SensorType::kImage;
  const size_t sense_stride = std::max<size_t>(1, grid.size() / (image ? 400 : 1500));
  uint64_t seed = 1;
  for (size_t i = 0; i < grid.size(); i += sense_stride) emit(SenseCase(world, grid[i], seed++));
  for (int i = 0; i < (image ? 100 : 300); ++i) emit(SenseCase(world, random_free_state(), seed++));
  std::cerr << "world_golden: " << world_path << ": " << grid.size() << " grid states, " << moves
            << " grid moves\n";
  return out ? 0 : 1;
}

int Parse(const std::string& in_path, const std::string& folder) {
  std::ifstream in(in_path);
  if (!in) Die("cannot read " + in_path);
  const auto read = vts::domain::FolderReader(folder, vts::domain::WorldLimits::kMaxMapBytes);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const Json request = Json::parse(line);
    absl::StatusOr<WorldSpec> spec =
        vts::domain::ParseWorldSpec(request.at("text").get<std::string>(), read);
    Json reply = {{"error", nullptr}};
    if (!spec.ok()) reply["error"] = std::string(spec.status().message());
    std::cout << reply.dump(-1, ' ', false, Json::error_handler_t::replace) << "\n";
  }
  return 0;
}

int Decode(int count, char** files) {
  for (int i = 0; i < count; ++i) {
    std::ifstream in(files[i], std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) Die(std::string("cannot read ") + files[i]);
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1,
                      const_cast<char*>(bytes.data()));
    const cv::Mat decoded = bytes.empty() ? cv::Mat() : cv::imdecode(raw, cv::IMREAD_UNCHANGED);
    Json reply;
    if (decoded.empty()) {
      reply = {{"error", "does not decode"}};
    } else {
      reply = {{"width", decoded.cols},
               {"height", decoded.rows},
               {"channels", decoded.channels()},
               {"bits", decoded.depth() == CV_8U ? 8 : 16}};
      if (decoded.depth() == CV_8U && decoded.channels() == 3) {
        std::vector<uint8_t> rgb;
        for (int r = 0; r < decoded.rows; ++r) {
          for (int c = 0; c < decoded.cols; ++c) {
            const cv::Vec3b bgr = decoded.at<cv::Vec3b>(r, c);
            rgb.insert(rgb.end(), {bgr[2], bgr[1], bgr[0]});
          }
        }
        reply["rgb"] = Base64(rgb.data(), rgb.size());
      }
    }
    std::cout << reply.dump() << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string command = argc > 1 ? argv[1] : "";
  if (command == "test-worlds" && argc == 3) {
    const std::string dir = argv[2];
    WriteFile(dir + "/two_rooms.json", vts::testing::TwoRoomsJson());
    WriteFile(dir + "/painted.json", vts::testing::ImageWorldJson());
    WriteFile(dir + "/map.png", vts::testing::MapPng());
    return 0;
  }
  if (command == "cases" && argc == 4) return Cases(argv[2], argv[3]);
  if (command == "parse" && argc == 4) return Parse(argv[2], argv[3]);
  if (command == "decode" && argc >= 3) return Decode(argc - 2, argv + 2);
  std::cerr << "usage: world_golden test-worlds DIR | cases WORLD_FILE OUT_FILE | parse "
               "IN_FILE FOLDER | decode PNG_FILE...\n";
  return 2;
}
