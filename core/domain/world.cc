#include "core/domain/world.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/domain/world_geometry.h"
#include "core/util/weighted_draw.h"

namespace vts::domain {
namespace {

double LongestAction(const WorldSpec& w) {
  double longest = 0.0;
  for (const auto& a : w.actions) longest = std::max(longest, std::hypot(a[0], a[1]));
  return longest;
}

// A rectangle from Reset's TaskOverrides, inside the bounds.
absl::StatusOr<WorldRect> OverrideRect(const Region& r, const WorldRect& bounds,
                                       const std::string& what) {
  if (r.is_disc() || !(r.width > 0) || !(r.height > 0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        what, ": world regions are rectangles; give width > 0 and height > 0 (no radius)"));
  }
  WorldRect rect{r.x, r.y, static_cast<double>(r.x) + r.width, static_cast<double>(r.y) + r.height};
  // The request's floats may overshoot a bound by their rounding (0.8f + 0.2f > 1).
  const double slack = 1e-6 * std::max(bounds.width(), bounds.height());
  if (!std::isfinite(rect.x_max) || !std::isfinite(rect.y_max) ||
      rect.x_min < bounds.x_min - slack || rect.y_min < bounds.y_min - slack ||
      rect.x_max > bounds.x_max + slack || rect.y_max > bounds.y_max + slack) {
    return absl::InvalidArgumentError(absl::StrCat(what, " (", r.x, ", ", r.y, ") size ", r.width,
                                                   "x", r.height, " must lie inside the bounds"));
  }
  rect = {std::max(rect.x_min, bounds.x_min), std::max(rect.y_min, bounds.y_min),
          std::min(rect.x_max, bounds.x_max), std::min(rect.y_max, bounds.y_max)};
  return rect;
}

}  // namespace

absl::StatusOr<std::unique_ptr<World>> World::Create(std::shared_ptr<const WorldSpec> world,
                                                     const TaskOverrides& overrides) {
  if (world == nullptr) return absl::InvalidArgumentError("no world");
  if (!overrides.empty()) {
    auto task = std::make_shared<WorldSpec>(*world);
    for (size_t i = 0; i < overrides.extra_traps.size(); ++i) {
      absl::StatusOr<WorldRect> rect =
          OverrideRect(overrides.extra_traps[i], world->bounds, absl::StrCat("extra_traps[", i, "]"));
      if (!rect.ok()) return rect.status();
      task->traps.push_back({*rect, kExtraTrapReward, false});
    }
    if (overrides.goal.has_value()) {
      absl::StatusOr<WorldRect> rect = OverrideRect(*overrides.goal, world->bounds, "goal");
      if (!rect.ok()) return rect.status();
      task->goals = {WorldGoal{*rect, world->goals.front().reward}};
    }
    world = std::move(task);
  }
  std::unique_ptr<World> domain(new World(std::move(world)));
  if (domain->start_fallback_.empty()) {
    return absl::InvalidArgumentError("start: no wall-free area (outside goals, inside the bounds)");
  }
  bool reachable = false;
  for (const Eigen::Vector2f& s : domain->start_fallback_) {
    reachable = reachable || std::isfinite(domain->field_.Distance(s[0], s[1]));
  }
  if (!reachable) {
    return absl::InvalidArgumentError("goals: no goal can be reached from the start area");
  }
  return domain;
}

World::World(std::shared_ptr<const WorldSpec> world)
    : world_(std::move(world)),
      sensor_(world_),
      step_length_(LongestAction(*world_)),
      field_(*world_, step_length_) {
  const WorldSpec& w = *world_;
  spec_.name = w.name;
  spec_.state_dim = 2;
  spec_.num_actions = static_cast<int>(w.actions.size());
  spec_.action_dim = 2;
  if (w.sensor == SensorType::kRange) {
    spec_.observation_dim = static_cast<int>(w.range.angles.size());
  } else {
    spec_.image_height = spec_.image_width = w.image.pixels;
    spec_.image_channels = 3;
  }
  spec_.discount = w.discount;
  spec_.max_steps = w.max_steps;
  spec_.state_lower = Eigen::Vector2f(static_cast<float>(w.bounds.x_min),
                                      static_cast<float>(w.bounds.y_min));
  spec_.state_upper = Eigen::Vector2f(static_cast<float>(w.bounds.x_max),
                                      static_cast<float>(w.bounds.y_max));
  start_box_ = {w.bounds.x_max, w.bounds.y_max, w.bounds.x_min, w.bounds.y_min};
  for (const WorldRect& r : w.start) {
    start_box_.x_min = std::min(start_box_.x_min, std::max(r.x_min, w.bounds.x_min));
    start_box_.y_min = std::min(start_box_.y_min, std::max(r.y_min, w.bounds.y_min));
    start_box_.x_max = std::max(start_box_.x_max, std::min(r.x_max, w.bounds.x_max));
    start_box_.y_max = std::max(start_box_.y_max, std::min(r.y_max, w.bounds.y_max));
  }
  constexpr int kGrid = 100;
  for (int j = 0; j <= kGrid; ++j) {
    for (int i = 0; i <= kGrid; ++i) {
      const float x = static_cast<float>(start_box_.x_min + start_box_.width() * i / kGrid);
      const float y = static_cast<float>(start_box_.y_min + start_box_.height() * j / kGrid);
      if (IsStartPoint(x, y)) start_fallback_.emplace_back(x, y);
    }
  }
  double goal_half_diagonal = 0.0;
  for (const WorldGoal& g : w.goals) {
    goal_half_diagonal = std::max(goal_half_diagonal, 0.5 * std::hypot(g.rect.width(),
                                                                       g.rect.height()));
  }
  agreement_radius_ = std::max(step_length_, goal_half_diagonal);
}

bool World::InGoal(double x, double y) const {
  for (const WorldGoal& g : world_->goals) {
    if (g.rect.Contains(x, y)) return true;
  }
  return false;
}

bool World::IsStartPoint(double x, double y) const {
  bool in_start = false;
  for (const WorldRect& r : world_->start) in_start = in_start || r.Contains(x, y);
  return in_start && IsFreePoint(*world_, x, y) && !InGoal(x, y);
}

void World::SampleInitialStates(Rng& rng, int n, StateMatrix& out) const {
  out.resize(n, 2);
  constexpr int kMaxTries = 100000;
  for (int i = 0; i < n; ++i) {
    bool found = false;
    for (int t = 0; t < kMaxTries && !found; ++t) {
      const float x = static_cast<float>(rng.Uniform(start_box_.x_min, start_box_.x_max));
      const float y = static_cast<float>(rng.Uniform(start_box_.y_min, start_box_.y_max));
      if (IsStartPoint(x, y)) {
        out(i, 0) = x;
        out(i, 1) = y;
        found = true;
      }
    }
    if (!found) {  // a start area too thin to hit by chance: one of its grid points
      const Eigen::Vector2f& s = start_fallback_[rng.UniformInt(
          static_cast<int>(start_fallback_.size()))];
      out(i, 0) = s[0];
      out(i, 1) = s[1];
    }
  }
}

Eigen::VectorXf World::ActionVector(int action) const {
  const auto& a = world_->actions[action];
  return Eigen::Vector2f(static_cast<float>(a[0]), static_cast<float>(a[1]));
}

World::Move World::Apply(const Eigen::Vector2f& from, int action, double noise_x,
                         double noise_y) const {
  const WorldSpec& w = *world_;
  const double x = from[0], y = from[1];
  const double dx = w.actions[action][0] + noise_x, dy = w.actions[action][1] + noise_y;
  const double t = TravelFraction(w, x, y, dx, dy);
  Move m;
  m.blocked = t < 1.0;
  m.state = StoreState(w, x + t * dx, y + t * dy, from);
  const double ex = m.state[0], ey = m.state[1];
  m.reward = w.step_reward;
  for (const WorldGoal& g : w.goals) {
    if (g.rect.Contains(ex, ey)) {
      m.reward += g.reward;
      m.goal = true;
      break;
    }
  }
  bool terminal_trap = false;
  for (const WorldTrap& trap : w.traps) {
    if (!trap.rect.Contains(x, y) && trap.rect.Contains(ex, ey)) {
      m.reward += trap.reward;
      ++m.trap_entries;
      terminal_trap = terminal_trap || trap.terminal;
    }
  }
  m.ended = m.goal || terminal_trap;
  return m;
}

void World::Transition(const StateMatrix& in, int action, Rng& rng, StateMatrix& out,
                       TransitionOutcome& outcome) const {
  const int n = static_cast<int>(in.rows());
  out.resize(n, 2);
  outcome.Resize(n);
  const double sigma = world_->motion_noise;
  for (int i = 0; i < n; ++i) {
    const double nx = sigma > 0 ? rng.Normal(0.0, sigma) : 0.0;
    const double ny = sigma > 0 ? rng.Normal(0.0, sigma) : 0.0;
    const Move m = Apply(Eigen::Vector2f(in(i, 0), in(i, 1)), action, nx, ny);
    out(i, 0) = m.state[0];
    out(i, 1) = m.state[1];
    outcome.rewards[i] = static_cast<float>(m.reward);
    outcome.terminal[i] = m.ended ? 1 : 0;
  }
}

EnvStep World::Step(Eigen::Ref<Eigen::RowVectorXf> state, int action, Rng& rng) const {
  const double sigma = world_->motion_noise;
  const double nx = sigma > 0 ? rng.Normal(0.0, sigma) : 0.0;
  const double ny = sigma > 0 ? rng.Normal(0.0, sigma) : 0.0;
  const Move m = Apply(Eigen::Vector2f(state[0], state[1]), action, nx, ny);
  state[0] = m.state[0];
  state[1] = m.state[1];
  return EnvStep{m.reward, m.goal, m.blocked, m.ended, m.trap_entries};
}

Observation World::Sense(StateRow state, Rng& rng) const {
  return sensor_.Sense(state[0], state[1], rng);
}

double World::RolloutValue(const ParticleSet& belief, Rng& rng) const {
  // "Uncertainty collapses now" (as Floor's): a particle drawn by weight stands for the truth and
  // walks the geodesic to its goal; the goal's reward counts in proportion to the belief's
  // agreement with it (the weight within agreement_radius_ of it, less the weight beyond).
  const int pick = SampleByWeight(belief.weights, rng);
  const double px = belief.states(pick, 0), py = belief.states(pick, 1);
  int goal = -1;
  const double distance = field_.Distance(px, py, &goal);
  const double gamma = world_->discount;
  if (!std::isfinite(distance)) {
    return world_->step_reward * (1.0 - std::pow(gamma, world_->max_steps)) / (1.0 - gamma);
  }
  double near = 0.0;
  const double r2 = agreement_radius_ * agreement_radius_;
  for (int i = 0; i < belief.size(); ++i) {
    const double dx = belief.states(i, 0) - px, dy = belief.states(i, 1) - py;
    if (dx * dx + dy * dy <= r2) near += belief.weights[i];
  }
  const double steps = std::ceil(distance / step_length_);
  return CollapsedRolloutValue(steps, gamma, near - (1.0 - near), world_->goals[goal].reward,
                               world_->step_reward);
}

bool World::IsTerminal(StateRow state) const { return InGoal(state[0], state[1]); }

absl::Status World::ValidateObservation(const Observation& o) const {
  return sensor_.Validate(o);
}

int World::GreedyAction(const ParticleSet& belief) const {
  // Certainty equivalence: the belief's mean (or the particle nearest it when the mean lies in a
  // wall) stands for the truth; the noise-free move that leaves it nearest a goal wins.
  const Eigen::RowVectorXf mean = belief.Mean();
  Eigen::Vector2f from(mean[0], mean[1]);
  if (!IsFreePoint(*world_, from[0], from[1])) {
    int nearest = 0;
    float best = std::numeric_limits<float>::infinity();
    for (int i = 0; i < belief.size(); ++i) {
      const float d = (belief.states.row(i) - mean).squaredNorm();
      if (d < best) {
        best = d;
        nearest = i;
      }
    }
    from = Eigen::Vector2f(belief.states(nearest, 0), belief.states(nearest, 1));
  }
  int best_action = 0;
  double best_score = std::numeric_limits<double>::infinity();
  for (int a = 0; a < spec_.num_actions; ++a) {
    const Move m = Apply(from, a, 0.0, 0.0);
    double score = m.goal ? -std::numeric_limits<double>::max()
                          : field_.Distance(m.state[0], m.state[1]);
    for (const WorldTrap& trap : world_->traps) {
      if (!trap.rect.Contains(from[0], from[1]) && trap.rect.Contains(m.state[0], m.state[1])) {
        score += field_.TrapPenalty(trap);
      }
    }
    if (score < best_score) {
      best_score = score;
      best_action = a;
    }
  }
  return best_action;
}

void World::Roughen(StateMatrix& states, int count, double sigma, Rng& rng) const {
  const WorldRect& b = world_->bounds;
  for (int i = 0; i < count; ++i) {
    for (int attempt = 0; attempt < 4; ++attempt) {
      const double x = std::clamp(states(i, 0) + sigma * rng.Normal(), b.x_min, b.x_max);
      const double y = std::clamp(states(i, 1) + sigma * rng.Normal(), b.y_min, b.y_max);
      const float fx = static_cast<float>(x), fy = static_cast<float>(y);
      if (IsFreePoint(*world_, fx, fy)) {
        states(i, 0) = fx;
        states(i, 1) = fy;
        break;
      }
    }
  }
}

}  // namespace vts::domain
