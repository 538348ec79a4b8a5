// File: world_analytic_model.h
// WorldAnalyticModel: a world's Z, P and G from the sensor's own noise model, with no training
// (served as "<world>/analytic", each world's upper reference for its learned bundles as
// floor/oracle is Floor's).
//   Z: log p(o | s), the Gaussian of the range readings or the per-pixel mixture of a uniform
//      colour (probability ρ) and the rounded, clipped Gaussian (WorldSensor::LogLikelihood).
//   P: an annealed importance sampler: kCandidates states uniform in free space, then kRounds
//      rounds of resampling them by Z tempered to keep an eighth of them effective and moving
//      each by a jitter that halves every round, then n drawn by Z itself (systematic). A
//      proposal, not an exact posterior sample: the filter weighs it by Z next.
//   G: the true sensor at the state, encoded.
#pragma once

#include <memory>

#include "core/domain/world.h"
#include "core/models/observation_model.h"

namespace vts::models {

class WorldAnalyticModel final : public ObservationModel {
 public:
  static constexpr int kCandidates = 512;
  static constexpr int kRounds = 4;

  // `name`: what specs() reports, e.g. "two_rooms/analytic".
  WorldAnalyticModel(std::shared_ptr<const domain::WorldSpec> world, std::string name);

  const ObservationModelSpecs& specs() const override { return specs_; }
  absl::StatusOr<Features> Encode(const Observation& o) const override;
  void Density(const Features& features, const StateMatrix& states,
               Eigen::VectorXf& out) const override;
  void Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const override;
  void Generate(StateRow state, Rng& rng, Features& out) const override;

 private:
  std::shared_ptr<const domain::WorldSpec> world_;
  domain::WorldSensor sensor_;
  ObservationModelSpecs specs_;
};

}  // namespace vts::models
