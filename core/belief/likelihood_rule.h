// File: likelihood_rule.h
// How a density score from ObservationModel::Density changes a particle's log-weight. The same rule
// is used by the particle filter and inside the tree, so that the belief the planner imagines is
// updated exactly like the real one.
//   kDensityRatio (default): ℓ += score, the log density ratio log Z/(1−Z) of a discriminator Z,
//                  or the true log-density for the oracle. Bayes' rule up to a constant.
//   kReferenceAdditive: ℓ += sigmoid(score) = Z, the reference implementation's filter rule: a very
//                  flat likelihood (weights differ by at most e).
//   kProbability:  ℓ += log sigmoid(score) = log Z, the reference tree's rule (w *= Z).
#pragma once

#include <cmath>
#include "absl/strings/string_view.h"

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include <Eigen/Core>

namespace vts::belief {

enum class LikelihoodRule { kDensityRatio, kReferenceAdditive, kProbability };

inline void ApplyLikelihood(LikelihoodRule rule, const Eigen::VectorXf& scores,
                            Eigen::VectorXf& log_weights) {
  const int n = static_cast<int>(scores.size());
  switch (rule) {
    case LikelihoodRule::kDensityRatio:
      log_weights += scores;
      break;
    case LikelihoodRule::kReferenceAdditive:
      for (int i = 0; i < n; ++i) log_weights[i] += 1.0f / (1.0f + std::exp(-scores[i]));
      break;
    case LikelihoodRule::kProbability:
      // log sigmoid(s) = -log(1 + e^{-s}), written to stay finite for large |s|.
      for (int i = 0; i < n; ++i) {
        const float s = scores[i];
        log_weights[i] += s >= 0 ? -std::log1p(std::exp(-s)) : s - std::log1p(std::exp(s));
      }
      break;
  }
}

inline absl::string_view LikelihoodRuleName(LikelihoodRule rule) {
  switch (rule) {
    case LikelihoodRule::kDensityRatio: return "ratio";
    case LikelihoodRule::kReferenceAdditive: return "reference";
    case LikelihoodRule::kProbability: return "probability";
  }
  return "?";
}

inline absl::StatusOr<LikelihoodRule> ParseLikelihoodRule(absl::string_view name) {
  if (name == "ratio") return LikelihoodRule::kDensityRatio;
  if (name == "reference") return LikelihoodRule::kReferenceAdditive;
  if (name == "probability") return LikelihoodRule::kProbability;
  return absl::InvalidArgumentError(absl::StrCat(
      "unknown likelihood rule '", name, "' (expected ratio, reference or probability)"));
}

}  // namespace vts::belief
