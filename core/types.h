// File: types.h
// The value types that flow through vts: particle sets (a row-major N×d Eigen block of states plus
// weights), observations (a float vector or an RGB8 image), and features (an observation encoded
// once by the observation model). Actions are indices into the domain's discrete action set.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace vts {

// One state per row. Row-major so that a particle's coordinates are contiguous.
using StateMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using StateRow = Eigen::Ref<const Eigen::RowVectorXf>;

// A weighted particle belief. `weights` are normalized (sum to one) unless a function says
// otherwise; `states.rows() == weights.size()`.
struct ParticleSet {
  StateMatrix states;
  Eigen::VectorXf weights;

  int size() const { return static_cast<int>(states.rows()); }
  int dim() const { return static_cast<int>(states.cols()); }
  void Resize(int n, int d) {
    states.resize(n, d);
    weights.resize(n);
  }
  void SetUniformWeights() { weights.setConstant(1.0f / static_cast<float>(weights.size())); }
  // Weighted mean state (a row of dim()).
  Eigen::RowVectorXf Mean() const { return weights.transpose() * states; }
};

// An observation as the environment produced it. Vector observations fill `values` and leave the
// image shape zero. Images are height×width×channels RGB8, stored row-major in `pixels`.
struct Observation {
  std::vector<float> values;
  std::vector<uint8_t> pixels;
  int height = 0;
  int width = 0;
  int channels = 0;

  bool is_image() const { return height > 0; }
  static Observation FromValues(std::vector<float> values) {
    Observation o;
    o.values = std::move(values);
    return o;
  }
};

// An observation after the model's particle-independent encoding (for example Z's observation
// branch). The planner only ever moves Features around; it never looks inside.
using Features = Eigen::VectorXf;

}  // namespace vts
