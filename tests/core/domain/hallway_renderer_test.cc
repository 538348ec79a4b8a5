// File: hallway_renderer_test.cc
// The hallway renderer and the Light-Dark sensor: deterministic images, places along the hallway
// that look different, salt-and-pepper statistics (40% of positions, half white, none in the
// light) and the occlusion square.
#include "core/domain/hallway_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/domain/light_dark.h"

namespace vts::domain {
namespace {

constexpr float kPi = 3.14159265f;
constexpr int kPixels = 32 * 32;

double MeanAbsDiff(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += std::abs(int{a[i]} - int{b[i]});
  return sum / static_cast<double>(a.size());
}

Observation Gray(uint8_t value) {
  Observation o;
  o.height = o.width = 32;
  o.channels = 3;
  o.pixels.assign(kPixels * 3, value);
  return o;
}

bool PixelIs(const Observation& o, int p, uint8_t v) {
  return o.pixels[3 * p] == v && o.pixels[3 * p + 1] == v && o.pixels[3 * p + 2] == v;
}

TEST(HallwayRendererTest, DeterministicAcrossCallsAndInstances) {
  const HallwayRenderer a, b;
  const std::vector<uint8_t> first = a.Render(2.3f, 0.9f, kPi / 4);
  ASSERT_EQ(first.size(), 32u * 32u * 3u);
  EXPECT_EQ(first, a.Render(2.3f, 0.9f, kPi / 4));
  EXPECT_EQ(first, b.Render(2.3f, 0.9f, kPi / 4));
}

TEST(HallwayRendererTest, PlacesAlongTheHallwayLookDifferent) {
  const HallwayRenderer r;
  for (float theta : {0.0f, kPi / 2, kPi, 3 * kPi / 2}) {
    const auto at1 = r.Render(1.0f, 1.0f, theta), at6 = r.Render(6.0f, 1.0f, theta);
    const auto near1 = r.Render(1.05f, 1.0f, theta);
    const double far_diff = MeanAbsDiff(at1, at6), near_diff = MeanAbsDiff(at1, near1);
    EXPECT_GT(far_diff, 20.0) << "theta " << theta;
    EXPECT_LT(near_diff, far_diff) << "theta " << theta;
  }
  // The heading matters as much: looking east vs west from the same spot.
  EXPECT_GT(MeanAbsDiff(r.Render(4.0f, 1.0f, 0.0f), r.Render(4.0f, 1.0f, kPi)), 20.0);
}

TEST(HallwayRendererTest, EdgePosesRenderWithoutBlackHoles) {
  // Standing on the boundary (end walls, pocket back wall, band line) must still hit a surface.
  const HallwayRenderer r;
  for (const auto& pose : std::vector<std::array<float, 3>>{{0.0f, 0.25f, kPi},
                                                            {8.5f, 1.5f, 0.0f},
                                                            {4.25f, 0.0f, 3 * kPi / 2},
                                                            {4.0f, 0.25f, 5 * kPi / 4},
                                                            {1.5f, 0.1f, kPi}}) {
    const auto img = r.Render(pose[0], pose[1], pose[2]);
    int black = 0;
    for (int p = 0; p < kPixels; ++p) black += img[3 * p] + img[3 * p + 1] + img[3 * p + 2] == 0;
    EXPECT_LT(black, kPixels / 10) << pose[0] << "," << pose[1];
  }
}

TEST(HallwayRendererTest, OptionsChangeTheOutputSize) {
  HallwayRendererOptions options;
  options.size = 16;
  options.supersample = 2;
  EXPECT_EQ(HallwayRenderer(options).Render(3.0f, 1.0f, 0.0f).size(), 16u * 16u * 3u);
}

TEST(LightDarkSensorTest, SaltPepperCorruptsFortyPercentHalfWhiteHalfBlack) {
  Rng rng(11);
  std::vector<int> hits(kPixels, 0);
  const int trials = 300;
  for (int t = 0; t < trials; ++t) {
    Observation o = Gray(128);
    LightDark::ApplySaltPepper(o, LightDark::kNoiseFraction, rng);
    int white = 0, black = 0;
    for (int p = 0; p < kPixels; ++p) {
      white += PixelIs(o, p, 255);
      black += PixelIs(o, p, 0);
      if (!PixelIs(o, p, 128)) ++hits[p];
    }
    EXPECT_EQ(white + black, 410);  // round(0.4 · 1024), all three channels together
    EXPECT_EQ(white, 205);
  }
  // Every position is corrupted about 40% of the time: no fixed pattern.
  for (int p = 0; p < kPixels; ++p) {
    EXPECT_NEAR(hits[p] / static_cast<double>(trials), 0.4, 0.12) << "pixel " << p;
  }
}

TEST(LightDarkSensorTest, SenseIsNoisyOnlyInTheDark) {
  const LightDark ld;
  Rng rng(5);
  const Eigen::RowVector3f light(3.0f, 1.0f, 0.0f), dark(3.0f, 0.5f, 0.0f);
  EXPECT_EQ(ld.Sense(light, rng).pixels, ld.RenderClean(light).pixels);
  const Observation clean = ld.RenderClean(dark), noisy = ld.Sense(dark, rng);
  int changed = 0;
  for (int p = 0; p < kPixels; ++p) {
    if (!std::equal(&clean.pixels[3 * p], &clean.pixels[3 * p + 3], &noisy.pixels[3 * p])) {
      ++changed;
      EXPECT_TRUE(PixelIs(noisy, p, 0) || PixelIs(noisy, p, 255));
    }
  }
  EXPECT_NEAR(changed / static_cast<double>(kPixels), 0.4, 0.02);
  // The boundary y = 0.75 is dark.
  EXPECT_TRUE(LightDark::IsDark(0.75f));
  EXPECT_FALSE(LightDark::IsDark(0.76f));
}

TEST(LightDarkSensorTest, OcclusionIsOneBlackFifteenSquare) {
  Rng rng(9);
  int min_row = 32, max_row = -1;
  for (int t = 0; t < 200; ++t) {
    Observation o = Gray(128);
    LightDark::ApplyOcclusion(o, LightDark::kOcclusionSize, rng);
    int r0 = 32, r1 = -1, c0 = 32, c1 = -1, black = 0;
    for (int p = 0; p < kPixels; ++p) {
      if (!PixelIs(o, p, 0)) continue;
      ++black;
      r0 = std::min(r0, p / 32), r1 = std::max(r1, p / 32);
      c0 = std::min(c0, p % 32), c1 = std::max(c1, p % 32);
    }
    ASSERT_EQ(black, 225);
    EXPECT_EQ(r1 - r0, 14);
    EXPECT_EQ(c1 - c0, 14);
    min_row = std::min(min_row, r0), max_row = std::max(max_row, r0);
  }
  EXPECT_EQ(min_row, 0);   // every position 0..17 is possible
  EXPECT_EQ(max_row, 17);
  LightDarkTask task;
  task.noise = ImageNoise::kOcclusion;
  const LightDark ld(task);
  const Eigen::RowVector3f dark(5.0f, 0.4f, kPi);
  const Observation clean = ld.RenderClean(dark), seen = ld.Sense(dark, rng);
  int changed = 0;
  for (int p = 0; p < kPixels; ++p) {
    if (std::equal(&clean.pixels[3 * p], &clean.pixels[3 * p + 3], &seen.pixels[3 * p])) continue;
    ++changed;
    EXPECT_TRUE(PixelIs(seen, p, 0));
  }
  EXPECT_LE(changed, 225);
  EXPECT_GT(changed, 150);  // a few clean pixels may already be black
}

}  // namespace
}  // namespace vts::domain
