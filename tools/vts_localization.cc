// vts-localization: how much one observation tells the Light-Dark observation model, real versus
// imagined. For random true states in the dark and in the light, a belief of particles spread
// uniformly along the hallway (y within ±0.1 m of the truth, the true heading) is weighted by
// Z(o|s) once, with o either rendered by the sensor or imagined by G; the report gives the
// posterior's effective sample size, the weight within 0.25 m (in x) of the truth and the mean
// |Δx|. A model that localizes well has a high weight near the truth for real observations; a
// calibrated G imagines observations that localize about as well as the real ones (the tree's
// value of information rests on that).
//
//   vts-localization --model_dir models/lightdark/v4 [--trials 300] [--seed 3]
#include <cmath>
#include <cstdio>

#include "absl/flags/flag.h"
#include "core/belief/likelihood_rule.h"
#include "core/belief/particle_belief.h"
#include "core/domain/light_dark.h"
#include "core/models/model_loader.h"
#include "core/util/command_line.h"

ABSL_FLAG(std::string, model_dir, "models/lightdark/v4", "Light-Dark model bundle folder");
ABSL_FLAG(int, trials, 300, "true states per region");
ABSL_FLAG(int, particles, 100, "particles per belief");
ABSL_FLAG(uint64_t, seed, 3, "random seed");

namespace {

using namespace vts;

struct Localization {
  double ess = 0, near = 0, abs_dx = 0;
};

// Weights `particles` by the model's score of `features` and summarizes the posterior.
Localization Summarize(const models::ObservationModel& model, const Features& features,
                       const StateMatrix& particles, float true_x) {
  Eigen::VectorXf scores, log_weights = Eigen::VectorXf::Zero(particles.rows());
  model.Density(features, particles, scores);
  belief::ApplyLikelihood(belief::LikelihoodRule::kDensityRatio, scores, log_weights);
  belief::NormalizeLogWeights(log_weights);
  Localization l;
  l.ess = 1.0 / log_weights.squaredNorm();
  for (int i = 0; i < particles.rows(); ++i) {
    const double dx = std::abs(particles(i, 0) - true_x);
    if (dx < domain::LightDark::kAgreementRadius) l.near += log_weights[i];
    l.abs_dx += log_weights[i] * dx;
  }
  return l;
}

int Run() {
  auto model = models::LoadObservationModel(absl::GetFlag(FLAGS_model_dir), "lightdark");
  if (!model.ok()) {
    std::fprintf(stderr, "vts-localization: %s\n", model.status().ToString().c_str());
    return 1;
  }
  const domain::LightDark ld;
  Rng rng(absl::GetFlag(FLAGS_seed));
  const int n = absl::GetFlag(FLAGS_particles), trials = absl::GetFlag(FLAGS_trials);
  std::printf("model %s, %d true states per region, %d particles, prior weight near truth %.3f\n",
              (*model)->specs().name.c_str(), trials, n,
              2 * domain::LightDark::kAgreementRadius / 8.5);
  std::printf("%-6s %-9s %7s %12s %9s\n", "region", "obs", "ESS", "near truth", "mean|dx|");
  for (const bool dark : {true, false}) {
    Localization sum[2];
    StateMatrix truth, candidate, particles(n, 3);
    for (int t = 0; t < trials; ++t) {
      do {
        ld.SampleFreeStates(rng, 1, truth);
      } while (domain::LightDark::IsDark(truth(0, 1)) != dark || truth(0, 1) < domain::Hallway::kBand);
      for (int i = 0; i < n; ++i) {
        do {
          ld.SampleFreeStates(rng, 1, candidate);
          candidate(0, 1) = truth(0, 1) + static_cast<float>(rng.Uniform(-0.1, 0.1));
        } while (candidate(0, 1) < domain::Hallway::kBand || candidate(0, 1) > 1.5f);
        particles.row(i) << candidate(0, 0), candidate(0, 1), truth(0, 2);
      }
      particles.row(0) = truth.row(0);  // the truth is among the particles
      absl::StatusOr<Features> real = (*model)->Encode(ld.Sense(truth.row(0), rng));
      if (!real.ok()) {
        std::fprintf(stderr, "vts-localization: %s\n", real.status().ToString().c_str());
        return 1;
      }
      Features imagined;
      (*model)->Generate(truth.row(0), rng, imagined);
      const Localization l[2] = {Summarize(**model, *real, particles, truth(0, 0)),
                                 Summarize(**model, imagined, particles, truth(0, 0))};
      for (int k = 0; k < 2; ++k) {
        sum[k].ess += l[k].ess / trials;
        sum[k].near += l[k].near / trials;
        sum[k].abs_dx += l[k].abs_dx / trials;
      }
    }
    for (int k = 0; k < 2; ++k) {
      std::printf("%-6s %-9s %7.1f %12.3f %9.3f\n", dark ? "dark" : "light",
                  k == 0 ? "real" : "imagined", sum[k].ess, sum[k].near, sum[k].abs_dx);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  vts::ParseCommandLine(
      argc, argv,
      "Measures how much one real or imagined Light-Dark observation localizes the agent.");
  return Run();
}
