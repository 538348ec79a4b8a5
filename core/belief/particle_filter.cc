#include "core/belief/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/util/weighted_draw.h"

namespace vts::belief {

absl::Status FilterOptions::Validate() const {
  if (num_particles < 1 || num_particles > 100000) {
    return absl::InvalidArgumentError(
        absl::StrCat("filter num_particles is ", num_particles, "; must be in [1, 100000]"));
  }
  if (resample_every < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("filter resample_every is ", resample_every, "; must be at least 1"));
  }
  if (!(proposal_fraction >= 0.0 && proposal_fraction <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("filter proposal_fraction is ", proposal_fraction, "; must be in [0, 1]"));
  }
  if (!(proposal_decay >= 0.0 && proposal_decay <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("filter proposal_decay is ", proposal_decay, "; must be in [0, 1]"));
  }
  if (min_proposals < 0 || min_proposals > num_particles) {
    return absl::InvalidArgumentError(absl::StrCat("filter min_proposals is ", min_proposals,
                                                   "; must be in [0, num_particles = ",
                                                   num_particles, "]"));
  }
  if (hold_goal_particles != 0 && hold_goal_particles != 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "filter hold_goal_particles is ", hold_goal_particles, "; must be 0 or 1"));
  }
  if (std::isnan(reseed_below) || reseed_below == std::numeric_limits<double>::infinity()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "filter reseed_below is ", reseed_below, "; must be a number or -inf (never)"));
  }
  if (!(roughening >= 0.0 && roughening <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("filter roughening is ", roughening, "; must be in [0, 1]"));
  }
  return absl::OkStatus();
}

ParticleFilter::ParticleFilter(const domain::Domain& domain, const models::ObservationModel& model,
                               FilterOptions options)
    : domain_(domain), model_(model), options_(options) {}

ParticleBelief ParticleFilter::Initialize(Rng& rng) const {
  ParticleBelief belief;
  StateMatrix& states = belief.particles.states;
  domain_.SampleInitialStates(rng, options_.num_particles, states);
  if (options_.mirrored_start) {
    const int half = options_.num_particles / 2;
    StateMatrix images = states.topRows(half);
    // A domain without a mirror keeps its independent draws (Agent::Create refuses the option).
    if (domain_.Mirror(images)) states.bottomRows(half) = images;
  }
  belief.particles.weights.resize(options_.num_particles);
  belief.particles.SetUniformWeights();
  return belief;
}

bool ParticleFilter::Reweight(const Features& features, ParticleBelief& belief) const {
  Eigen::VectorXf scores;
  model_.Density(features, belief.particles.states, scores);
  float best_score = -std::numeric_limits<float>::infinity();
  for (int i = 0; i < scores.size(); ++i) {
    if (belief.particles.weights[i] > 0.0f) best_score = std::max(best_score, scores[i]);
  }
  if (best_score < options_.reseed_below) {
    belief.particles.SetUniformWeights();
    return false;
  }
  Eigen::VectorXf log_weights = belief.particles.weights.array().log().matrix();
  ApplyLikelihood(options_.likelihood_rule, scores, log_weights);
  const bool ok = NormalizeLogWeights(log_weights);
  belief.particles.weights = std::move(log_weights);
  return ok;
}

int ParticleFilter::ProposalCount(int step) const {
  const double exact = options_.proposal_fraction * options_.num_particles *
                       std::pow(options_.proposal_decay, step);
  // The epsilon keeps products that are integers in exact arithmetic (30·0.9 = 27) from rounding
  // down to the integer below.
  return std::max(options_.min_proposals, static_cast<int>(std::floor(exact + 1e-9)));
}

void ParticleFilter::ResampleIfDue(const Features& features, Rng& rng,
                                   ParticleBelief& belief) const {
  if (belief.step % options_.resample_every != 0) return;
  const int n = options_.num_particles;
  const int proposed = ProposalCount(belief.step);
  StateMatrix next(n, belief.particles.dim());
  SystematicResample(belief.particles.states, belief.particles.weights, rng,
                     next.topRows(n - proposed));
  if (options_.roughening > 0.0) domain_.Roughen(next, n - proposed, options_.roughening, rng);
  StateMatrix fresh;
  model_.Propose(features, proposed, rng, fresh);
  next.bottomRows(proposed) = fresh;
  belief.particles.states = std::move(next);
  belief.particles.weights.resize(n);
  belief.particles.SetUniformWeights();
}

bool ParticleFilter::Predict(int action, Rng& rng, ParticleBelief& belief) const {
  domain::TransitionOutcome outcome;
  StateMatrix moved;
  domain_.Transition(belief.particles.states, action, rng, moved, outcome);
  Eigen::VectorXf& w = belief.particles.weights;
  float alive = 0.0f;
  for (int i = 0; i < w.size(); ++i) {
    if (outcome.terminal[i]) {
      if (options_.hold_goal_particles == 1) {
        moved.row(i) = belief.particles.states.row(i);
      } else {
        w[i] = 0.0f;
      }
    }
    alive += w[i];
  }
  belief.particles.states = std::move(moved);
  ++belief.step;
  if (alive <= 0.0f) {
    belief.particles.SetUniformWeights();
    return false;
  }
  w /= alive;
  return true;
}

void ParticleFilter::Reseed(const Features& features, Rng& rng, ParticleBelief& belief) const {
  model_.Propose(features, options_.num_particles, rng, belief.particles.states);
  belief.particles.weights.resize(options_.num_particles);
  belief.particles.SetUniformWeights();
}

}  // namespace vts::belief
