// File: world.h
// World: the Domain of a user's own world file (world_spec.h; rules in docs/worlds.md). State
// (x, y) in metres; actions are the file's displacements; a step adds N(0, motion_noise²) to each
// component of the displacement, walks the straight segment and stops at the first wall or
// bounds face it meets, on that face. Every step pays step_reward; ending inside a goal pays the
// goal's reward and ends the episode as a success; entering a trap (ending inside one that the
// step started outside of) pays the trap's reward and ends the episode when the trap is
// terminal. The planner's reward is the environment's (no shaping). The leaf value and the
// greedy baseline walk the world's geodesic field (geodesic_field.h).
#pragma once

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/domain/domain.h"
#include "core/domain/domain_factory.h"
#include "core/domain/geodesic_field.h"
#include "core/domain/world_sensor.h"
#include "core/domain/world_spec.h"

namespace vts::domain {

class World final : public Domain {
 public:
  // Reward of an extra trap from Reset's TaskOverrides (non-terminal, like the built-in domains').
  static constexpr double kExtraTrapReward = -100.0;

  // The world with Reset's overrides applied: each extra trap (a rectangle inside the bounds) is
  // a non-terminal trap of reward kExtraTrapReward; a goal replaces the world's goals with that
  // rectangle, paying the first goal's reward. INVALID_ARGUMENT for a disc, a region outside the
  // bounds, or a task whose goals cannot be reached from the start area.
  static absl::StatusOr<std::unique_ptr<World>> Create(std::shared_ptr<const WorldSpec> world,
                                                       const TaskOverrides& overrides = {});

  const DomainSpec& spec() const override { return spec_; }
  void SampleInitialStates(Rng& rng, int n, StateMatrix& out) const override;
  Eigen::VectorXf ActionVector(int action) const override;
  void Transition(const StateMatrix& in, int action, Rng& rng, StateMatrix& out,
                  TransitionOutcome& outcome) const override;
  EnvStep Step(Eigen::Ref<Eigen::RowVectorXf> state, int action, Rng& rng) const override;
  Observation Sense(StateRow state, Rng& rng) const override;
  double RolloutValue(const ParticleSet& belief, Rng& rng) const override;
  bool IsTerminal(StateRow state) const override;
  absl::Status ValidateObservation(const Observation& observation) const override;
  int GreedyAction(const ParticleSet& belief) const override;
  // Keeps every roughened particle in free space: a draw that lands in a wall is redrawn up to
  // three times, then the particle stays where it was.
  void Roughen(StateMatrix& states, int count, double sigma, Rng& rng) const override;

  const WorldSpec& world() const { return *world_; }
  std::shared_ptr<const WorldSpec> world_ptr() const { return world_; }
  const WorldSensor& sensor() const { return sensor_; }
  const GeodesicField& field() const { return field_; }
  // The longest action's length: one "move" of the leaf value.
  double step_length() const { return step_length_; }

  // One noise-free or noisy move as the environment judges it. `noise` is the displacement's
  // added noise (dx, dy).
  struct Move {
    Eigen::Vector2f state;
    double reward = 0;
    bool goal = false, ended = false, blocked = false;
    int trap_entries = 0;
  };
  Move Apply(const Eigen::Vector2f& from, int action, double noise_x, double noise_y) const;

 private:
  explicit World(std::shared_ptr<const WorldSpec> world);
  bool InGoal(double x, double y) const;
  bool IsStartPoint(double x, double y) const;

  std::shared_ptr<const WorldSpec> world_;
  DomainSpec spec_;
  WorldSensor sensor_;
  double step_length_ = 0;
  GeodesicField field_;
  WorldRect start_box_;               // the start rectangles' union's bounding box, in bounds
  std::vector<Eigen::Vector2f> start_fallback_;  // free start points on a grid (rejection's cap)
  double agreement_radius_ = 0;
};

}  // namespace vts::domain
