// File: domain.h
// Domain: what a POMDP problem supplies to the filter, the planner and the simulated environment.
// Everything is batched over particles and writes into caller-owned buffers, so the planner's hot
// loop never allocates. A Domain is immutable after construction and thread safe: one instance is
// shared by every session that uses it. Task overrides (extra traps, another goal) are constructor
// arguments of the concrete domain (see domain_factory.h), never globals. Every domain passes the
// contract in tests/testing/domain_conformance.h.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/types.h"
#include "core/util/rng.h"

namespace vts::domain {

struct DomainSpec {
  std::string name;         // "floor" or "lightdark"
  int state_dim = 0;        // columns of a StateMatrix
  int num_actions = 0;      // actions are 0..num_actions-1
  int action_dim = 0;       // length of an action vector
  int observation_dim = 0;  // values in a vector observation (0 for images)
  int image_height = 0, image_width = 0, image_channels = 0;  // image observations only
  double discount = 0.99;
  int max_steps = 200;
  Eigen::VectorXf state_lower, state_upper;  // bounding box of valid states
};

// Per-particle results of the planner's transition.
struct TransitionOutcome {
  Eigen::VectorXf rewards;               // planner reward per particle (includes shaping)
  std::vector<unsigned char> terminal;   // 1 when the particle reached the goal
  void Resize(int n) {
    rewards.resize(n);
    terminal.resize(n);
  }
};

// One step of the true environment.
struct EnvStep {
  double reward = 0.0;   // environment reward only (no planner shaping)
  bool reached_goal = false;  // the episode ends here as a success
  bool blocked = false;  // the move collided (the state stopped short or did not change)
  bool ended = false;    // the episode ends here: reached_goal, or a terminal trap
  int trap_entries = 0;  // traps that charged this step
};

// The "uncertainty collapses now" leaf value shared by the domains' RolloutValue: `steps` shaped
// steps of `step_reward` each, then the goal reward, counted in proportion to the belief's `agreement`
// (in [-1, 1]) with the particle the walk was planned for.
inline double CollapsedRolloutValue(double steps, double discount, double agreement,
                                    double goal_reward = 100.0, double step_reward = -1.0) {
  const double discount_n = std::pow(discount, std::max(0.0, steps));
  return step_reward * (1.0 - discount_n) / (1.0 - discount) + discount_n * goal_reward * agreement;
}

class Domain {
 public:
  virtual ~Domain() = default;

  // [required] Sizes, discount, step limit and bounds.
  virtual const DomainSpec& spec() const = 0;

  // [required] Draws `n` states from the start distribution into `out` (resized to n×state_dim).
  virtual void SampleInitialStates(Rng& rng, int n, StateMatrix& out) const = 0;

  // [required] The displacement of action `action` (length spec().action_dim).
  virtual Eigen::VectorXf ActionVector(int action) const = 0;

  // [required] Moves every row of `in` by `action` (collision-aware) into `out` (same shape; may
  // alias `in`) and fills `outcome` with the planner's reward per particle, shaping included, and the
  // terminal mask. A domain with noisy moves draws from `rng` row by row, in row order, exactly as
  // Step would for each row alone, and a deterministic one draws nothing; so a batch of one row and
  // Step agree under one seed. Inputs must be valid; this is the hot path and does no checking.
  virtual void Transition(const StateMatrix& in, int action, Rng& rng, StateMatrix& out,
                          TransitionOutcome& outcome) const = 0;

  // [required] One step of the real environment: moves `state` in place (noise from `rng`, as
  // Transition draws it for one row), returns its reward.
  virtual EnvStep Step(Eigen::Ref<Eigen::RowVectorXf> state, int action, Rng& rng) const = 0;

  // [required] The true sensor: the observation the environment emits in `state`.
  virtual Observation Sense(StateRow state, Rng& rng) const = 0;

  // [required] Leaf value estimate of a (normalized, non-terminal) belief, used by the planner.
  virtual double RolloutValue(const ParticleSet& belief, Rng& rng) const = 0;

  // [required] Whether `state` is a goal (absorbing) state.
  virtual bool IsTerminal(StateRow state) const = 0;

  // [required] OK when `observation` has this domain's shape and finite values; otherwise
  // INVALID_ARGUMENT saying what was wrong.
  virtual absl::Status ValidateObservation(const Observation& observation) const = 0;

  // [required] The certainty-equivalent greedy action for `belief`: the baseline planner, and the
  // planner's answer when a search is cancelled before its first simulation.
  virtual int GreedyAction(const ParticleSet& belief) const = 0;

  // [optional] Roughening (belief::FilterOptions::roughening): moves each of the first `count`
  // rows of `states` by N(0, sigma²) in its unknown continuous components, to a valid state. The
  // default moves every component and clamps it to the state bounds.
  virtual void Roughen(StateMatrix& states, int count, double sigma, Rng& rng) const {
    const DomainSpec& s = spec();
    for (int i = 0; i < count; ++i) {
      for (int d = 0; d < states.cols(); ++d) {
        states(i, d) = std::clamp(states(i, d) + static_cast<float>(sigma * rng.Normal()),
                                  s.state_lower[d], s.state_upper[d]);
      }
    }
  }

  // [optional] A mirror symmetry for belief::FilterOptions::mirrored_start: maps every row of
  // `states` in place to its mirror image under a map that takes the start distribution onto
  // itself and under which the sensor reads the same wherever the start distribution has mass.
  // Returns false, changing nothing, when the domain has none (the default).
  virtual bool Mirror(Eigen::Ref<StateMatrix> states) const {
    (void)states;
    return false;
  }

  // [optional] How far a belief's mean state is from the true state (the evaluation's particle
  // distance). Domains with known state components (a heading) leave them out.
  virtual double BeliefError(StateRow belief_mean, StateRow true_state) const {
    return (belief_mean - true_state).norm();
  }
};

}  // namespace vts::domain
