// File: timed_observation_model.h
// TimedObservationModel: a decorator that adds the wall time of every call to the wrapped model to
// a per-thread InferenceClock. A service request runs on one worker thread, so the server takes the
// clock before and after a belief update or a search and reports network inference apart from the
// rest of the filter and the tree (metrics, Plan diagnostics) without the planner knowing.
#pragma once

#include <chrono>
#include <memory>
#include <utility>

#include "core/models/observation_model.h"

namespace vts::models {

// Inference time accumulated on the calling thread.
class InferenceClock {
 public:
  // Returns the time added on this thread since the previous Take() and restarts from zero.
  static std::chrono::nanoseconds Take();
  static void Add(std::chrono::nanoseconds elapsed);
};

class TimedObservationModel final : public ObservationModel {
 public:
  explicit TimedObservationModel(std::shared_ptr<const ObservationModel> inner);

  const ObservationModelSpecs& specs() const override { return inner_->specs(); }
  absl::StatusOr<Features> Encode(const Observation& o) const override;
  void Density(const Features& features, const StateMatrix& states,
               Eigen::VectorXf& out) const override;
  void Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const override;
  void Generate(StateRow state, Rng& rng, Features& out) const override;

 private:
  std::shared_ptr<const ObservationModel> inner_;
};

}  // namespace vts::models
