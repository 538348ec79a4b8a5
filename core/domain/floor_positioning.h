// File: floor_positioning.h
// Floor Positioning (Wang et al., DualSMC; VTS paper §5.1): a 2×1 box split by a full wall at
// y = 0.5 into two floors that look alike except in the 0.1-high bands next to walls. The agent must
// find out which floor it is on and walk to that floor's goal, avoiding that floor's trap.
// State (x, y); 8 compass actions of 0.05; observation = distances to the nearest wall left, down,
// right and up plus N(0, 0.01²) noise. Geometry and rules: docs/method.md §2.
#pragma once

#include <array>
#include <vector>

#include "core/domain/domain.h"

namespace vts::domain {

struct Disc {
  float x = 0, y = 0, radius = 0.1f;
};

// Task overrides given at Reset: they change what the planner is rewarded for, not the dynamics or
// the sensor, so the same trained models apply.
struct FloorTask {
  std::vector<Disc> extra_traps;  // additional -100 regions, on either floor
  // [lower floor, upper floor]; the defaults are the paper's.
  std::array<Disc, 2> goals{Disc{2.0f, 0.25f, 0.1f}, Disc{0.0f, 0.75f, 0.1f}};
};

class FloorPositioning final : public Domain {
 public:
  static constexpr float kWidth = 2.0f;
  static constexpr float kHeight = 1.0f;
  static constexpr float kMiddleWall = 0.5f;
  static constexpr float kStep = 0.05f;
  static constexpr float kSensorNoise = 0.01f;
  static constexpr float kRadius = 0.1f;

  struct ShortWall {
    float x, y_lo, y_hi;
  };
  static constexpr std::array<ShortWall, 4> kShortWalls{{
      {0.4f, 0.0f, 0.1f}, {0.4f, 0.4f, 0.5f}, {1.2f, 0.5f, 0.6f}, {1.2f, 0.9f, 1.0f}}};

  explicit FloorPositioning(FloorTask task = {});

  const DomainSpec& spec() const override { return spec_; }
  void SampleInitialStates(Rng& rng, int n, StateMatrix& out) const override;
  Eigen::VectorXf ActionVector(int action) const override;
  void Transition(const StateMatrix& in, int action, StateMatrix& out,
                  TransitionOutcome& outcome) const override;
  EnvStep Step(Eigen::Ref<Eigen::RowVectorXf> state, int action) const override;
  Observation Sense(StateRow state, Rng& rng) const override;
  double RolloutValue(const ParticleSet& belief, Rng& rng) const override;
  bool IsTerminal(StateRow state) const override;
  absl::Status ValidateObservation(const Observation& observation) const override;
  int GreedyAction(const ParticleSet& belief) const override;

  // Noise-free wall distances [left, down, right, up] from (x, y).
  static std::array<float, 4> WallDistances(float x, float y);
  // True on the 0.1-high bands next to a wall, the only places where the floors differ.
  static bool InWallBand(float y);
  static bool IsUpperFloor(float y) { return y >= kMiddleWall; }
  // True when the straight move (x, y) → (nx, ny) is blocked by the box or a wall.
  static bool Collides(float x, float y, float nx, float ny);

  const Disc& GoalFor(float y) const { return task_.goals[IsUpperFloor(y) ? 1 : 0]; }
  const std::vector<Disc>& traps() const { return traps_; }

 private:
  struct Move {
    float x, y;
    double reward;  // environment reward: +100 goal, -100 trap entry, else 0
    bool goal, blocked;
  };
  Move Apply(float x, float y, int action) const;

  FloorTask task_;
  std::vector<Disc> traps_;  // default traps followed by task_.extra_traps
  DomainSpec spec_;
  std::array<std::array<float, 2>, 8> actions_;
};

// Inside a disc by the reference's rule: squared distance + 1e-6 below radius².
inline bool InDisc(const Disc& d, float x, float y) {
  const float dx = x - d.x, dy = y - d.y;
  return dx * dx + dy * dy + 1e-6f < d.radius * d.radius;
}

}  // namespace vts::domain
