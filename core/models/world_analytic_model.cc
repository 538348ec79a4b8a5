#include "core/models/world_analytic_model.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/domain/world_geometry.h"
#include "core/util/status_macros.h"
#include "core/util/weighted_draw.h"

namespace vts::models {

WorldAnalyticModel::WorldAnalyticModel(std::shared_ptr<const domain::WorldSpec> world,
                                       std::string name)
    : world_(std::move(world)), sensor_(world_) {
  specs_ = {std::move(name), world_->name, 2, sensor_.feature_dim(), false};
}

absl::StatusOr<Features> WorldAnalyticModel::Encode(const Observation& o) const {
  VTS_RETURN_IF_ERROR(sensor_.Validate(o));
  return sensor_.Encode(o);
}

void WorldAnalyticModel::Density(const Features& features, const StateMatrix& states,
                                 Eigen::VectorXf& out) const {
  const int n = static_cast<int>(states.rows());
  out.resize(n);
  thread_local std::vector<float> clean;
  clean.resize(sensor_.feature_dim());
  for (int i = 0; i < n; ++i) {
    out[i] = static_cast<float>(
        sensor_.LogLikelihood(features.data(), states(i, 0), states(i, 1), clean.data()));
  }
}

namespace {

// exp(beta · scores), normalized.
Eigen::VectorXf Tempered(const Eigen::VectorXf& scores, double beta) {
  Eigen::VectorXf w = ((scores.array() - scores.maxCoeff()) * static_cast<float>(beta)).exp();
  return w / w.sum();
}

double EffectiveSampleSize(const Eigen::VectorXf& w) { return 1.0 / w.squaredNorm(); }

}  // namespace

void WorldAnalyticModel::Propose(const Features& features, int n, Rng& rng,
                                 StateMatrix& out) const {
  const domain::WorldRect& b = world_->bounds;
  StateMatrix candidates(kCandidates, 2);
  for (int i = 0; i < kCandidates; ++i) {
    float x = 0, y = 0;
    for (int attempt = 0; attempt < 64; ++attempt) {  // free space is most of any sane world
      x = static_cast<float>(rng.Uniform(b.x_min, b.x_max));
      y = static_cast<float>(rng.Uniform(b.y_min, b.y_max));
      if (domain::IsFreePoint(*world_, x, y)) break;
    }
    candidates(i, 0) = x;
    candidates(i, 1) = y;
  }
  Eigen::VectorXf scores;
  double jitter = 0.5 * std::sqrt(b.width() * b.height() / kCandidates);
  StateMatrix moved(kCandidates, 2);
  for (int round = 0; round < kRounds; ++round) {
    Density(features, candidates, scores);
    // The largest temperature that keeps an eighth of the population effective (bisection), so a
    // sharp sensor's far-off second-best states do not take every candidate at once.
    double lo = 0.0, hi = 1.0;
    if (EffectiveSampleSize(Tempered(scores, hi)) < kCandidates / 8.0) {
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        (EffectiveSampleSize(Tempered(scores, mid)) >= kCandidates / 8.0 ? lo : hi) = mid;
      }
    } else {
      lo = hi;
    }
    SystematicResample(candidates, Tempered(scores, lo), rng, moved);
    for (int i = 0; i < kCandidates; ++i) {
      for (int attempt = 0; attempt < 4; ++attempt) {
        const float x = static_cast<float>(
            std::clamp(moved(i, 0) + jitter * rng.Normal(), b.x_min, b.x_max));
        const float y = static_cast<float>(
            std::clamp(moved(i, 1) + jitter * rng.Normal(), b.y_min, b.y_max));
        if (domain::IsFreePoint(*world_, x, y)) {
          moved(i, 0) = x;
          moved(i, 1) = y;
          break;
        }
      }
    }
    candidates.swap(moved);
    jitter *= 0.5;
  }
  Density(features, candidates, scores);
  out.resize(n, 2);
  if (n > 0) SystematicResample(candidates, Tempered(scores, 1.0), rng, out);
}

void WorldAnalyticModel::Generate(StateRow state, Rng& rng, Features& out) const {
  out = sensor_.Encode(sensor_.Sense(state[0], state[1], rng));
}

}  // namespace vts::models
