#include "core/domain/domain_factory.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/domain/floor_positioning.h"

namespace vts::domain {
namespace {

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
  for (size_t i = 0; i < overrides.extra_traps.size(); ++i) {
    auto disc = FloorDisc(overrides.extra_traps[i], absl::StrCat("extra_traps[", i, "]"));
    if (!disc.ok()) return disc.status();
    task.extra_traps.push_back(*disc);
  }
  if (overrides.goal.has_value()) {
    auto disc = FloorDisc(*overrides.goal, "goal");
    if (!disc.ok()) return disc.status();
    task.goals[FloorPositioning::IsUpperFloor(disc->y) ? 1 : 0] = *disc;
  }
  return std::make_unique<FloorPositioning>(std::move(task));
}

}  // namespace

absl::StatusOr<std::unique_ptr<Domain>> MakeDomain(absl::string_view name,
                                                   const TaskOverrides& overrides) {
  if (name == "floor") return MakeFloor(overrides);
  return absl::InvalidArgumentError(
      absl::StrCat("unknown domain '", name, "' (known: floor)"));
}

}  // namespace vts::domain
