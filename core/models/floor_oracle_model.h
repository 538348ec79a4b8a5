// File: floor_oracle_model.h
// The true observation model of Floor Positioning behind the ObservationModel interface: Z is the
// Gaussian sensor density on the analytic wall distances, G is the real sensor, and P samples states
// consistent with an observation by sampling-importance-resampling over a fine grid of the map
// (every 0.005), jittered within the cell. It is the upper bound the learned models are measured
// against, and what the tests use when they need a model whose answers are known.
#pragma once

#include <memory>

#include "core/domain/floor_positioning.h"
#include "core/models/observation_model.h"

namespace vts::models {

class FloorOracleModel final : public ObservationModel {
 public:
  FloorOracleModel();

  const ObservationModelSpecs& specs() const override { return specs_; }
  absl::StatusOr<Features> Encode(const Observation& o) const override;
  void Density(const Features& features, const StateMatrix& states,
               Eigen::VectorXf& out) const override;
  void Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const override;
  void Generate(StateRow state, Rng& rng, Features& out) const override;

  static constexpr float kGridStep = 0.005f;

 private:
  ObservationModelSpecs specs_;
  domain::FloorPositioning floor_;
  // Wall distances of every grid-cell centre: one row [left, down, right, up] per cell.
  Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor> grid_distances_;
  Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor> grid_centres_;
};

}  // namespace vts::models
