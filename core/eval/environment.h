// File: environment.h
// Environment: the simulated world an agent acts in — the true state, the real sensor and the
// environment's reward, driven by a Domain. vts-eval and the remote vts-client both run episodes
// through it, so an in-process and a remote evaluation under one seed see the same worlds.
#pragma once

#include "core/domain/domain.h"
#include "core/util/rng.h"

namespace vts::eval {

struct EnvironmentStep {
  Observation observation;  // what the sensor sees after the step
  double reward = 0.0;
  bool reached_goal = false;
  int trap_entries = 0;     // traps that charged this step
  bool done = false;        // goal reached, terminal trap entered or step limit hit
};

class Environment {
 public:
  explicit Environment(const domain::Domain& domain) : domain_(domain) {}

  // Draws a start state with `seed` and returns the first observation.
  Observation Reset(uint64_t seed);
  EnvironmentStep Step(int action);
  // A fresh sensor reading in the current state, and a way to put the world in a chosen state
  // (vts-world's `set`, for checking other simulators against this one).
  Observation Sense() { return domain_.Sense(state_, rng_); }
  void set_state(const Eigen::RowVectorXf& state) { state_ = state; }

  const Eigen::RowVectorXf& state() const { return state_; }
  int steps() const { return steps_; }

 private:
  const domain::Domain& domain_;
  Rng rng_;
  Eigen::RowVectorXf state_;
  int steps_ = 0;
};

}  // namespace vts::eval
