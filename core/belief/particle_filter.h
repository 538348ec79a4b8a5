// File: particle_filter.h
// ParticleFilter: the real-step belief update of VTS (docs/method.md §6), in three stages a
// caller runs in order each step:
//   Reweight(o_t)        measurement update with Z under the configured likelihood rule;
//   ResampleIfDue(o_t)   every `resample_every` steps: resample (roughened, if set), inject
//                        ⌊p·N·decay^t⌋ proposals from P(o_t), weights uniform;
//   Predict(a_t)         move every particle with the domain's collision-aware transition; t += 1.
// The filter holds no belief of its own: it transforms a ParticleBelief the caller owns. Const and
// thread safe; scratch buffers are per call.
#pragma once

#include <limits>

#include "absl/status/status.h"
#include "core/belief/likelihood_rule.h"
#include "core/belief/particle_belief.h"
#include "core/domain/domain.h"
#include "core/models/observation_model.h"

namespace vts::belief {

struct FilterOptions {
  int num_particles = 100;
  int resample_every = 3;          // resample when step % resample_every == 0
  double proposal_fraction = 0.3;  // share of particles drawn from P at step 0
  double proposal_decay = 0.9;     // per-step decay of that share
  // Floor on the proposals at every resampling step (the spec's schedule reaches 0 at step 33).
  // With deterministic dynamics a resampled belief that collapsed onto a wrong state never
  // recovers; a few fresh particles from P(o) give the next observation something to pick.
  int min_proposals = 0;
  // What Predict does with a particle whose move reaches the goal while the real episode goes on:
  // 0 drops it (weight 0, the spec's reading: the truth did not reach the goal); 1 holds it where
  // it was, weight kept. With a learned Z whose belief runs a step ahead of the truth, dropping
  // removes the right floor's particles on the goal's doorstep and leaves the wrong floor's
  // (docs/learned-models.md, "Trap entries"); floor/v2's manifest sets 1.
  int hold_goal_particles = 0;
  // Roughening: the resampled copies (not the fresh proposals) move by N(0, roughening²) in the
  // state's unknown components (Domain::Roughen), state units; 0 (the spec) keeps exact copies.
  // With deterministic dynamics resampling leaves a few distinct states, a belief far narrower
  // than its error, and the planner then walks along a trap's edge it believes clear.
  double roughening = 0.0;
  // Half the start particles are the mirror images (Domain::Mirror) of the other half, so that a
  // symmetry the observations cannot tell apart stays exactly even in the belief. Floor's two
  // floors read the same everywhere the start distribution has mass; 100 independent draws put
  // more of the few particles that match the first observation on one floor, and with floor/v2's
  // floor-blind Z nothing corrects that split before the agent reaches a wall band: it heads for
  // the goal of the wrong floor, which is the trap of the right one. Needs a domain with a mirror.
  bool mirrored_start = false;
  // The belief counts as depleted (and is re-seeded from P(o)) when Z's best score among its
  // particles with weight is below this (the score is the log density ratio; -inf, the default,
  // never). The likelihood rules normalize weights within the belief, so a belief whose every
  // particle the observation rules out keeps its weights and is never depleted otherwise: with
  // hold_goal_particles, a belief held on a goal's doorstep while the truth stands against a wall
  // (every particle scoring -4 to -75 where the truth scores +0.6) stays there for good.
  double reseed_below = -std::numeric_limits<double>::infinity();
  LikelihoodRule likelihood_rule = LikelihoodRule::kDensityRatio;

  absl::Status Validate() const;
};

class ParticleFilter {
 public:
  ParticleFilter(const domain::Domain& domain, const models::ObservationModel& model,
                 FilterOptions options);

  const FilterOptions& options() const { return options_; }

  // A fresh belief: num_particles draws from the domain's start distribution (the second half
  // mirrored with mirrored_start), uniform weights.
  ParticleBelief Initialize(Rng& rng) const;

  // Measurement update. Returns false (and leaves weights uniform) on particle depletion: no
  // particle with a finite weight, or none scoring reseed_below or more.
  bool Reweight(const Features& features, ParticleBelief& belief) const;

  // Number of particles P contributes when resampling at `step`: ⌊fraction·N·decay^step⌋.
  int ProposalCount(int step) const;

  // Resample and inject proposals if `belief.step` is a resampling step; otherwise nothing.
  void ResampleIfDue(const Features& features, Rng& rng, ParticleBelief& belief) const;

  // Transition of every particle by `action` (motion noise from `rng`); advances the step counter. Particles that reached
  // a terminal (goal) state get weight 0: the episode going on contradicts them (with
  // hold_goal_particles they stay where they were instead). Returns false, leaving the weights
  // uniform, when no particle is left.
  bool Predict(int action, Rng& rng, ParticleBelief& belief) const;

  // Replaces every particle with a draw from P(o) (uniform weights): the recovery when the belief
  // has no plausible particle left.
  void Reseed(const Features& features, Rng& rng, ParticleBelief& belief) const;

 private:
  const domain::Domain& domain_;
  const models::ObservationModel& model_;
  FilterOptions options_;
};

}  // namespace vts::belief
