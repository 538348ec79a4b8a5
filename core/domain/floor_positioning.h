// File: floor_positioning.h
// Floor Positioning (Wang et al., DualSMC; VTS paper §5.1): a 2×1 box split by a full wall at
// y = 0.5 into two floors that look alike except in the 0.1-high bands next to walls. The agent must
// find out which floor it is on and walk to that floor's goal, avoiding that floor's trap.
// State (x, y); 8 compass actions of 0.05; observation = distances to the nearest wall left, down,
// right and up plus N(0, 0.01²) noise. Geometry and rules: docs/method.md §2.
//
// The geometry follows the reference environment exactly, boundaries included: a move is proposed
// and judged in double (the reference's arithmetic; 0.4f and x + 0.05f fall on the other side of a
// band edge or wall than 0.4 and x + 0.05 for some states) and the state is stored as float once
// judged. Walls are closed sets that a move may touch but not cross, and a point lying on a wall
// cannot leave it across that wall.
#pragma once

#include <array>
#include <vector>

#include "core/domain/domain.h"

namespace vts::domain {

struct Disc {
  double x = 0, y = 0, radius = 0.1;
};

// Task overrides given at Reset: they change what the planner is rewarded for, not the dynamics or
// the sensor, so the same trained models apply.
struct FloorTask {
  std::vector<Disc> extra_traps;  // additional -100 regions, on either floor
  // [lower floor, upper floor]; the defaults are the paper's.
  std::array<Disc, 2> goals{Disc{2.0, 0.25, 0.1}, Disc{0.0, 0.75, 0.1}};
};

class FloorPositioning final : public Domain {
 public:
  static constexpr float kWidth = 2.0f;
  static constexpr float kHeight = 1.0f;
  static constexpr float kMiddleWall = 0.5f;
  static constexpr double kStep = 0.05;
  static constexpr float kSensorNoise = 0.01f;
  // Observation values beyond ±kObservationLimit are refused: no wall of the 2 x 1 map is farther
  // than 2.24, and far larger finite values overflowed floor/v1's proposer (NaN states at -5e37).
  static constexpr float kObservationLimit = 100.0f;
  static constexpr double kRadius = 0.1;

  // A vertical segment at x from y_lo to y_hi; it blocks and is seen only strictly inside its band.
  struct ShortWall {
    double x, y_lo, y_hi;
  };
  static constexpr std::array<ShortWall, 4> kShortWalls{{
      {0.4, 0.0, 0.1}, {0.4, 0.4, 0.5}, {1.2, 0.5, 0.6}, {1.2, 0.9, 1.0}}};

  explicit FloorPositioning(FloorTask task = {});

  const DomainSpec& spec() const override { return spec_; }
  void SampleInitialStates(Rng& rng, int n, StateMatrix& out) const override;
  Eigen::VectorXf ActionVector(int action) const override;
  void Transition(const StateMatrix& in, int action, Rng&, StateMatrix& out,
                  TransitionOutcome& outcome) const override;
  EnvStep Step(Eigen::Ref<Eigen::RowVectorXf> state, int action, Rng&) const override;
  Observation Sense(StateRow state, Rng& rng) const override;
  double RolloutValue(const ParticleSet& belief, Rng& rng) const override;
  bool IsTerminal(StateRow state) const override;
  absl::Status ValidateObservation(const Observation& observation) const override;
  int GreedyAction(const ParticleSet& belief) const override;
  // The other floor: (x, y) ↔ (x, y ± 0.5). Every start state lies where the floors look alike.
  bool Mirror(Eigen::Ref<StateMatrix> states) const override;

  // Noise-free wall distances [left, down, right, up] from (x, y). A short wall counts only
  // strictly inside its band and strictly to one side (a point on it sees past it); the middle
  // wall counts only strictly between the side walls and strictly above or below it (a point on
  // y = 0.5 sees the floor and the ceiling).
  static std::array<float, 4> WallDistances(double x, double y);
  // True on the 0.1-high bands next to a wall, the only places where the floors differ.
  static bool InWallBand(float y);
  // True where the sensor reads the same on both floors: off the wall bands and strictly between
  // the side walls (on x = 0 or 2 the middle wall is not seen, so the floors differ there).
  static bool FloorsLookAlike(float x, float y) { return x > 0.0f && x < kWidth && !InWallBand(y); }
  static bool IsUpperFloor(float y) { return y >= kMiddleWall; }
  // True when the straight move (x, y) → (nx, ny) is blocked: it leaves the box, or it crosses
  // y = 0.5 or a short wall's x (with y or ny strictly inside that wall's band), where "crosses"
  // includes leaving a point on the wall but not arriving on it.
  static bool Collides(double x, double y, double nx, double ny);

  const Disc& GoalFor(float y) const { return task_.goals[IsUpperFloor(y) ? 1 : 0]; }
  const std::vector<Disc>& traps() const { return traps_; }

 private:
  struct Move {
    float x, y;  // the state after the move (unchanged when blocked)
    double reward;  // environment reward: +100 goal, -100 trap entry, else 0
    bool goal, blocked;
    int trap_entries;
  };
  Move Apply(float x, float y, int action) const;

  FloorTask task_;
  std::vector<Disc> traps_;  // default traps followed by task_.extra_traps
  DomainSpec spec_;
};

// Inside a disc by the reference's rule, in double: squared distance + 1e-6 below radius².
inline bool InDisc(const Disc& d, double x, double y) {
  const double dx = x - d.x, dy = y - d.y;
  return dx * dx + dy * dy + 1e-6 < d.radius * d.radius;
}

}  // namespace vts::domain
