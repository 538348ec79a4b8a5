// File: corridor.h
// A tiny test domain with a plainly best action, and its perfect observation model: x on a line,
// action 0 moves left (-1 per step), action 1 right; reaching x >= 3 pays +100 and ends. The start
// state is x = 2, so "right" wins at once. Used where a test needs answers known by hand.
#pragma once

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/domain/domain.h"
#include "core/models/observation_model.h"

namespace vts::testing {

// The spec of a test domain on a line: x ∈ [−10, 10], two actions, x observed.
inline domain::DomainSpec LineSpec(const char* name) {
  domain::DomainSpec spec;
  spec.name = name;
  spec.state_dim = 1;
  spec.num_actions = 2;
  spec.action_dim = 1;
  spec.observation_dim = 1;
  spec.state_lower = Eigen::VectorXf::Constant(1, -10);
  spec.state_upper = Eigen::VectorXf::Constant(1, 10);
  return spec;
}

// A line domain's observation: x, one finite value.
inline absl::Status ValidateLineObservation(const Observation& o) {
  if (o.is_image() || o.values.size() != 1 || !std::isfinite(o.values[0])) {
    return absl::InvalidArgumentError(absl::StrCat("a line observation is one finite value; got ",
                                                   o.values.size(), " values",
                                                   o.is_image() ? " and an image" : ""));
  }
  return absl::OkStatus();
}

class Corridor final : public domain::Domain {
 public:
  Corridor() : spec_(LineSpec("corridor")) {}
  const domain::DomainSpec& spec() const override { return spec_; }
  void SampleInitialStates(Rng&, int n, StateMatrix& out) const override {
    out.setConstant(n, 1, 2.0f);
  }
  Eigen::VectorXf ActionVector(int a) const override {
    return Eigen::VectorXf::Constant(1, a == 0 ? -1.0f : 1.0f);
  }
  void Transition(const StateMatrix& in, int a, Rng&, StateMatrix& out,
                  domain::TransitionOutcome& outcome) const override {
    out = in.array() + (a == 0 ? -1.0f : 1.0f);
    outcome.Resize(static_cast<int>(in.rows()));
    for (int i = 0; i < in.rows(); ++i) {
      outcome.terminal[i] = out(i, 0) >= 3.0f;
      outcome.rewards[i] = outcome.terminal[i] ? 100.0f : -1.0f;
    }
  }
  domain::EnvStep Step(Eigen::Ref<Eigen::RowVectorXf> s, int a, Rng&) const override {
    s[0] += a == 0 ? -1.0f : 1.0f;
    return {s[0] >= 3.0f ? 100.0 : 0.0, s[0] >= 3.0f, false, s[0] >= 3.0f, 0};
  }
  Observation Sense(StateRow s, Rng&) const override { return Observation::FromValues({s[0]}); }
  double RolloutValue(const ParticleSet&, Rng&) const override { return 0.0; }
  bool IsTerminal(StateRow s) const override { return s[0] >= 3.0f; }
  absl::Status ValidateObservation(const Observation& o) const override {
    return ValidateLineObservation(o);
  }
  int GreedyAction(const ParticleSet&) const override { return 0; }

 private:
  domain::DomainSpec spec_;
};

// Perfect sensing of x.
class CorridorModel final : public models::ObservationModel {
 public:
  const models::ObservationModelSpecs& specs() const override { return specs_; }
  absl::StatusOr<Features> Encode(const Observation& o) const override {
    if (absl::Status s = ValidateLineObservation(o); !s.ok()) return s;
    return Eigen::VectorXf::Constant(1, o.values[0]);
  }
  void Density(const Features& f, const StateMatrix& s, Eigen::VectorXf& out) const override {
    out = -(s.col(0).array() - f[0]).square().matrix();
  }
  void Propose(const Features& f, int n, Rng&, StateMatrix& out) const override {
    out.setConstant(n, 1, f[0]);
  }
  void Generate(StateRow s, Rng&, Features& out) const override { out.setConstant(1, s[0]); }

 private:
  models::ObservationModelSpecs specs_{"corridor-oracle", "corridor", 1, 1, false};
};

}  // namespace vts::testing
