// File: light_dark.h
// 3D Light-Dark (VTS paper §5.2; docs/method.md §3): a robot in an 8.5×1.5 m hallway must walk
// into the goal pocket cut into the south wall band, avoiding two trap pockets, from first-person
// 32×32 RGB images. South of y = 0.75 it is "dark": the images are corrupted (salt-and-pepper, or
// an occluding square in the occlusion variant), so the agent must first localize in the light.
// State (x, y, θ): θ is known to the agent but stored per particle and moved by the transition.
// 8 compass moves of 0.2 per axis; after a move θ is the move direction; blocked moves change nothing.
#pragma once

#include <array>
#include <vector>

#include "core/domain/detour_field.h"
#include "core/domain/domain.h"
#include "core/domain/hallway_renderer.h"
#include "core/domain/rect.h"

namespace vts::domain {

// How the sensor corrupts images taken in the dark region (y <= kDarkY).
enum class ImageNoise {
  kSaltPepper,  // 40% of the 1024 pixel positions: half white, half black (the default task)
  kOcclusion,   // one black 15×15 square at a uniformly random position (the occlusion variant)
};

// Task overrides. extra_traps and goal change rewards only (the images still show the fixed
// pockets), so the same trained models apply; `noise` selects the sensor variant of the test.
struct LightDarkTask {
  std::vector<Rect> extra_traps;           // additional -100 regions (spurious traps)
  Rect goal{4.0f, 0.0f, 0.5f, 0.25f};      // the goal pocket
  ImageNoise noise = ImageNoise::kSaltPepper;

  // The spurious-traps variant: two 0.5×0.5 squares, lower-left corners x ~ U[0,4), y ~ U[0.5,0.75)
  // and x ~ U[4.5,8), y ~ U[0.5,0.75); drawn per episode.
  static std::vector<Rect> SampleSpuriousTraps(Rng& rng);
};

class LightDark final : public Domain {
 public:
  static constexpr float kStep = 0.2f;
  static constexpr float kDarkY = 0.75f;           // y <= kDarkY is dark
  static constexpr float kNoiseFraction = 0.4f;    // of the pixel positions, in the dark
  static constexpr int kOcclusionSize = 15;
  static constexpr int kImageSize = 32;
  // Rollout agreement: particles within this x-distance of the one taken for the truth agree.
  static constexpr float kAgreementRadius = 0.25f;
  // Rollout: the agreement trusted after a detour north into the light (a dark particle's leaf value
  // is the better of walking now and localizing first; 0.8, 0.9 and 1.0 gave 100, 99 and 99 % on
  // the seeded 100-episode evaluation of the first bundle, lightdark/v1, since replaced).
  static constexpr double kLightAgreement = 0.8;

  explicit LightDark(LightDarkTask task = {});

  const DomainSpec& spec() const override { return spec_; }
  void SampleInitialStates(Rng& rng, int n, StateMatrix& out) const override;
  Eigen::VectorXf ActionVector(int action) const override;
  void Transition(const StateMatrix& in, int action, Rng&, StateMatrix& out,
                  TransitionOutcome& outcome) const override;
  EnvStep Step(Eigen::Ref<Eigen::RowVectorXf> state, int action, Rng&) const override;
  Observation Sense(StateRow state, Rng& rng) const override;
  double RolloutValue(const ParticleSet& belief, Rng& rng) const override;
  bool IsTerminal(StateRow state) const override;
  absl::Status ValidateObservation(const Observation& observation) const override;
  int GreedyAction(const ParticleSet& belief) const override;
  // (x, y) only, the heading is known; a draw that lands in solid wall or in the goal (a state the
  // going episode contradicts) is redrawn, up to kRoughenTries times, else the particle stays.
  void Roughen(StateMatrix& states, int count, double sigma, Rng& rng) const override;
  // (x, y) only: the heading is known to the agent.
  double BeliefError(StateRow belief_mean, StateRow true_state) const override;

  // The noise-free image from `state` (RGB8 32×32×3).
  Observation RenderClean(StateRow state) const;
  // Corrupts `o` in place as the dark-region sensor does, with this task's noise variant.
  void ApplyNoise(Observation& o, Rng& rng) const;
  static void ApplySaltPepper(Observation& o, float fraction, Rng& rng);
  static void ApplyOcclusion(Observation& o, int square, Rng& rng);

  // Uniform over the free space (corridor and pockets), θ uniform over the 8 headings: the
  // training-data distribution for the learned models.
  void SampleFreeStates(Rng& rng, int n, StateMatrix& out) const;

  static bool IsDark(float y) { return y <= kDarkY; }
  // True when a move ending at (nx, ny) is blocked: outside the arena or inside solid wall.
  static bool Collides(float nx, float ny) { return !Hallway::IsFree(nx, ny); }
  static float HeadingOf(int action);

  const LightDarkTask& task() const { return task_; }
  const std::vector<Rect>& traps() const { return traps_; }
  const HallwayRenderer& renderer() const { return renderer_; }

 private:
  struct Move {
    float x, y, theta;
    double reward;  // environment reward: +100 goal, -100 per trap containing s'
    bool goal, blocked;
    int trap_entries;
  };
  Move Apply(float x, float y, float theta, int action) const;
  // Trap reward lost on a straight climb of `up` steps north from (px, py) through the extra traps.
  double ClimbTrapCost(float px, float py, int up) const;

  LightDarkTask task_;
  std::vector<Rect> traps_;  // the two trap pockets followed by task_.extra_traps
  DomainSpec spec_;
  std::array<std::array<float, 2>, 8> actions_;
  HallwayRenderer renderer_;
  DetourField detours_;  // around traps_, to task_.goal
};

}  // namespace vts::domain
