// File: scripted_domain.h
// A test domain whose every rule is a table, for planner tests whose expected values are worked
// out by hand: the state is an integer label (column 0), moves[state][action] says where an action
// leads, what it pays and whether that ends the episode, and leaf_values[state] is the rollout
// value of a belief concentrated there (a belief's value is the weighted mean over its particles).
#pragma once

#include <cmath>
#include <utility>
#include <vector>

#include "core/domain/domain.h"
#include "tests/testing/corridor.h"

namespace vts::testing {

struct ScriptedMove {
  int next = 0;
  float reward = 0.0f;
  bool terminal = false;
};

class ScriptedDomain final : public domain::Domain {
 public:
  // moves[s] has one entry per action (all states the same count); states are 0..moves.size()-1,
  // the start state is 0. `discount` is the domain's γ, which the planner uses (1: none).
  ScriptedDomain(std::vector<std::vector<ScriptedMove>> moves, std::vector<double> leaf_values,
                 double discount = 1.0)
      : spec_(LineSpec("scripted")), moves_(std::move(moves)), leaf_values_(std::move(leaf_values)) {
    spec_.discount = discount;
    spec_.num_actions = static_cast<int>(moves_.front().size());
    spec_.state_lower = Eigen::VectorXf::Constant(1, 0.0f);
    spec_.state_upper = Eigen::VectorXf::Constant(1, static_cast<float>(moves_.size() - 1));
    terminal_.assign(moves_.size(), false);
    for (const auto& row : moves_) {
      for (const ScriptedMove& m : row) {
        if (m.terminal) terminal_[m.next] = true;
      }
    }
  }

  const domain::DomainSpec& spec() const override { return spec_; }
  void SampleInitialStates(Rng&, int n, StateMatrix& out) const override { out.setZero(n, 1); }
  Eigen::VectorXf ActionVector(int a) const override {
    return Eigen::VectorXf::Constant(1, static_cast<float>(a));
  }
  void Transition(const StateMatrix& in, int a, Rng&, StateMatrix& out,
                  domain::TransitionOutcome& outcome) const override {
    const int n = static_cast<int>(in.rows());
    out.resize(n, 1);
    outcome.Resize(n);
    for (int i = 0; i < n; ++i) {
      const ScriptedMove& m = MoveFrom(in(i, 0), a);
      out(i, 0) = static_cast<float>(m.next);
      outcome.rewards[i] = m.reward;
      outcome.terminal[i] = m.terminal ? 1 : 0;
    }
  }
  domain::EnvStep Step(Eigen::Ref<Eigen::RowVectorXf> s, int a, Rng&) const override {
    const ScriptedMove& m = MoveFrom(s[0], a);
    s[0] = static_cast<float>(m.next);
    return {m.reward, m.terminal, false, m.terminal, 0};
  }
  Observation Sense(StateRow s, Rng&) const override { return Observation::FromValues({s[0]}); }
  double RolloutValue(const ParticleSet& belief, Rng&) const override {
    double value = 0.0;
    for (int i = 0; i < belief.size(); ++i) {
      value += belief.weights[i] * leaf_values_[Label(belief.states(i, 0))];
    }
    return value;
  }
  bool IsTerminal(StateRow s) const override { return terminal_[Label(s[0])]; }
  absl::Status ValidateObservation(const Observation& o) const override {
    return ValidateLineObservation(o);
  }
  int GreedyAction(const ParticleSet&) const override { return 0; }

 private:
  static int Label(float x) { return static_cast<int>(std::lround(x)); }
  const ScriptedMove& MoveFrom(float state, int action) const {
    return moves_[Label(state)][action];
  }

  domain::DomainSpec spec_;
  std::vector<std::vector<ScriptedMove>> moves_;
  std::vector<double> leaf_values_;
  std::vector<bool> terminal_;
};

}  // namespace vts::testing
