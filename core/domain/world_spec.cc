#include "core/domain/world_spec.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/util/digest.h"
#include "core/util/status_macros.h"

namespace vts::domain {
namespace {

using Json = nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

absl::Status Refuse(const std::string& path, const std::string& rule) {
  return absl::InvalidArgumentError(absl::StrCat(path, ": ", rule));
}

// Quotes at most a short prefix of what the file holds.
std::string Quote(const Json& value) {
  std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (text.size() > 40) text = text.substr(0, 40) + "...";
  return text;
}

// Every member of `object` is one of `known`; `path` names the object.
absl::Status OnlyKnownKeys(const Json& object, const std::string& path,
                           const std::set<std::string>& known) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (!known.contains(it.key())) {
      return Refuse(path.empty() ? it.key() : absl::StrCat(path, ".", it.key()),
                    absl::StrCat("unknown field (known: ", absl::StrJoin(known, ", "), ")"));
    }
  }
  return absl::OkStatus();
}

const Json* Find(const Json& object, const std::string& key) {
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : absl::StrCat(path, ".", key);
}

absl::StatusOr<double> Number(const Json& value, const std::string& path) {
  if (!value.is_number()) return Refuse(path, absl::StrCat("expected a number, got ", Quote(value)));
  const double v = value.get<double>();
  if (!std::isfinite(v)) return Refuse(path, "must be finite");
  return v;
}

absl::StatusOr<double> NumberIn(const Json& value, const std::string& path, double lo, double hi,
                                bool lo_open = false, bool hi_open = false) {
  VTS_ASSIGN_OR_RETURN(const double v, Number(value, path));
  if ((lo_open ? v <= lo : v < lo) || (hi_open ? v >= hi : v > hi)) {
    return Refuse(path, absl::StrCat(v, " is outside ", lo_open ? "(" : "[", lo, ", ", hi,
                                     hi_open ? ")" : "]"));
  }
  return v;
}

absl::StatusOr<int> IntegerIn(const Json& value, const std::string& path, int lo, int hi) {
  if (!value.is_number_integer()) {
    return Refuse(path, absl::StrCat("expected an integer, got ", Quote(value)));
  }
  const int64_t v = value.get<int64_t>();
  if (v < lo || v > hi) return Refuse(path, absl::StrCat(v, " is outside [", lo, ", ", hi, "]"));
  return static_cast<int>(v);
}

absl::StatusOr<const Json*> Required(const Json& object, const std::string& path,
                                     const std::string& key) {
  const Json* v = Find(object, key);
  if (v == nullptr) return Refuse(Join(path, key), "required field is missing");
  return v;
}

absl::StatusOr<const Json*> Array(const Json& value, const std::string& path, size_t min_size,
                                  size_t max_size) {
  if (!value.is_array()) return Refuse(path, absl::StrCat("expected an array, got ", Quote(value)));
  if (value.size() < min_size || value.size() > max_size) {
    return Refuse(path, absl::StrCat("has ", value.size(), " entries; expected ", min_size, " to ",
                                     max_size));
  }
  return &value;
}

absl::StatusOr<WorldRect> Rect(const Json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 4) {
    return Refuse(path, absl::StrCat("a rectangle is [x_min, y_min, x_max, y_max], got ",
                                     Quote(value)));
  }
  double c[4];
  const char* names[4] = {"x_min", "y_min", "x_max", "y_max"};
  for (int k = 0; k < 4; ++k) {
    if (!value[k].is_number() || !std::isfinite(value[k].get<double>())) {
      return Refuse(path, absl::StrCat(names[k], " must be a finite number, got ", Quote(value[k])));
    }
    c[k] = value[k].get<double>();
  }
  if (!(c[2] > c[0])) return Refuse(path, absl::StrCat("x_max ", c[2], " is below x_min ", c[0]));
  if (!(c[3] > c[1])) return Refuse(path, absl::StrCat("y_max ", c[3], " is below y_min ", c[1]));
  return WorldRect{c[0], c[1], c[2], c[3]};
}

absl::Status InsideBounds(const WorldRect& r, const WorldRect& bounds, const std::string& path) {
  if (r.x_min < bounds.x_min || r.y_min < bounds.y_min || r.x_max > bounds.x_max ||
      r.y_max > bounds.y_max) {
    return Refuse(path, absl::StrCat("[", r.x_min, ", ", r.y_min, ", ", r.x_max, ", ", r.y_max,
                                     "] does not lie inside the bounds"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<WorldRect>> RectList(const Json& root, const std::string& key,
                                                size_t min_size, size_t max_size,
                                                const WorldRect* bounds) {
  std::vector<WorldRect> out;
  const Json* list = Find(root, key);
  if (list == nullptr) {
    if (min_size > 0) return Refuse(key, "required field is missing");
    return out;
  }
  VTS_RETURN_IF_ERROR(Array(*list, key, min_size, max_size).status());
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string path = absl::StrCat(key, "[", i, "]");
    VTS_ASSIGN_OR_RETURN(WorldRect r, Rect((*list)[i], path));
    if (bounds != nullptr) VTS_RETURN_IF_ERROR(InsideBounds(r, *bounds, path));
    out.push_back(r);
  }
  return out;
}

bool InAnyWallInterior(const WorldSpec& w, double x, double y) {
  for (const WorldRect& wall : w.walls) {
    if (wall.InteriorContains(x, y)) return true;
  }
  return false;
}

// Whether some point of `area` on a fine grid is outside every wall interior and, with
// `exclude_goals`, outside every goal.
bool HasFreePoint(const WorldSpec& w, const WorldRect& area, bool exclude_goals) {
  constexpr int kGrid = 200;
  for (int j = 0; j <= kGrid; ++j) {
    for (int i = 0; i <= kGrid; ++i) {
      const double x = area.x_min + area.width() * i / kGrid;
      const double y = area.y_min + area.height() * j / kGrid;
      if (InAnyWallInterior(w, x, y)) continue;
      bool in_goal = false;
      if (exclude_goals) {
        for (const WorldGoal& g : w.goals) in_goal = in_goal || g.rect.Contains(x, y);
      }
      if (!in_goal) return true;
    }
  }
  return false;
}

absl::Status ParseActions(const Json& root, WorldSpec& w) {
  VTS_ASSIGN_OR_RETURN(const Json* actions, Required(root, "", "actions"));
  const double diagonal = std::hypot(w.bounds.width(), w.bounds.height());
  if (actions->is_object()) {
    VTS_RETURN_IF_ERROR(OnlyKnownKeys(*actions, "actions", {"directions", "step"}));
    VTS_ASSIGN_OR_RETURN(const Json* n_json, Required(*actions, "actions", "directions"));
    VTS_ASSIGN_OR_RETURN(const int n,
                         IntegerIn(*n_json, "actions.directions", 1, WorldLimits::kMaxActions));
    VTS_ASSIGN_OR_RETURN(const Json* step_json, Required(*actions, "actions", "step"));
    VTS_ASSIGN_OR_RETURN(const double step,
                         NumberIn(*step_json, "actions.step", 0, diagonal, /*lo_open=*/true));
    for (int k = 0; k < n; ++k) {
      const double angle = 2.0 * kPi * k / n;
      w.actions.push_back({step * std::cos(angle), step * std::sin(angle)});
    }
    return absl::OkStatus();
  }
  if (!actions->is_array()) {
    return Refuse("actions", "expected {\"directions\": N, \"step\": s} or a list of [dx, dy]");
  }
  VTS_RETURN_IF_ERROR(Array(*actions, "actions", 1, WorldLimits::kMaxActions).status());
  for (size_t k = 0; k < actions->size(); ++k) {
    const std::string path = absl::StrCat("actions[", k, "]");
    const Json& a = (*actions)[k];
    if (!a.is_array() || a.size() != 2) return Refuse(path, "an action is [dx, dy]");
    VTS_ASSIGN_OR_RETURN(const double dx, NumberIn(a[0], path + "[0]", -diagonal, diagonal));
    VTS_ASSIGN_OR_RETURN(const double dy, NumberIn(a[1], path + "[1]", -diagonal, diagonal));
    w.actions.push_back({dx, dy});
  }
  bool moves = false;
  for (const auto& a : w.actions) moves = moves || a[0] != 0.0 || a[1] != 0.0;
  if (!moves) return Refuse("actions", "every action is [0, 0]; at least one must move");
  return absl::OkStatus();
}

absl::Status ParseNoiseRegions(const Json& sensor, double max_noise, WorldSpec& w) {
  const Json* regions = Find(sensor, "noise_regions");
  if (regions == nullptr) return absl::OkStatus();
  VTS_RETURN_IF_ERROR(
      Array(*regions, "sensor.noise_regions", 0, WorldLimits::kMaxNoiseRegions).status());
  for (size_t i = 0; i < regions->size(); ++i) {
    const std::string path = absl::StrCat("sensor.noise_regions[", i, "]");
    const Json& r = (*regions)[i];
    if (!r.is_object()) return Refuse(path, "expected {\"rect\": [...], \"noise\": n}");
    VTS_RETURN_IF_ERROR(OnlyKnownKeys(r, path, {"rect", "noise"}));
    VTS_ASSIGN_OR_RETURN(const Json* rect_json, Required(r, path, "rect"));
    VTS_ASSIGN_OR_RETURN(const WorldRect rect, Rect(*rect_json, path + ".rect"));
    VTS_ASSIGN_OR_RETURN(const Json* noise_json, Required(r, path, "noise"));
    const bool image = w.sensor == SensorType::kImage;
    VTS_ASSIGN_OR_RETURN(const double noise,
                         NumberIn(*noise_json, path + ".noise", image ? 0.0 : 1e-6, max_noise));
    w.noise_regions.push_back({rect, noise});
  }
  return absl::OkStatus();
}

absl::Status ParseRangeSensor(const Json& sensor, WorldSpec& w) {
  VTS_RETURN_IF_ERROR(OnlyKnownKeys(
      sensor, "sensor", {"type", "beams", "angles", "max_range", "noise", "noise_regions"}));
  const Json* beams = Find(sensor, "beams");
  const Json* angles = Find(sensor, "angles");
  if ((beams == nullptr) == (angles == nullptr)) {
    return Refuse("sensor", "give exactly one of beams and angles");
  }
  if (beams != nullptr) {
    VTS_ASSIGN_OR_RETURN(const int n, IntegerIn(*beams, "sensor.beams", 1, WorldLimits::kMaxBeams));
    for (int k = 0; k < n; ++k) w.range.angles.push_back(2.0 * kPi * k / n);
  } else {
    VTS_RETURN_IF_ERROR(Array(*angles, "sensor.angles", 1, WorldLimits::kMaxBeams).status());
    for (size_t k = 0; k < angles->size(); ++k) {
      VTS_ASSIGN_OR_RETURN(const double a, NumberIn((*angles)[k], absl::StrCat("sensor.angles[", k,
                                                                               "]"),
                                                    -4 * kPi, 4 * kPi));
      w.range.angles.push_back(a);
    }
  }
  const double diagonal = std::hypot(w.bounds.width(), w.bounds.height());
  VTS_ASSIGN_OR_RETURN(const Json* max_range, Required(sensor, "sensor", "max_range"));
  VTS_ASSIGN_OR_RETURN(w.range.max_range,
                       NumberIn(*max_range, "sensor.max_range", 0, 2 * WorldLimits::kMaxSide,
                                /*lo_open=*/true));
  VTS_ASSIGN_OR_RETURN(const Json* noise, Required(sensor, "sensor", "noise"));
  VTS_ASSIGN_OR_RETURN(w.range.noise, NumberIn(*noise, "sensor.noise", 1e-6, diagonal));
  return ParseNoiseRegions(sensor, diagonal, w);
}

absl::Status ParseImageSensor(const Json& sensor, const WorldFileReader& read, WorldSpec& w) {
  VTS_RETURN_IF_ERROR(OnlyKnownKeys(
      sensor, "sensor", {"type", "map", "view", "pixels", "noise", "pixel_sigma", "noise_regions"}));
  ImageSensorSpec& image = w.image;
  VTS_ASSIGN_OR_RETURN(const Json* map, Required(sensor, "sensor", "map"));
  if (!map->is_string() || map->get<std::string>().empty()) {
    return Refuse("sensor.map", "expected the map picture's file name");
  }
  image.map = map->get<std::string>();
  absl::StatusOr<std::string> bytes = read(image.map);
  if (!bytes.ok()) return Refuse("sensor.map", std::string(bytes.status().message()));
  if (!absl::StartsWith(*bytes, "\x89PNG\r\n\x1a\n")) {
    return Refuse("sensor.map", absl::StrCat("'", image.map.substr(0, 64), "' is not a PNG file"));
  }
  image.map_png.assign(bytes->begin(), bytes->end());
  const cv::Mat raw(1, static_cast<int>(bytes->size()), CV_8UC1, bytes->data());
  const cv::Mat decoded = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  if (decoded.empty()) return Refuse("sensor.map", "the PNG file does not decode");
  if (decoded.depth() != CV_8U || decoded.channels() != 3) {
    return Refuse("sensor.map", absl::StrCat("the picture has ", decoded.channels(),
                                             " channels of ", decoded.depth() == CV_8U ? 8 : 16,
                                             " bits; expected 8-bit RGB"));
  }
  if (decoded.cols > WorldLimits::kMaxMapSide || decoded.rows > WorldLimits::kMaxMapSide) {
    return Refuse("sensor.map", absl::StrCat("the picture is ", decoded.cols, "x", decoded.rows,
                                             "; at most ", WorldLimits::kMaxMapSide, " a side"));
  }
  image.map_width = decoded.cols;
  image.map_height = decoded.rows;
  image.map_rgb.resize(static_cast<size_t>(decoded.cols) * decoded.rows * 3);
  for (int r = 0; r < decoded.rows; ++r) {
    for (int c = 0; c < decoded.cols; ++c) {
      const cv::Vec3b bgr = decoded.at<cv::Vec3b>(r, c);
      uint8_t* out = &image.map_rgb[(static_cast<size_t>(r) * decoded.cols + c) * 3];
      out[0] = bgr[2];
      out[1] = bgr[1];
      out[2] = bgr[0];
    }
  }
  const double diagonal = std::hypot(w.bounds.width(), w.bounds.height());
  VTS_ASSIGN_OR_RETURN(const Json* view, Required(sensor, "sensor", "view"));
  VTS_ASSIGN_OR_RETURN(image.view, NumberIn(*view, "sensor.view", 0, 2 * diagonal, true));
  VTS_ASSIGN_OR_RETURN(const Json* pixels, Required(sensor, "sensor", "pixels"));
  VTS_ASSIGN_OR_RETURN(image.pixels, IntegerIn(*pixels, "sensor.pixels", WorldLimits::kMinPixels,
                                               WorldLimits::kMaxPixels));
  VTS_ASSIGN_OR_RETURN(const Json* noise, Required(sensor, "sensor", "noise"));
  VTS_ASSIGN_OR_RETURN(image.noise, NumberIn(*noise, "sensor.noise", 0, 1));
  if (const Json* sigma = Find(sensor, "pixel_sigma")) {
    VTS_ASSIGN_OR_RETURN(image.pixel_sigma, NumberIn(*sigma, "sensor.pixel_sigma", 0.5, 128));
  }
  return ParseNoiseRegions(sensor, 1.0, w);
}

absl::Status ParseSensor(const Json& root, const WorldFileReader& read, WorldSpec& w) {
  VTS_ASSIGN_OR_RETURN(const Json* sensor, Required(root, "", "sensor"));
  if (!sensor->is_object()) return Refuse("sensor", "expected an object");
  VTS_ASSIGN_OR_RETURN(const Json* type, Required(*sensor, "sensor", "type"));
  const std::string t = type->is_string() ? type->get<std::string>() : Quote(*type);
  if (t == "range") {
    w.sensor = SensorType::kRange;
    return ParseRangeSensor(*sensor, w);
  }
  if (t == "image") {
    w.sensor = SensorType::kImage;
    return ParseImageSensor(*sensor, read, w);
  }
  return Refuse("sensor.type",
                absl::StrCat("\"", t.substr(0, 32), "\" is not one of range, image"));
}

template <typename Entry>
absl::StatusOr<std::vector<Entry>> RewardRegions(const Json& root, const std::string& key,
                                                 size_t min_size, size_t max_size,
                                                 const WorldRect& bounds, bool trap) {
  std::vector<Entry> out;
  const Json* list = Find(root, key);
  if (list == nullptr) {
    if (min_size > 0) return Refuse(key, "required field is missing");
    return out;
  }
  VTS_RETURN_IF_ERROR(Array(*list, key, min_size, max_size).status());
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string path = absl::StrCat(key, "[", i, "]");
    const Json& e = (*list)[i];
    if (!e.is_object()) return Refuse(path, "expected {\"rect\": [...], \"reward\": r}");
    if (trap) {
      VTS_RETURN_IF_ERROR(OnlyKnownKeys(e, path, {"rect", "reward", "terminal"}));
    } else {
      VTS_RETURN_IF_ERROR(OnlyKnownKeys(e, path, {"rect", "reward"}));
    }
    Entry entry;
    VTS_ASSIGN_OR_RETURN(const Json* rect, Required(e, path, "rect"));
    VTS_ASSIGN_OR_RETURN(entry.rect, Rect(*rect, path + ".rect"));
    VTS_RETURN_IF_ERROR(InsideBounds(entry.rect, bounds, path + ".rect"));
    VTS_ASSIGN_OR_RETURN(const Json* reward, Required(e, path, "reward"));
    if (trap) {
      VTS_ASSIGN_OR_RETURN(entry.reward,
                           NumberIn(*reward, path + ".reward", -WorldLimits::kMaxReward, 0));
    } else {
      VTS_ASSIGN_OR_RETURN(entry.reward, NumberIn(*reward, path + ".reward", 0,
                                                  WorldLimits::kMaxReward, /*lo_open=*/true));
    }
    if constexpr (std::is_same_v<Entry, WorldTrap>) {
      if (const Json* terminal = Find(e, "terminal")) {
        if (!terminal->is_boolean()) return Refuse(path + ".terminal", "expected true or false");
        entry.terminal = terminal->get<bool>();
      }
    }
    out.push_back(entry);
  }
  return out;
}

bool ValidName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) return false;
  }
  return name[0] >= 'a' && name[0] <= 'z';
}

}  // namespace

std::string WorldDigest(const WorldSpec& world) {
  const std::string map(world.image.map_png.begin(), world.image.map_png.end());
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016" PRIx64, Fnv1a64(world.source + map));
  return hex;
}

bool IsReservedWorldName(const std::string& name) {
  return name == "floor" || name == "lightdark" || name == "lightdark-occlusion";
}

absl::StatusOr<WorldSpec> ParseWorldSpec(const std::string& text, const WorldFileReader& read) {
  if (text.size() > static_cast<size_t>(WorldLimits::kMaxFileBytes)) {
    return Refuse("(file)", absl::StrCat(text.size(), " bytes; at most ",
                                         WorldLimits::kMaxFileBytes));
  }
  const Json root = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) return Refuse("(file)", "is not valid JSON");
  if (!root.is_object()) return Refuse("(file)", "expected a JSON object");
  VTS_RETURN_IF_ERROR(OnlyKnownKeys(
      root, "",
      {"format", "name", "description", "bounds", "walls", "start", "goals", "traps",
       "step_reward", "discount", "max_steps", "actions", "motion_noise", "sensor"}));
  WorldSpec w;
  w.source = text;
  VTS_ASSIGN_OR_RETURN(const Json* format, Required(root, "", "format"));
  if (!format->is_string() || format->get<std::string>() != "vts.world/v1") {
    return Refuse("format", absl::StrCat(Quote(*format), " is not \"vts.world/v1\""));
  }
  VTS_ASSIGN_OR_RETURN(const Json* name, Required(root, "", "name"));
  w.name = name->is_string() ? name->get<std::string>() : "";
  if (!ValidName(w.name)) {
    return Refuse("name", absl::StrCat(Quote(*name),
                                       " must be 1-64 of a-z, 0-9, _ and -, starting with a letter"));
  }
  if (IsReservedWorldName(w.name)) {
    return Refuse("name", absl::StrCat("\"", w.name, "\" is a built-in domain's name"));
  }
  if (const Json* description = Find(root, "description")) {
    if (!description->is_string()) return Refuse("description", "expected a string");
    w.description = description->get<std::string>();
  }
  VTS_ASSIGN_OR_RETURN(const Json* bounds, Required(root, "", "bounds"));
  VTS_ASSIGN_OR_RETURN(w.bounds, Rect(*bounds, "bounds"));
  if (w.bounds.width() > WorldLimits::kMaxSide || w.bounds.height() > WorldLimits::kMaxSide) {
    return Refuse("bounds", absl::StrCat("each side at most ", WorldLimits::kMaxSide, " m"));
  }
  VTS_ASSIGN_OR_RETURN(w.walls, RectList(root, "walls", 0, WorldLimits::kMaxWalls, &w.bounds));
  VTS_ASSIGN_OR_RETURN(w.start, RectList(root, "start", 1, WorldLimits::kMaxStartRects, nullptr));
  VTS_ASSIGN_OR_RETURN(w.goals, RewardRegions<WorldGoal>(root, "goals", 1, WorldLimits::kMaxGoals,
                                                         w.bounds, /*trap=*/false));
  VTS_ASSIGN_OR_RETURN(w.traps, RewardRegions<WorldTrap>(root, "traps", 0, WorldLimits::kMaxTraps,
                                                         w.bounds, /*trap=*/true));
  VTS_ASSIGN_OR_RETURN(const Json* step_reward, Required(root, "", "step_reward"));
  VTS_ASSIGN_OR_RETURN(w.step_reward,
                       NumberIn(*step_reward, "step_reward", -WorldLimits::kMaxReward, 0));
  VTS_ASSIGN_OR_RETURN(const Json* discount, Required(root, "", "discount"));
  VTS_ASSIGN_OR_RETURN(w.discount, NumberIn(*discount, "discount", 0, 1, true, true));
  VTS_ASSIGN_OR_RETURN(const Json* max_steps, Required(root, "", "max_steps"));
  VTS_ASSIGN_OR_RETURN(w.max_steps, IntegerIn(*max_steps, "max_steps", 1, WorldLimits::kMaxSteps));
  VTS_RETURN_IF_ERROR(ParseActions(root, w));
  if (const Json* noise = Find(root, "motion_noise")) {
    const double diagonal = std::hypot(w.bounds.width(), w.bounds.height());
    VTS_ASSIGN_OR_RETURN(w.motion_noise, NumberIn(*noise, "motion_noise", 0, diagonal));
  }
  VTS_RETURN_IF_ERROR(ParseSensor(root, read, w));

  // Rules across fields, judged on a 201x201 grid over each area.
  for (size_t i = 0; i < w.goals.size(); ++i) {
    if (!HasFreePoint(w, w.goals[i].rect, /*exclude_goals=*/false)) {
      return Refuse(absl::StrCat("goals[", i, "]"), "lies entirely inside walls");
    }
  }
  bool start_free = false;
  for (const WorldRect& r : w.start) {
    const WorldRect clipped{std::max(r.x_min, w.bounds.x_min), std::max(r.y_min, w.bounds.y_min),
                            std::min(r.x_max, w.bounds.x_max), std::min(r.y_max, w.bounds.y_max)};
    if (clipped.x_max < clipped.x_min || clipped.y_max < clipped.y_min) continue;
    start_free = start_free || HasFreePoint(w, clipped, /*exclude_goals=*/true);
  }
  if (!start_free) return Refuse("start", "no wall-free area (outside goals, inside the bounds)");
  return w;
}

WorldFileReader FolderReader(const std::string& folder, int max_bytes) {
  return [folder, max_bytes](const std::string& name) -> absl::StatusOr<std::string> {
    const std::filesystem::path relative(name);
    for (const auto& part : relative) {
      if (part == "..") {
        return absl::InvalidArgumentError(
            absl::StrCat("'", name.substr(0, 64), "' must stay inside the world's folder"));
      }
    }
    if (relative.is_absolute()) {
      return absl::InvalidArgumentError(
          absl::StrCat("'", name.substr(0, 64), "' must be relative to the world file"));
    }
    const std::filesystem::path path = std::filesystem::path(folder) / relative;
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (error) return absl::NotFoundError(absl::StrCat("cannot read '", path.string(), "'"));
    if (size > static_cast<uintmax_t>(max_bytes)) {
      return absl::InvalidArgumentError(
          absl::StrCat("'", path.string(), "' has ", size, " bytes; at most ", max_bytes));
    }
    std::ifstream in(path, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    if (!in) return absl::NotFoundError(absl::StrCat("cannot read '", path.string(), "'"));
    return bytes.str();
  };
}

absl::StatusOr<WorldSpec> LoadWorldFile(const std::string& path) {
  const std::filesystem::path file(path);
  VTS_ASSIGN_OR_RETURN(
      const std::string text,
      FolderReader(file.parent_path().string(), WorldLimits::kMaxFileBytes)(file.filename()));
  absl::StatusOr<WorldSpec> spec =
      ParseWorldSpec(text, FolderReader(file.parent_path().string(), WorldLimits::kMaxMapBytes));
  if (!spec.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": ", spec.status().message()));
  }
  return spec;
}

}  // namespace vts::domain
