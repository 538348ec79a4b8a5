// File: particle_belief.h
// ParticleBelief: one episode's belief as the filter keeps it — weighted particles plus the step
// counter that drives the resampling schedule. A plain value type: copyable, comparable, and small
// (100 Floor particles are 1.2 KB), so a session can snapshot it before a risky update.
#pragma once

#include "core/types.h"
#include "core/util/rng.h"

namespace vts::belief {

struct ParticleBelief {
  ParticleSet particles;
  int step = 0;  // number of actions executed since Reset
};

// Turns log-weights into normalized weights in place (max-shifted for stability). Returns false, and
// leaves the weights uniform, when no particle has a finite weight (particle depletion).
bool NormalizeLogWeights(Eigen::VectorXf& log_weights_to_weights);

// Index of one particle drawn with probability proportional to `weights` (normalized); the last
// particle with positive weight when rounding leaves the draw past the end.
int SampleByWeight(const Eigen::VectorXf& weights, Rng& rng);

// Low-variance (systematic) resampling of `states` with normalized `weights` into the rows of `out`
// (any row count; must not alias `states`). Uses one uniform draw.
void SystematicResample(const StateMatrix& states, const Eigen::VectorXf& weights, Rng& rng,
                        Eigen::Ref<StateMatrix> out);

}  // namespace vts::belief
