#include "core/domain/domain_factory.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/domain/floor_positioning.h"
#include "core/domain/light_dark.h"
#include "core/domain/world.h"
#include "core/util/status_macros.h"

namespace vts::domain {
namespace {

// Every extra trap in the domain's shape (`convert` is FloorDisc or LightDarkRect) appended to
// `traps`; the first that does not convert is the error, naming extra_traps[i].
template <typename Shape>
absl::Status AddExtraTraps(const TaskOverrides& overrides,
                           absl::StatusOr<Shape> (*convert)(const Region&, absl::string_view),
                           std::vector<Shape>& traps) {
  for (size_t i = 0; i < overrides.extra_traps.size(); ++i) {
    absl::StatusOr<Shape> trap =
        convert(overrides.extra_traps[i], absl::StrCat("extra_traps[", i, "]"));
    if (!trap.ok()) return trap.status();
    traps.push_back(*trap);
  }
  return absl::OkStatus();
}

absl::StatusOr<Disc> FloorDisc(const Region& r, absl::string_view what) {
  if (!r.is_disc()) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, ": Floor Positioning regions are discs; give a radius > 0"));
  }
  if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.radius) || r.x < 0 ||
      r.x > FloorPositioning::kWidth || r.y < 0 || r.y > FloorPositioning::kHeight ||
      r.radius > 1.0f) {
    return absl::InvalidArgumentError(absl::StrCat(what, " (", r.x, ", ", r.y, ") radius ",
                                                   r.radius,
                                                   " must lie in the 2x1 map with radius <= 1"));
  }
  return Disc{r.x, r.y, r.radius};
}

absl::StatusOr<std::unique_ptr<Domain>> MakeFloor(const TaskOverrides& overrides) {
  FloorTask task;
  VTS_RETURN_IF_ERROR(AddExtraTraps(overrides, FloorDisc, task.extra_traps));
  if (overrides.goal.has_value()) {
    auto disc = FloorDisc(*overrides.goal, "goal");
    if (!disc.ok()) return disc.status();
    task.goals[FloorPositioning::IsUpperFloor(disc->y) ? 1 : 0] = *disc;
  }
  return std::make_unique<FloorPositioning>(std::move(task));
}

absl::StatusOr<Rect> LightDarkRect(const Region& r, absl::string_view what) {
  if (r.is_disc() || !(r.width > 0) || !(r.height > 0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        what, ": Light-Dark regions are rectangles; give width > 0 and height > 0 (no radius)"));
  }
  if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.width) ||
      !std::isfinite(r.height) || r.x < 0 || r.y < 0 || r.x + r.width > Hallway::kLength ||
      r.y + r.height > Hallway::kWidth) {
    return absl::InvalidArgumentError(absl::StrCat(what, " (", r.x, ", ", r.y, ") size ", r.width,
                                                   "x", r.height,
                                                   " must lie in the 8.5x1.5 hallway"));
  }
  return Rect{r.x, r.y, r.width, r.height};
}

// "lightdark" has salt-and-pepper noise in the dark; "lightdark-occlusion" the occlusion variant.
absl::StatusOr<std::unique_ptr<Domain>> MakeLightDark(const TaskOverrides& overrides,
                                                      ImageNoise noise) {
  LightDarkTask task;
  task.noise = noise;
  VTS_RETURN_IF_ERROR(AddExtraTraps(overrides, LightDarkRect, task.extra_traps));
  if (overrides.goal.has_value()) {
    auto rect = LightDarkRect(*overrides.goal, "goal");
    if (!rect.ok()) return rect.status();
    task.goal = *rect;
  }
  return std::make_unique<LightDark>(std::move(task));
}

}  // namespace

absl::StatusOr<std::unique_ptr<Domain>> MakeDomain(absl::string_view name,
                                                   const TaskOverrides& overrides,
                                                   std::shared_ptr<const WorldSpec> world) {
  if (world != nullptr) {
    if (world->name != name) {
      return absl::InvalidArgumentError(
          absl::StrCat("world '", world->name, "' is not domain '", name, "'"));
    }
    VTS_ASSIGN_OR_RETURN(std::unique_ptr<World> w, World::Create(std::move(world), overrides));
    return w;
  }
  if (name == "floor") return MakeFloor(overrides);
  if (name == "lightdark") return MakeLightDark(overrides, ImageNoise::kSaltPepper);
  if (name == "lightdark-occlusion") return MakeLightDark(overrides, ImageNoise::kOcclusion);
  return absl::InvalidArgumentError(
      absl::StrCat("unknown domain '", name, "' (known: floor, lightdark, lightdark-occlusion)"));
}

}  // namespace vts::domain
