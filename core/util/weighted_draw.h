// File: weighted_draw.h
// Drawing from weighted particles: one index by weight, or a whole low-variance (systematic)
// resample. Below the domains, so a domain's leaf value can draw a particle without depending on
// the belief layer that keeps the weights (core/belief uses the same two draws to resample).
#pragma once

#include "core/types.h"
#include "core/util/rng.h"

namespace vts {

// Index of one particle drawn with probability proportional to `weights` (normalized); the last
// particle with positive weight when rounding leaves the draw past the end.
int SampleByWeight(const Eigen::VectorXf& weights, Rng& rng);

// Low-variance (systematic) resampling of `states` with normalized `weights` into the rows of `out`
// (any row count; must not alias `states`). Uses one uniform draw.
void SystematicResample(const StateMatrix& states, const Eigen::VectorXf& weights, Rng& rng,
                        Eigen::Ref<StateMatrix> out);

}  // namespace vts
