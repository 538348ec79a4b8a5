#include "core/models/timed_observation_model.h"

namespace vts::models {
namespace {

using Clock = std::chrono::steady_clock;

std::chrono::nanoseconds& ThreadTotal() {
  thread_local std::chrono::nanoseconds total{0};
  return total;
}

// Adds the lifetime of the scope to this thread's clock.
class ScopedTiming {
 public:
  ScopedTiming() : start_(Clock::now()) {}
  ~ScopedTiming() { InferenceClock::Add(Clock::now() - start_); }
  ScopedTiming(const ScopedTiming&) = delete;
  ScopedTiming& operator=(const ScopedTiming&) = delete;

 private:
  Clock::time_point start_;
};

}  // namespace

std::chrono::nanoseconds InferenceClock::Take() {
  const std::chrono::nanoseconds t = ThreadTotal();
  ThreadTotal() = std::chrono::nanoseconds{0};
  return t;
}

void InferenceClock::Add(std::chrono::nanoseconds elapsed) { ThreadTotal() += elapsed; }

TimedObservationModel::TimedObservationModel(std::shared_ptr<const ObservationModel> inner)
    : inner_(std::move(inner)) {}

absl::StatusOr<Features> TimedObservationModel::Encode(const Observation& o) const {
  ScopedTiming timing;
  return inner_->Encode(o);
}

void TimedObservationModel::Density(const Features& features, const StateMatrix& states,
                                    Eigen::VectorXf& out) const {
  ScopedTiming timing;
  inner_->Density(features, states, out);
}

void TimedObservationModel::Propose(const Features& features, int n, Rng& rng,
                                    StateMatrix& out) const {
  ScopedTiming timing;
  inner_->Propose(features, n, rng, out);
}

void TimedObservationModel::Generate(StateRow state, Rng& rng, Features& out) const {
  ScopedTiming timing;
  inner_->Generate(state, rng, out);
}

}  // namespace vts::models
