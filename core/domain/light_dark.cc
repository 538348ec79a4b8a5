// File: light_dark.cc
// LightDark dynamics, rewards, sensor noise and the planner's heuristics. Collision rule (decision):
// a move is blocked when its end point s' is outside the arena or inside solid wall; the segment
// s→s' is not tested, so a diagonal move may clip a pocket's corner, exactly as an end-point test
// of the reference does. Pocket edges and the line y = 0.25 count as free.
#include "core/domain/light_dark.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/domain/compass.h"

namespace vts::domain {
namespace {

constexpr double kPi = 3.14159265358979323846;

int CompassIndex(int sx, int sy) {
  for (int a = 0; a < 8; ++a) {
    if (kCompass[a][0] == sx && kCompass[a][1] == sy) return a;
  }
  return 6;  // (0, 0) does not occur; south is the harmless default next to the goal
}

std::vector<Rect> AllTraps(const LightDarkTask& task) {
  std::vector<Rect> traps;
  for (const Hallway::Pocket& p : Hallway::kPockets) {
    if (p.kind == Hallway::PocketKind::kTrap) {
      traps.push_back(Rect{p.x0, 0.0f, p.x1 - p.x0, Hallway::kBand});
    }
  }
  traps.insert(traps.end(), task.extra_traps.begin(), task.extra_traps.end());
  return traps;
}

}  // namespace

std::vector<Rect> LightDarkTask::SampleSpuriousTraps(Rng& rng) {
  std::vector<Rect> traps(2);
  traps[0] = Rect{static_cast<float>(rng.Uniform(0.0, 4.0)),
                  static_cast<float>(rng.Uniform(0.5, 0.75)), 0.5f, 0.5f};
  traps[1] = Rect{static_cast<float>(rng.Uniform(4.5, 8.0)),
                  static_cast<float>(rng.Uniform(0.5, 0.75)), 0.5f, 0.5f};
  return traps;
}

LightDark::LightDark(LightDarkTask task)
    : task_(std::move(task)),
      traps_(AllTraps(task_)),
      detours_(Hallway::kLength, Hallway::kWidth, task_.goal, traps_, &Hallway::IsFree) {
  spec_.name = "lightdark";
  spec_.state_dim = 3;
  spec_.num_actions = 8;
  spec_.action_dim = 2;
  spec_.observation_dim = 0;
  spec_.image_height = kImageSize;
  spec_.image_width = kImageSize;
  spec_.image_channels = 3;
  spec_.discount = 0.99;
  spec_.max_steps = 200;
  spec_.state_lower = Eigen::Vector3f(0.0f, 0.0f, 0.0f);
  spec_.state_upper =
      Eigen::Vector3f(Hallway::kLength, Hallway::kWidth, static_cast<float>(2.0 * kPi));
  for (int a = 0; a < 8; ++a) {
    actions_[a] = {kStep * kCompass[a][0], kStep * kCompass[a][1]};
  }
}

float LightDark::HeadingOf(int action) { return static_cast<float>(action * kPi / 4.0); }

void LightDark::SampleInitialStates(Rng& rng, int n, StateMatrix& out) const {
  out.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    float x;
    do {
      x = static_cast<float>(rng.Uniform(0.0, Hallway::kLength));
    } while (Hallway::OverPocket(x));
    out(i, 0) = x;
    out(i, 1) = static_cast<float>(rng.Uniform(Hallway::kBand, 0.5));
    out(i, 2) = HeadingOf(rng.UniformInt(8));
  }
}

void LightDark::SampleFreeStates(Rng& rng, int n, StateMatrix& out) const {
  out.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    float x, y;
    do {
      x = static_cast<float>(rng.Uniform(0.0, Hallway::kLength));
      y = static_cast<float>(rng.Uniform(0.0, Hallway::kWidth));
    } while (!Hallway::IsFree(x, y));
    out(i, 0) = x;
    out(i, 1) = y;
    out(i, 2) = HeadingOf(rng.UniformInt(8));
  }
}

Eigen::VectorXf LightDark::ActionVector(int action) const {
  return Eigen::Vector2f(actions_[action][0], actions_[action][1]);
}

LightDark::Move LightDark::Apply(float x, float y, float theta, int action) const {
  const float nx = x + actions_[action][0];
  const float ny = y + actions_[action][1];
  Move m{x, y, theta, 0.0, false, false, 0};
  // Every step whose proposed s' lies in a trap costs, whether or not the agent was already in it.
  for (const Rect& trap : traps_) {
    if (trap.Contains(nx, ny)) {
      m.reward -= 100.0;
      ++m.trap_entries;
    }
  }
  const bool in_arena = nx >= 0.0f && nx <= Hallway::kLength && ny >= 0.0f && ny <= Hallway::kWidth;
  if (in_arena && task_.goal.Contains(nx, ny)) {
    m.goal = true;
    m.reward += 100.0;
  } else if (Collides(nx, ny)) {
    m.blocked = true;
    return m;
  }
  m.x = nx;
  m.y = ny;
  m.theta = HeadingOf(action);
  return m;
}

void LightDark::Transition(const StateMatrix& in, int action, Rng&, StateMatrix& out,
                           TransitionOutcome& outcome) const {
  const int n = static_cast<int>(in.rows());
  out.resize(n, 3);
  outcome.Resize(n);
  for (int i = 0; i < n; ++i) {
    const Move m = Apply(in(i, 0), in(i, 1), in(i, 2), action);
    out(i, 0) = m.x;
    out(i, 1) = m.y;
    out(i, 2) = m.theta;
    // Shaping: -1 for every particle-step that earns neither the goal nor a trap penalty.
    outcome.rewards[i] = static_cast<float>(m.reward != 0.0 ? m.reward : -1.0);
    outcome.terminal[i] = m.goal ? 1 : 0;
  }
}

EnvStep LightDark::Step(Eigen::Ref<Eigen::RowVectorXf> state, int action, Rng&) const {
  const Move m = Apply(state[0], state[1], state[2], action);
  state[0] = m.x;
  state[1] = m.y;
  state[2] = m.theta;
  return EnvStep{m.reward, m.goal, m.blocked, m.goal, m.trap_entries};
}

Observation LightDark::RenderClean(StateRow state) const {
  Observation o;
  o.height = o.width = kImageSize;
  o.channels = 3;
  o.pixels.resize(static_cast<size_t>(kImageSize) * kImageSize * 3);
  renderer_.Render(state[0], state[1], state[2], o.pixels.data());
  return o;
}

void LightDark::ApplySaltPepper(Observation& o, float fraction, Rng& rng) {
  // An exact count of distinct positions (partial Fisher-Yates), so every dark image is equally bad.
  const int positions = o.height * o.width;
  const int count = static_cast<int>(std::lround(fraction * positions));
  std::vector<int> index(positions);
  std::iota(index.begin(), index.end(), 0);
  for (int k = 0; k < count; ++k) {
    std::swap(index[k], index[k + rng.UniformInt(positions - k)]);
    const uint8_t value = k < count / 2 ? 255 : 0;
    std::fill_n(o.pixels.begin() + static_cast<size_t>(index[k]) * o.channels, o.channels, value);
  }
}

void LightDark::ApplyOcclusion(Observation& o, int square, Rng& rng) {
  const int r0 = rng.UniformInt(o.height - square + 1);
  const int c0 = rng.UniformInt(o.width - square + 1);
  for (int r = r0; r < r0 + square; ++r) {
    auto row = o.pixels.begin() + (static_cast<size_t>(r) * o.width + c0) * o.channels;
    std::fill_n(row, static_cast<size_t>(square) * o.channels, uint8_t{0});
  }
}

void LightDark::ApplyNoise(Observation& o, Rng& rng) const {
  if (task_.noise == ImageNoise::kOcclusion) {
    ApplyOcclusion(o, kOcclusionSize, rng);
  } else {
    ApplySaltPepper(o, kNoiseFraction, rng);
  }
}

Observation LightDark::Sense(StateRow state, Rng& rng) const {
  Observation o = RenderClean(state);
  if (IsDark(state[1])) ApplyNoise(o, rng);
  return o;
}

void LightDark::Roughen(StateMatrix& states, int count, double sigma, Rng& rng) const {
  constexpr int kRoughenTries = 8;
  for (int i = 0; i < count; ++i) {
    for (int t = 0; t < kRoughenTries; ++t) {
      const float x = states(i, 0) + static_cast<float>(sigma * rng.Normal());
      const float y = states(i, 1) + static_cast<float>(sigma * rng.Normal());
      if (Hallway::IsFree(x, y) && !task_.goal.Contains(x, y)) {
        states(i, 0) = x;
        states(i, 1) = y;
        break;
      }
    }
  }
}

double LightDark::ClimbTrapCost(float px, float py, int up) const {
  // The climb is blind (the robot is in the dark), so a particle whose column runs into one of the
  // task's extra traps pays for every step that ends inside it, discounted as in the tree. Without
  // this the leaf below a trap promised a free climb while the tree charged every real move north,
  // and the search preferred waiting in the dark to any move towards the light.
  double cost = 0.0;
  for (const Rect& trap : task_.extra_traps) {
    if (px < trap.x || px > trap.x + trap.width) continue;
    double discount = 1.0;
    for (int j = 1; j <= up; ++j, discount *= spec_.discount) {
      const float y = py + static_cast<float>(j) * kStep;
      if (y >= trap.y && y <= trap.y + trap.height) cost += 100.0 * discount;
    }
  }
  return cost;
}

double LightDark::RolloutValue(const ParticleSet& belief, Rng& rng) const {
  (void)rng;  // the value is an expectation over every particle, not one draw
  // "Uncertainty collapses now", averaged over the belief: each particle in turn stands for the
  // truth and walks to the goal; the goal reward counts in proportion to how much of the belief
  // agrees with it. Averaging (instead of drawing one particle by weight) removes most of the leaf
  // noise that made the search wander between near-equal actions.
  const int n = belief.size();
  const Rect& g = task_.goal;
  const bool pocket_goal = g.y + g.height <= Hallway::kBand + 1e-4f;
  // Particles sorted by x with prefix sums of weight: the agreeing weight of each particle is two
  // binary searches (O(n log n) per leaf instead of O(n²)).
  thread_local std::vector<std::pair<float, double>> by_x;
  thread_local std::vector<double> prefix;
  by_x.resize(n);
  for (int i = 0; i < n; ++i) by_x[i] = {belief.states(i, 0), belief.weights[i]};
  std::sort(by_x.begin(), by_x.end());
  prefix.assign(n + 1, 0.0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + by_x[i].second;
  const auto weight_within = [&](float px) {
    const auto lo = std::lower_bound(by_x.begin(), by_x.end(), px - kAgreementRadius,
                                     [](const auto& e, float v) { return e.first < v; });
    const auto hi = std::upper_bound(by_x.begin(), by_x.end(), px + kAgreementRadius,
                                     [](float v, const auto& e) { return v < e.first; });
    return prefix[hi - by_x.begin()] - prefix[lo - by_x.begin()];
  };
  double value = 0.0;
  for (int p = 0; p < n; ++p) {
    const float w = belief.weights[p];
    if (w <= 0.0f) continue;
    const float px = belief.states(p, 0), py = belief.states(p, 1);
    // Steps to the goal rectangle: a diagonal move covers kStep on both axes, so the count is the
    // Chebyshev distance (not the Euclidean one) over kStep.
    const float gap_x = std::max({g.x - px, 0.0f, px - (g.x + g.width)});
    const float gap_y = std::max({g.y - py, 0.0f, py - (g.y + g.height)});
    const double steps =
        std::ceil((std::max(gap_x, gap_y) + detours_.ExtraDistance(px, py)) / kStep - 1e-4);
    // Agreement in x only: an error in y is harmless at the pocket (walking south is blocked by its
    // back wall, or stops short and keeps going), an x error of more than about half the pocket's
    // width makes the same walk miss the pocket.
    const double near = weight_within(px);
    double v = CollapsedRolloutValue(steps, spec_.discount, near - (1.0 - near));
    if (pocket_goal && IsDark(py)) {
      // Or localize first: walk north into the light (where images are clean), then to the
      // pocket, trusting the belief to kLightAgreement once there. Without this option the leaf
      // values never reward the detour that information gathering needs.
      const double up = std::ceil((kDarkY - py) / kStep + 1e-4);
      const double top = py + up * kStep;
      const double down = std::ceil((top - (g.y + g.height)) / kStep - 1e-4);
      const double light_steps =
          std::max(up + down, std::ceil(gap_x / kStep - 1e-4)) +
          std::ceil(detours_.ExtraDistance(px, static_cast<float>(top)) / kStep - 1e-4);
      v = std::max(v, CollapsedRolloutValue(light_steps, spec_.discount, kLightAgreement) -
                          ClimbTrapCost(px, py, static_cast<int>(up)));
    }
    value += w * v;
  }
  const double total = prefix[n];
  return total > 0.0 ? value / total : value;
}

bool LightDark::IsTerminal(StateRow state) const { return task_.goal.Contains(state[0], state[1]); }

absl::Status LightDark::ValidateObservation(const Observation& o) const {
  if (!o.is_image()) {
    return absl::InvalidArgumentError(absl::StrCat("observation is a vector of ", o.values.size(),
                                                   " values; Light-Dark expects a 32x32x3 image"));
  }
  if (o.height != kImageSize || o.width != kImageSize || o.channels != 3) {
    return absl::InvalidArgumentError(absl::StrCat("observation image is ", o.height, "x", o.width,
                                                   "x", o.channels,
                                                   "; Light-Dark expects 32x32x3 (RGB8)"));
  }
  if (o.pixels.size() != static_cast<size_t>(kImageSize) * kImageSize * 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "observation image has ", o.pixels.size(), " bytes; a 32x32x3 image needs 3072"));
  }
  return absl::OkStatus();
}

int LightDark::GreedyAction(const ParticleSet& belief) const {
  const Eigen::RowVectorXf mean = belief.Mean();
  const Rect& g = task_.goal;
  const float dx = g.cx() - mean[0], dy = g.cy() - mean[1];
  if (g.y + g.height <= Hallway::kBand + 1e-4f) {
    // A goal in the wall band: line up in the corridor (y in [0.3, 0.5]), then walk south into it.
    if (std::fabs(dx) > 0.5f * g.width - 0.1f) {
      const int sx = dx > 0 ? 1 : -1;
      const int sy = mean[1] < 0.3f ? 1 : (mean[1] > 0.5f ? -1 : 0);
      return CompassIndex(sx, sy);
    }
    return CompassIndex(0, -1);
  }
  return BestAlignedAction(dx, dy);
}

double LightDark::BeliefError(StateRow belief_mean, StateRow true_state) const {
  return std::hypot(belief_mean[0] - true_state[0], belief_mean[1] - true_state[1]);
}

}  // namespace vts::domain
