// File: observation_model.h
// ObservationModel: the three learned pieces of VTS behind one seam.
//   Encode   o → features, once per observation (the particle-independent branch of Z);
//   Density  Z(o|s) for every particle, as a log-likelihood score;
//   Propose  P(o) → fresh particles near the states that could have produced o;
//   Generate G(s) → an imagined observation, already encoded as features (so the tree never decodes
//            an image only to re-encode it).
// The analytic oracle (floor_oracle_model.h, made by name in oracle_factory.h), the learned networks
// run without torch (mlp_floor_model.h, lightdark_model.h) and decorators such as
// timed_observation_model.h implement the same interface, so the filter and the planner cannot tell
// them apart and tests can swap one for another. tests/testing/observation_model_conformance.h
// holds the contract every implementation passes.
// Implementations are immutable after construction and thread safe for concurrent const calls.
#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "core/types.h"
#include "core/util/rng.h"

namespace vts::models {

struct ObservationModelSpecs {
  std::string name;        // "oracle" or a bundle's name/version
  std::string domain;      // the DomainSpec::name it was built for
  int state_dim = 0;
  int feature_dim = 0;     // length of Features from Encode and Generate
  bool learned = false;    // false for the analytic oracle
};

class ObservationModel {
 public:
  virtual ~ObservationModel() = default;

  // [required]
  virtual const ObservationModelSpecs& specs() const = 0;

  // [required] Encodes one observation. The only fallible call: INVALID_ARGUMENT when `o` does not
  // have the domain's shape or holds non-finite values.
  virtual absl::StatusOr<Features> Encode(const Observation& o) const = 0;

  // [required] Writes into `out[i]` (resized to states.rows()) the log-likelihood score of the
  // observation behind `features` for particle i: log Z(o|s) − log Z(o|s_ref) for some s_ref that
  // does not depend on i. For a discriminator Z with sigmoid output p this is logit(p), the log
  // density ratio; the oracle returns the log of the true density. Hot path: no allocation beyond
  // `out`, no validation.
  virtual void Density(const Features& features, const StateMatrix& states,
                       Eigen::VectorXf& out) const = 0;

  // [required] Draws `n` states from P(·|o) into `out` (resized to n×state_dim), inside the domain.
  virtual void Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const = 0;

  // [required] Imagines one observation of `state` (a row of state_dim) with G and returns it
  // encoded, as Encode would have.
  virtual void Generate(StateRow state, Rng& rng, Features& out) const = 0;
};

}  // namespace vts::models
