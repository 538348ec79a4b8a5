// File: domain_factory.h
// MakeDomain: the one place that turns a domain name plus task overrides (from a Reset request or a
// command line) into a Domain. Overrides change rewards only — extra traps, another goal — so the
// same trained observation models serve every task.
#pragma once

#include <memory>
#include <optional>
#include "absl/strings/string_view.h"
#include <vector>

#include "absl/status/statusor.h"
#include "core/domain/domain.h"
#include "core/domain/world_spec.h"

namespace vts::domain {

// A disc (radius > 0) centred at (x, y), or an axis-aligned rectangle with lower-left corner
// (x, y) and the given width and height.
struct Region {
  float x = 0, y = 0;
  float radius = 0;
  float width = 0, height = 0;
  bool is_disc() const { return radius > 0; }
};

struct TaskOverrides {
  std::vector<Region> extra_traps;
  std::optional<Region> goal;  // replaces the goal of the floor / hallway it lies in
  bool empty() const { return extra_traps.empty() && !goal.has_value(); }
};

// INVALID_ARGUMENT for an unknown name or overrides the domain cannot take (saying which). With
// `world` (a model that carries its world file), the World domain of that file, whose name must
// be `name`.
absl::StatusOr<std::unique_ptr<Domain>> MakeDomain(
    absl::string_view name, const TaskOverrides& overrides = {},
    std::shared_ptr<const WorldSpec> world = nullptr);

}  // namespace vts::domain
