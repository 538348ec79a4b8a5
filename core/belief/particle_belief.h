// File: particle_belief.h
// ParticleBelief: one episode's belief as the filter keeps it — weighted particles plus the step
// counter that drives the resampling schedule. A plain value type: copyable, comparable, and small
// (100 Floor particles are 1.2 KB), so a session can snapshot it before a risky update.
#pragma once

#include "core/types.h"

namespace vts::belief {

struct ParticleBelief {
  ParticleSet particles;
  int step = 0;  // number of actions executed since Reset
};

// Turns log-weights into normalized weights in place (max-shifted for stability). Returns false, and
// leaves the weights uniform, when no particle has a finite weight (particle depletion).
bool NormalizeLogWeights(Eigen::VectorXf& log_weights_to_weights);

}  // namespace vts::belief
