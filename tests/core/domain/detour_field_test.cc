// File: detour_field_test.cc
// DetourField on a 2 × 1 m open box with hand-counted grid walks (0.05 m nodes).
#include "core/domain/detour_field.h"

#include <gtest/gtest.h>

namespace vts::domain {
namespace {

const Rect kGoal{1.78f, 0.0f, 0.22f, 1.0f};  // columns 36..40 (x 1.80..2.00), every row
// A barrier over columns 18..22 (x 0.90..1.10), rows 0..15 (y 0..0.75); edges between nodes.
const Rect kBarrier{0.88f, 0.0f, 0.24f, 0.77f};

bool Open(float, float) { return true; }

TEST(DetourFieldTest, NothingInTheWayIsNoDetour) {
  const DetourField field(2.0f, 1.0f, kGoal, {}, Open);
  EXPECT_EQ(field.ExtraDistance(0.5f, 0.0f), 0.0f);
  EXPECT_EQ(field.ExtraDistance(0.03f, 0.97f), 0.0f);
  EXPECT_EQ(field.ExtraDistance(1.9f, 0.5f), 0.0f);  // in the goal
}

TEST(DetourFieldTest, WalksAroundATrap) {
  const DetourField field(2.0f, 1.0f, kGoal, {kBarrier}, Open);
  // From column 10, row 0: straight 26 moves; around the barrier, 16 moves up to row 16 (8 of
  // them diagonal, reaching column 18) then 18 east: 34, i.e. 8 nodes = 0.40 m more.
  EXPECT_NEAR(field.ExtraDistance(0.5f, 0.0f), 0.40f, 1e-5f);
  // Past the barrier, or above it, nothing is in the way.
  EXPECT_EQ(field.ExtraDistance(1.5f, 0.5f), 0.0f);
  EXPECT_EQ(field.ExtraDistance(1.0f, 0.9f), 0.0f);
  // Inside it: two more trap nodes east (6 each) then 14 free moves = 26 against 16 straight.
  EXPECT_NEAR(field.ExtraDistance(1.0f, 0.3f), 0.50f, 1e-5f);
}

TEST(DetourFieldTest, BlockedNodesAreNeitherWalkedNorCharged) {
  // A solid wall across the whole box but one gap: the way goes through the gap.
  const auto wall_with_gap = [](float x, float y) { return x < 0.88f || x > 1.12f || y > 0.87f; };
  const DetourField field(2.0f, 1.0f, kGoal, {}, wall_with_gap);
  EXPECT_NEAR(field.ExtraDistance(0.5f, 0.0f), (36 - 26) * DetourField::kSpacing, 1e-5f);
  EXPECT_EQ(field.ExtraDistance(1.0f, 0.5f), 0.0f);  // inside the wall: not walkable, 0
}

}  // namespace
}  // namespace vts::domain
