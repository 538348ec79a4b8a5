#include "core/eval/environment.h"

namespace vts::eval {

Observation Environment::Reset(uint64_t seed) {
  rng_.Seed(seed);
  StateMatrix start;
  domain_.SampleInitialStates(rng_, 1, start);
  state_ = start.row(0);
  steps_ = 0;
  return domain_.Sense(state_, rng_);
}

EnvironmentStep Environment::Step(int action) {
  EnvironmentStep step;
  const domain::EnvStep env = domain_.Step(state_, action, rng_);
  ++steps_;
  step.reward = env.reward;
  step.reached_goal = env.reached_goal;
  step.trap_entries = env.trap_entries;
  step.done = env.ended || steps_ >= domain_.spec().max_steps;
  step.observation = domain_.Sense(state_, rng_);
  return step;
}

}  // namespace vts::eval
