// File: z_joint.h
// What the learned MLP models (mlp_floor_model.h, world_mlp_model.h) share on their hot path:
// ModelScratch, the per-thread buffers of their calls (models are shared between sessions and
// threads, and Density, Propose and Generate must not allocate once the buffers have grown to the
// largest batch seen), and ScoreDistinctStates, Z's joint head [m, s normalized] → logit over a
// batch of states. Resampled beliefs hold many copies of one state, and a noise-free transition
// keeps them identical down the tree, so each distinct state is evaluated once; rows are
// independent in the Mlp kernel, so this changes no bit of the result.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include <Eigen/Core>

#include "core/models/mlp.h"
#include "core/types.h"

namespace vts::models {

struct ModelScratch {
  MlpScratch mlp;
  std::vector<float> input;
  std::vector<uint64_t> keys;  // ScoreDistinctStates' hash table
  std::vector<int> slots, row_of;
};

// This thread's scratch.
inline ModelScratch& ThreadModelScratch() {
  thread_local ModelScratch scratch;
  return scratch;
}

// out[i] = joint([m, (seen(s_i) − mean) / scale]) for every row s_i of `states` (two columns),
// where `seen(x, y)` is the state the head reads (an Eigen::Vector2f; the identity unless the
// model folds states). `m` holds m_dim values.
template <class Seen>
void ScoreDistinctStates(const Mlp& joint, const float* m, int m_dim, const StateMatrix& states,
                         const Eigen::Vector2f& mean, const Eigen::Vector2f& scale, Seen seen,
                         Eigen::VectorXf& out) {
  const int n = static_cast<int>(states.rows());
  const int width = m_dim + 2;
  out.resize(n);
  if (n == 0) return;
  ModelScratch& s = ThreadModelScratch();
  size_t table_size = 16;
  while (table_size < 2 * static_cast<size_t>(n)) table_size *= 2;
  if (s.keys.size() < table_size) {
    s.keys.resize(table_size);
    s.slots.resize(table_size);
  }
  if (s.row_of.size() < static_cast<size_t>(n)) s.row_of.resize(n);
  std::fill(s.slots.begin(), s.slots.begin() + table_size, -1);
  if (s.input.size() < static_cast<size_t>(n) * width) s.input.resize(static_cast<size_t>(n) * width);
  int unique = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2f v = seen(states(i, 0), states(i, 1));
    const float x = v[0], y = v[1];
    uint32_t bx, by;
    std::memcpy(&bx, &x, 4);
    std::memcpy(&by, &y, 4);
    const uint64_t key = (static_cast<uint64_t>(bx) << 32) | by;
    size_t h = static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> 40) & (table_size - 1);
    while (s.slots[h] >= 0 && s.keys[h] != key) h = (h + 1) & (table_size - 1);
    if (s.slots[h] < 0) {
      s.slots[h] = unique;
      s.keys[h] = key;
      float* row = s.input.data() + static_cast<size_t>(unique) * width;
      for (int k = 0; k < m_dim; ++k) row[k] = m[k];
      row[m_dim] = (x - mean[0]) / scale[0];
      row[m_dim + 1] = (y - mean[1]) / scale[1];
      ++unique;
    }
    s.row_of[i] = s.slots[h];
  }
  const float* logits = joint.Forward(s.input.data(), width, unique, s.mlp);
  const int stride = joint.output_stride();
  for (int i = 0; i < n; ++i) out[i] = logits[static_cast<size_t>(s.row_of[i]) * stride];
}

}  // namespace vts::models
