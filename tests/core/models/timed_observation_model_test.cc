#include "core/models/timed_observation_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>

#include "core/models/floor_oracle_model.h"
#include "tests/testing/observation_model_conformance.h"
#include "tests/testing/status_matchers.h"

namespace vts::models {
namespace {

using vts::testing::IsOk;

// A model whose every call takes at least `pause`, to make the clock's sums checkable.
class SlowModel final : public ObservationModel {
 public:
  explicit SlowModel(std::chrono::milliseconds pause) : pause_(pause) {}
  const ObservationModelSpecs& specs() const override { return inner_.specs(); }
  absl::StatusOr<Features> Encode(const Observation& o) const override {
    std::this_thread::sleep_for(pause_);
    return inner_.Encode(o);
  }
  void Density(const Features& f, const StateMatrix& s, Eigen::VectorXf& out) const override {
    std::this_thread::sleep_for(pause_);
    inner_.Density(f, s, out);
  }
  void Propose(const Features& f, int n, Rng& rng, StateMatrix& out) const override {
    std::this_thread::sleep_for(pause_);
    inner_.Propose(f, n, rng, out);
  }
  void Generate(StateRow s, Rng& rng, Features& out) const override {
    std::this_thread::sleep_for(pause_);
    inner_.Generate(s, rng, out);
  }

 private:
  std::chrono::milliseconds pause_;
  FloorOracleModel inner_;
};

TEST(TimedObservationModelTest, ForwardsEveryCallUnchanged) {
  auto inner = std::make_shared<FloorOracleModel>();
  TimedObservationModel timed(inner);
  EXPECT_EQ(timed.specs().name, inner->specs().name);
  const Observation o = Observation::FromValues({0.3f, 0.2f, 1.5f, 0.1f});
  auto a = inner->Encode(o);
  auto b = timed.Encode(o);
  ASSERT_THAT(a.status(), IsOk());
  ASSERT_THAT(b.status(), IsOk());
  EXPECT_EQ(*a, *b);

  StateMatrix states(3, 2);
  states << 0.3f, 0.2f, 1.0f, 0.5f, 1.9f, 0.9f;
  Eigen::VectorXf da, db;
  inner->Density(*a, states, da);
  timed.Density(*a, states, db);
  EXPECT_EQ(da, db);

  Rng ra(4), rb(4);
  StateMatrix pa, pb;
  inner->Propose(*a, 20, ra, pa);
  timed.Propose(*a, 20, rb, pb);
  EXPECT_EQ(pa, pb);
  Features ga, gb;
  inner->Generate(states.row(1), ra, ga);
  timed.Generate(states.row(1), rb, gb);
  EXPECT_EQ(ga, gb);
  // Errors pass through as well.
  EXPECT_FALSE(timed.Encode(Observation::FromValues({1.0f})).ok());
}

TEST(TimedObservationModelTest, ClockSumsThisThreadsCallsAndTakeRestarts) {
  TimedObservationModel timed(std::make_shared<SlowModel>(std::chrono::milliseconds(5)));
  InferenceClock::Take();
  const Observation o = Observation::FromValues({0.3f, 0.2f, 1.5f, 0.1f});
  auto f = timed.Encode(o);
  ASSERT_THAT(f.status(), IsOk());
  StateMatrix states(1, 2);
  states << 0.3f, 0.2f;
  Eigen::VectorXf scores;
  timed.Density(*f, states, scores);
  // A call on another thread counts there, not here.
  std::chrono::nanoseconds other{0};
  std::thread([&] {
    timed.Density(*f, states, scores);
    other = InferenceClock::Take();
  }).join();
  EXPECT_GE(other, std::chrono::milliseconds(5));
  const std::chrono::nanoseconds mine = InferenceClock::Take();
  EXPECT_GE(mine, std::chrono::milliseconds(10));
  EXPECT_LT(mine, std::chrono::seconds(5));
  EXPECT_EQ(InferenceClock::Take(), std::chrono::nanoseconds{0});
}

}  // namespace
}  // namespace vts::models

namespace vts::testing {
struct TimedFloorOracleCase {
  static std::shared_ptr<const models::ObservationModel> MakeModel() {
    return std::make_shared<models::TimedObservationModel>(
        std::make_shared<models::FloorOracleModel>());
  }
  static std::unique_ptr<const domain::Domain> MakeDomain() {
    return std::make_unique<domain::FloorPositioning>();
  }
};
INSTANTIATE_TYPED_TEST_SUITE_P(TimedFloorOracle, ObservationModelConformance, TimedFloorOracleCase);
}  // namespace vts::testing
