#include "core/domain/floor_positioning.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/domain/compass.h"
#include "core/util/weighted_draw.h"

namespace vts::domain {

FloorPositioning::FloorPositioning(FloorTask task) : task_(std::move(task)) {
  traps_ = {Disc{0.0f, 0.25f, kRadius}, Disc{2.0f, 0.75f, kRadius}};
  traps_.insert(traps_.end(), task_.extra_traps.begin(), task_.extra_traps.end());
  spec_.name = "floor";
  spec_.state_dim = 2;
  spec_.num_actions = 8;
  spec_.action_dim = 2;
  spec_.observation_dim = 4;
  spec_.discount = 0.99;
  spec_.max_steps = 200;
  spec_.state_lower = Eigen::Vector2f(0.0f, 0.0f);
  spec_.state_upper = Eigen::Vector2f(kWidth, kHeight);
}

void FloorPositioning::SampleInitialStates(Rng& rng, int n, StateMatrix& out) const {
  out.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    out(i, 0) = static_cast<float>(rng.Uniform(0.8, 1.2));
    const double y = rng.Uniform(0.1, 0.4);
    out(i, 1) = static_cast<float>(y + (rng.Bernoulli(0.5) ? 0.5 : 0.0));
  }
}

bool FloorPositioning::Mirror(Eigen::Ref<StateMatrix> states) const {
  for (Eigen::Index i = 0; i < states.rows(); ++i) {
    states(i, 1) += IsUpperFloor(states(i, 1)) ? -kMiddleWall : kMiddleWall;
  }
  return true;
}

Eigen::VectorXf FloorPositioning::ActionVector(int action) const {
  return Eigen::Vector2f(static_cast<float>(kStep * kCompass[action][0]),
                         static_cast<float>(kStep * kCompass[action][1]));
}

bool FloorPositioning::InWallBand(float y) {
  return y <= 0.1f || (y >= 0.4f && y <= 0.6f) || y >= 0.9f;
}

namespace {

// The reference's crossing rule: from on or before the wall to strictly beyond it, either way.
bool Crosses(double from, double to, double wall) {
  return (from <= wall && to > wall) || (from >= wall && to < wall);
}

bool InBand(const FloorPositioning::ShortWall& w, double y) { return w.y_lo < y && y < w.y_hi; }

}  // namespace

bool FloorPositioning::Collides(double x, double y, double nx, double ny) {
  if (nx < 0.0 || nx > kWidth || ny < 0.0 || ny > kHeight) return true;
  if (Crosses(y, ny, kMiddleWall)) return true;
  for (const ShortWall& w : kShortWalls) {
    if (Crosses(x, nx, w.x) && (InBand(w, y) || InBand(w, ny))) return true;
  }
  return false;
}

std::array<float, 4> FloorPositioning::WallDistances(double x, double y) {
  double left = x, right = kWidth - x;
  for (const ShortWall& w : kShortWalls) {
    if (!InBand(w, y)) continue;
    if (w.x < x) left = std::min(left, x - w.x);
    if (x < w.x) right = std::min(right, w.x - x);
  }
  // The middle wall spans the open interval between the side walls.
  const bool under_middle_wall = 0.0 < x && x < kWidth;
  const double down = under_middle_wall && y > kMiddleWall ? y - kMiddleWall : y;
  const double up = under_middle_wall && y < kMiddleWall ? kMiddleWall - y : kHeight - y;
  return {static_cast<float>(left), static_cast<float>(down), static_cast<float>(right),
          static_cast<float>(up)};
}

FloorPositioning::Move FloorPositioning::Apply(float x, float y, int action) const {
  const double nx = x + kStep * kCompass[action][0];
  const double ny = y + kStep * kCompass[action][1];
  Move m{x, y, 0.0, false, false, 0};
  for (const Disc& trap : traps_) {
    if (!InDisc(trap, x, y) && InDisc(trap, nx, ny)) {
      m.reward -= 100.0;
      ++m.trap_entries;
    }
  }
  const bool goal = InDisc(GoalFor(y), nx, ny);
  if (goal) {
    m.goal = true;
    m.reward += 100.0;
  }
  if (!goal && Collides(x, y, nx, ny)) {
    m.blocked = true;
  } else {
    m.x = static_cast<float>(nx);
    m.y = static_cast<float>(ny);
  }
  return m;
}

void FloorPositioning::Transition(const StateMatrix& in, int action, Rng&, StateMatrix& out,
                                  TransitionOutcome& outcome) const {
  const int n = static_cast<int>(in.rows());
  out.resize(n, 2);
  outcome.Resize(n);
  for (int i = 0; i < n; ++i) {
    const Move m = Apply(in(i, 0), in(i, 1), action);
    out(i, 0) = m.x;
    out(i, 1) = m.y;
    // Shaping: -1 for every particle-step that earns neither the goal nor a trap penalty.
    outcome.rewards[i] = static_cast<float>(m.reward != 0.0 ? m.reward : -1.0);
    outcome.terminal[i] = m.goal ? 1 : 0;
  }
}

EnvStep FloorPositioning::Step(Eigen::Ref<Eigen::RowVectorXf> state, int action, Rng&) const {
  const Move m = Apply(state[0], state[1], action);
  state[0] = m.x;
  state[1] = m.y;
  return EnvStep{m.reward, m.goal, m.blocked, m.goal, m.trap_entries};
}

Observation FloorPositioning::Sense(StateRow state, Rng& rng) const {
  const std::array<float, 4> d = WallDistances(state[0], state[1]);
  Observation o;
  o.values.resize(4);
  for (int k = 0; k < 4; ++k) o.values[k] = d[k] + static_cast<float>(rng.Normal(0.0, kSensorNoise));
  return o;
}

double FloorPositioning::RolloutValue(const ParticleSet& belief, Rng& rng) const {
  // "Uncertainty collapses now": one particle, drawn by weight, stands for the truth; walk straight
  // to its goal, and the goal reward counts in proportion to how much of the belief agrees.
  const int pick = SampleByWeight(belief.weights, rng);
  const float px = belief.states(pick, 0), py = belief.states(pick, 1);
  const bool upper = IsUpperFloor(py);
  const Disc& goal = GoalFor(py);
  const double distance = std::hypot(goal.x - px, goal.y - py);
  const double steps = std::ceil(std::max(0.0, distance - goal.radius) / kStep);
  double same_floor = 0.0;
  for (int i = 0; i < belief.size(); ++i) {
    if (IsUpperFloor(belief.states(i, 1)) == upper) same_floor += belief.weights[i];
  }
  const double agreement = same_floor - (1.0 - same_floor);
  return CollapsedRolloutValue(steps, spec_.discount, agreement);
}

bool FloorPositioning::IsTerminal(StateRow state) const {
  return InDisc(GoalFor(state[1]), state[0], state[1]);
}

absl::Status FloorPositioning::ValidateObservation(const Observation& o) const {
  if (o.is_image()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "observation is a ", o.height, "x", o.width, " image; Floor Positioning expects 4 values"));
  }
  if (o.values.size() != 4) {
    return absl::InvalidArgumentError(absl::StrCat("observation has ", o.values.size(),
                                                   " values, Floor Positioning expects 4"));
  }
  for (size_t k = 0; k < o.values.size(); ++k) {
    if (!std::isfinite(o.values[k])) {
      return absl::InvalidArgumentError(
          absl::StrCat("observation value ", k, " is not finite (", o.values[k], ")"));
    }
    if (std::fabs(o.values[k]) > kObservationLimit) {
      return absl::InvalidArgumentError(
          absl::StrCat("observation value ", k, " is ", o.values[k], "; a wall distance lies in [-",
                       kObservationLimit, ", ", kObservationLimit, "]"));
    }
  }
  return absl::OkStatus();
}

int FloorPositioning::GreedyAction(const ParticleSet& belief) const {
  double upper_weight = 0.0;
  for (int i = 0; i < belief.size(); ++i) {
    if (IsUpperFloor(belief.states(i, 1))) upper_weight += belief.weights[i];
  }
  const Disc& goal = task_.goals[upper_weight > 0.5 ? 1 : 0];
  const Eigen::RowVectorXf mean = belief.Mean();
  const float dx = goal.x - mean[0], dy = goal.y - mean[1];
  return BestAlignedAction(dx, dy);
}

}  // namespace vts::domain
