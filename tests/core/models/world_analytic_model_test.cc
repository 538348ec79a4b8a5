// The analytic world model: Z is the sensor's true log density (hand-computed for a range world,
// checked against the mixture for an image world), P concentrates where Z does, and both worlds
// pass the observation model conformance kit.
#include "core/models/world_analytic_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/testing/observation_model_conformance.h"
#include "tests/testing/test_worlds.h"

namespace vts::models {
namespace {

using vts::testing::ImageWorldJson;
using vts::testing::ParseOrDie;
using vts::testing::TwoRoomsJson;

TEST(WorldAnalyticModelTest, RangeDensityIsTheGaussianOfTheReadings) {
  const auto world = ParseOrDie(TwoRoomsJson());
  const WorldAnalyticModel model(world, "two_rooms/analytic");
  // At (0.3, 0.5), outside the lit strip (σ = 0.02); the readings are the sensor's clean ones.
  domain::WorldSensor sensor(world);
  std::vector<float> clean(8);
  sensor.Clean(0.3, 0.5, clean.data());
  Observation o;
  o.values.assign(clean.begin(), clean.end());
  o.values[0] += 0.02f;  // one σ off on the first beam
  o.values[2] -= 0.04f;  // two σ off on the third
  const Features f = *model.Encode(o);
  StateMatrix s(1, 2);
  s << 0.3f, 0.5f;
  Eigen::VectorXf out;
  model.Density(f, s, out);
  // −(1² + 2²)/2 − 8 log 0.02
  EXPECT_NEAR(out[0], -2.5 - 8 * std::log(0.02), 1e-3);
}

TEST(WorldAnalyticModelTest, ImageDensityIsTheReplacementMixture) {
  const auto world = ParseOrDie(ImageWorldJson());
  const WorldAnalyticModel model(world, "painted/analytic");
  domain::WorldSensor sensor(world);
  std::vector<float> clean(8 * 8 * 3);
  sensor.Clean(0.5, 0.5, clean.data());
  Observation o;
  o.height = o.width = 8;
  o.channels = 3;
  o.pixels.assign(clean.begin(), clean.end());
  o.pixels[0] = 10;  // pixel 0 (green, 0 255 0): red channel 0 → 10
  const Features f = *model.Encode(o);
  StateMatrix s(1, 2);
  s << 0.5f, 0.5f;
  Eigen::VectorXf out;
  model.Density(f, s, out);
  // Every pixel: ρ/256³ + (1−ρ) Π P(v|c), ρ = 0.05, σ = 8; P(c|c) = erf(0.5/(8√2)).
  const auto phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double rho = 0.05;
  // A channel at 0 or 255 (every clean channel of this map) is a clipped tail: Φ(0.5/8).
  const double same = phi(0.5 / 8.0);
  const double off = phi((10.5) / 8.0) - phi((9.5) / 8.0);
  const double exact_pixel = std::log(rho / (256.0 * 256 * 256) + (1 - rho) * same * same * same);
  const double odd_pixel = std::log(rho / (256.0 * 256 * 256) + (1 - rho) * off * same * same);
  EXPECT_NEAR(out[0], 63 * exact_pixel + odd_pixel, 1e-2);
}

TEST(WorldAnalyticModelTest, ProposalsGatherWhereTheReadingsFitInEitherRoom) {
  const auto world = ParseOrDie(TwoRoomsJson());
  const WorldAnalyticModel model(world, "two_rooms/analytic");
  domain::WorldSensor sensor(world);
  Rng rng(4);
  // Both rooms are 0.95 m wide: (0.25, 0.75) and (1.30, 0.75) read alike on every beam that does
  // not pass the doorway, so P must propose in both (the ambiguity the world is made for).
  const Observation o = sensor.Sense(0.25, 0.75, rng);
  StateMatrix proposals;
  model.Propose(*model.Encode(o), 200, rng, proposals);
  int near_truth = 0, near_twin = 0;
  for (int i = 0; i < proposals.rows(); ++i) {
    near_truth += std::hypot(proposals(i, 0) - 0.25, proposals(i, 1) - 0.75) < 0.1;
    near_twin += std::hypot(proposals(i, 0) - 1.30, proposals(i, 1) - 0.75) < 0.1;
  }
  EXPECT_GT(near_truth + near_twin, 180);
  EXPECT_GT(near_truth, 0);
}

struct TwoRoomsAnalytic {
  static std::shared_ptr<const ObservationModel> MakeModel() {
    return std::make_shared<WorldAnalyticModel>(ParseOrDie(TwoRoomsJson()), "two_rooms/analytic");
  }
  static std::unique_ptr<const domain::Domain> MakeDomain() {
    return vts::testing::MakeWorld(TwoRoomsJson());
  }
};
struct PaintedAnalytic {
  static std::shared_ptr<const ObservationModel> MakeModel() {
    return std::make_shared<WorldAnalyticModel>(ParseOrDie(ImageWorldJson()), "painted/analytic");
  }
  static std::unique_ptr<const domain::Domain> MakeDomain() {
    return vts::testing::MakeWorld(ImageWorldJson());
  }
};

}  // namespace
}  // namespace vts::models

namespace vts::testing {
INSTANTIATE_TYPED_TEST_SUITE_P(TwoRoomsAnalytic, ObservationModelConformance,
                               models::TwoRoomsAnalytic);
INSTANTIATE_TYPED_TEST_SUITE_P(PaintedAnalytic, ObservationModelConformance,
                               models::PaintedAnalytic);
}  // namespace vts::testing
