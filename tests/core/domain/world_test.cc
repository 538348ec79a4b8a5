// The World domain against hand-computed moves, readings and rewards, the domain conformance
// kit on a range and an image world, and one refusal per rule of the world file.
#include "core/domain/world.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/domain/world_geometry.h"
#include "core/eval/environment.h"
#include "tests/testing/domain_conformance.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/test_worlds.h"

namespace vts::domain {
namespace {

using ::testing::HasSubstr;
using vts::testing::StatusIs;
using vts::testing::ImageWorldJson;
using vts::testing::MakeWorld;
using vts::testing::MapReader;
using vts::testing::TwoRoomsJson;

constexpr int kEast = 0, kNorthEast = 1, kWest = 4;

World::Move Move(const World& w, float x, float y, int action) {
  return w.Apply(Eigen::Vector2f(x, y), action, 0.0, 0.0);
}

TEST(WorldTest, DirectionsStartAlongXAndTurnCounterClockwise) {
  const auto w = MakeWorld(TwoRoomsJson());
  EXPECT_EQ(w->spec().num_actions, 8);
  EXPECT_NEAR(w->ActionVector(kEast)[0], 0.05f, 1e-7);
  EXPECT_NEAR(w->ActionVector(kEast)[1], 0.0f, 1e-7);
  EXPECT_NEAR(w->ActionVector(kNorthEast)[0], 0.05f / std::sqrt(2.0f), 1e-7);
  EXPECT_NEAR(w->ActionVector(2)[1], 0.05f, 1e-7);
  EXPECT_NEAR(w->ActionVector(kWest)[0], -0.05f, 1e-7);
}

TEST(WorldTest, AMoveStopsOnTheFirstWallFaceItMeets) {
  const auto w = MakeWorld(TwoRoomsJson());
  const World::Move m = Move(*w, 0.93f, 0.2f, kEast);  // 0.98 lies in the wall from 0.95
  EXPECT_TRUE(m.blocked);
  EXPECT_FLOAT_EQ(m.state[0], 0.95f);
  EXPECT_FLOAT_EQ(m.state[1], 0.2f);
  EXPECT_DOUBLE_EQ(m.reward, -1.0);
  // On the face, moving on into the wall: no move at all.
  const World::Move again = Move(*w, m.state[0], m.state[1], kEast);
  EXPECT_EQ(again.state, m.state);
  // The doorway (0.4 < y < 0.6) is open.
  const World::Move door = Move(*w, 0.9f, 0.5f, kEast);
  EXPECT_FALSE(door.blocked);
  EXPECT_FLOAT_EQ(door.state[0], 0.95f);
}

TEST(WorldTest, AStoredStateNeverLiesInsideAWall) {
  const auto w = MakeWorld(TwoRoomsJson());
  // From the east, the face is x = 1.05; the float nearest 1.05 lies inside the wall, so the
  // state is the next float towards where the robot came from.
  const World::Move m = Move(*w, 1.07f, 0.2f, kWest);
  EXPECT_TRUE(m.blocked);
  EXPECT_EQ(m.state[0], std::nextafter(1.05f, 2.0f));
  EXPECT_GT(static_cast<double>(m.state[0]), 1.05);
  EXPECT_TRUE(IsFreePoint(w->world(), m.state[0], m.state[1]));
}

TEST(WorldTest, WallsThatTouchTheBoundsOrEachOtherLeaveNoSeam) {
  const auto w = MakeWorld(TwoRoomsJson());
  // Along the floor y = 0, under the wall that stands on it: blocked at its face.
  const World::Move floor = Move(*w, 0.93f, 0.0f, kEast);
  EXPECT_TRUE(floor.blocked);
  EXPECT_FLOAT_EQ(floor.state[0], 0.95f);
  float clean[8];
  w->sensor().Clean(0.5, 0.0, clean);
  EXPECT_NEAR(clean[0], 0.45f, 1e-6);  // the ray along the floor stops at the wall too
  // Two walls side by side: the line between them is inside the solid.
  nlohmann::json world = nlohmann::json::parse(TwoRoomsJson());
  world["walls"] = {{0.5, 0.2, 0.6, 0.8}, {0.6, 0.2, 0.7, 0.8}};
  const auto tiled = MakeWorld(world.dump());
  EXPECT_FALSE(IsFreePoint(tiled->world(), 0.6, 0.5));
  EXPECT_TRUE(IsFreePoint(tiled->world(), 0.6, 0.8));  // on the top face
  const World::Move seam = Move(*tiled, 0.6f, 0.85f, 6);  // south, into the seam
  EXPECT_FLOAT_EQ(seam.state[1], 0.8f);
}

TEST(WorldTest, TheBoundsStopAMoveOnTheirFace) {
  const auto w = MakeWorld(TwoRoomsJson());
  const World::Move m = Move(*w, 0.02f, 0.5f, kWest);
  EXPECT_TRUE(m.blocked);
  EXPECT_FLOAT_EQ(m.state[0], 0.0f);
}

TEST(WorldTest, GoalsPayAndEndTheEpisodeTrapsPayOnEntryOnly) {
  const auto w = MakeWorld(TwoRoomsJson());
  const World::Move goal = Move(*w, 0.12f, 0.85f, kWest);  // (0.07, 0.85)
  EXPECT_TRUE(goal.goal);
  EXPECT_TRUE(goal.ended);
  EXPECT_DOUBLE_EQ(goal.reward, 99.0);
  const World::Move trap = Move(*w, 1.87f, 0.9f, kEast);  // (1.92, 0.9)
  EXPECT_DOUBLE_EQ(trap.reward, -101.0);
  EXPECT_EQ(trap.trap_entries, 1);
  EXPECT_FALSE(trap.ended);
  const World::Move inside = Move(*w, trap.state[0], trap.state[1], kEast);  // still inside
  EXPECT_DOUBLE_EQ(inside.reward, -1.0);
  EXPECT_EQ(inside.trap_entries, 0);
}

TEST(WorldTest, ATerminalTrapEndsTheEpisodeNotAsASuccess) {
  const auto w = MakeWorld(ImageWorldJson());
  const World::Move m = Move(*w, 0.15f, 0.05f, 2);  // west 0.1 → (0.05, 0.05)
  EXPECT_DOUBLE_EQ(m.reward, -10.5);
  EXPECT_TRUE(m.ended);
  EXPECT_FALSE(m.goal);
  Eigen::RowVectorXf s(2);
  s << 0.15f, 0.05f;
  Rng rng(1);
  const EnvStep step = w->Step(s, 2, rng);
  EXPECT_TRUE(step.ended);
  EXPECT_FALSE(step.reached_goal);
  EXPECT_EQ(step.trap_entries, 1);
}

TEST(WorldTest, AGoalInsideATrapPaysBothAndSucceeds) {
  TaskOverrides task;
  task.extra_traps.push_back(Region{0.0f, 0.8f, 0.0f, 0.1f, 0.2f});
  const auto w = MakeWorld(TwoRoomsJson(), task);
  const World::Move m = Move(*w, 0.12f, 0.85f, kWest);
  EXPECT_TRUE(m.goal);
  EXPECT_DOUBLE_EQ(m.reward, -1.0 + 100.0 - 100.0);
  EXPECT_EQ(m.trap_entries, 1);
}

TEST(WorldTest, TaskOverridesTakeRectanglesInsideTheBounds) {
  const auto world = vts::testing::ParseOrDie(TwoRoomsJson());
  TaskOverrides disc;
  disc.extra_traps.push_back(Region{0.5f, 0.5f, 0.1f});
  EXPECT_THAT(World::Create(world, disc).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("extra_traps[0]")));
  TaskOverrides outside;
  outside.goal = Region{1.9f, 0.9f, 0.0f, 0.5f, 0.5f};
  EXPECT_THAT(World::Create(world, outside).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("goal")));
  TaskOverrides goal;
  goal.goal = Region{1.8f, 0.0f, 0.0f, 0.2f, 0.2f};
  const auto moved = MakeWorld(TwoRoomsJson(), goal);
  EXPECT_DOUBLE_EQ(moved->field().Distance(1.9, 0.1), 0.0);
  EXPECT_GT(moved->field().Distance(0.05, 0.9), 1.5);
}

TEST(WorldTest, MotionNoiseIsDrawnDxThenDyPerRow) {
  const auto w = MakeWorld(TwoRoomsJson());
  Rng rng(7), expected(7);
  const double nx = expected.Normal(0.0, 0.005), ny = expected.Normal(0.0, 0.005);
  Eigen::RowVectorXf s(2);
  s << 0.5f, 0.5f;
  w->Step(s, kEast, rng);
  EXPECT_FLOAT_EQ(s[0], static_cast<float>(0.5 + 0.05 + nx));
  EXPECT_FLOAT_EQ(s[1], static_cast<float>(0.5 + ny));
}

TEST(WorldTest, RangeReadingsReachTheNearestFaceOrTheCap) {
  const auto w = MakeWorld(TwoRoomsJson());
  float clean[8];
  w->sensor().Clean(0.5, 0.5, clean);
  EXPECT_FLOAT_EQ(clean[0], 1.0f);     // east through the door: 1.5 capped at 1.0
  EXPECT_NEAR(clean[1], 0.45 * std::sqrt(2.0), 1e-6);  // north-east: the upper wall's face
  EXPECT_NEAR(clean[2], 0.5f, 1e-6);   // north: the bounds
  EXPECT_NEAR(clean[4], 0.5f, 1e-6);   // west
  w->sensor().Clean(0.3, 0.2, clean);
  EXPECT_NEAR(clean[0], 0.65f, 1e-6);  // east: the lower wall at 0.95
  EXPECT_DOUBLE_EQ(w->sensor().NoiseAt(0.5, 0.5), 0.002);  // the lit strip
  EXPECT_DOUBLE_EQ(w->sensor().NoiseAt(0.3, 0.5), 0.02);
}

TEST(WorldTest, ImagePixelsAreTheMapPixelsUnderTheirCentres) {
  const auto w = MakeWorld(ImageWorldJson());
  std::vector<float> clean(8 * 8 * 3);
  w->sensor().Clean(0.5, 0.5, clean.data());
  // Pixel (0, 0) is centred on (0.325, 0.675): map column 6, row 6, in the green square.
  EXPECT_EQ(clean[0], 0.0f);
  EXPECT_EQ(clean[1], 255.0f);
  EXPECT_EQ(clean[2], 0.0f);
  EXPECT_EQ(clean[1 * 3 + 1], 255.0f);  // (0, 1): column 7, still green
  EXPECT_EQ(clean[2 * 3 + 0], 255.0f);  // (0, 2): column 8, red
  EXPECT_EQ(clean[2 * 3 + 1], 0.0f);
  w->sensor().Clean(1.9, 0.5, clean.data());
  const int row3 = 3 * 8 * 3;
  EXPECT_EQ(clean[row3 + 0 * 3 + 2], 255.0f);  // (3, 0): x = 1.725, blue
  EXPECT_EQ(clean[row3 + 7 * 3 + 0], 0.0f);    // (3, 7): x = 2.075, outside the map: black
  EXPECT_EQ(clean[row3 + 7 * 3 + 2], 0.0f);
}

TEST(WorldTest, TheEpisodeEndsAfterMaxSteps) {
  const auto w = MakeWorld(ImageWorldJson());
  eval::Environment env(*w);
  env.Reset(3);
  env.set_state(Eigen::RowVector2f(0.5f, 0.99f));
  eval::EnvironmentStep step;
  for (int i = 0; i < 60; ++i) {
    ASSERT_FALSE(step.done) << "step " << i;
    step = env.Step(1);  // north, against the bounds
  }
  EXPECT_TRUE(step.done);
  EXPECT_FALSE(step.reached_goal);
}

TEST(WorldTest, StartsAvoidWallsAndGoals) {
  const auto w = MakeWorld(TwoRoomsJson());
  Rng rng(5);
  StateMatrix s;
  w->SampleInitialStates(rng, 2000, s);
  int left = 0;
  for (int i = 0; i < s.rows(); ++i) {
    ASSERT_TRUE(IsFreePoint(w->world(), s(i, 0), s(i, 1))) << s.row(i);
    ASSERT_FALSE(s(i, 0) > 0.9f && s(i, 0) < 1.1f) << s.row(i);
    left += s(i, 0) < 1.0f;
  }
  EXPECT_NEAR(left / 2000.0, 0.5, 0.05);  // two equal rooms
}

TEST(WorldTest, TheGeodesicWalksThroughTheDoor) {
  const auto w = MakeWorld(TwoRoomsJson());
  // From (1.5, 0.2): to the door (1.05, 0.4)…(0.95, 0.6), then to the goal's corner (0.1, 0.8).
  const double d = w->field().Distance(1.5, 0.2);
  const double through_door = std::hypot(0.45, 0.2) + std::hypot(0.1, 0.2) + std::hypot(0.85, 0.2);
  EXPECT_GT(d, through_door - 0.01);
  EXPECT_LT(d, through_door * 1.12);  // the 8-neighbour grid's detour
  ParticleSet belief;
  belief.states.resize(1, 2);
  belief.states << 1.5f, 0.2f;
  belief.weights.setOnes(1);
  const Eigen::VectorXf a = w->ActionVector(w->GreedyAction(belief));
  EXPECT_LT(a[0], 0.0f);  // towards the door, west
  EXPECT_GT(a[1], 0.0f);
}

TEST(WorldTest, RoughenedParticlesStayOutOfWalls) {
  const auto w = MakeWorld(TwoRoomsJson());
  StateMatrix s(200, 2);
  for (int i = 0; i < 200; ++i) s.row(i) << 0.95f, 0.2f;  // on the wall's face
  Rng rng(9);
  w->Roughen(s, 200, 0.05, rng);
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(IsFreePoint(w->world(), s(i, 0), s(i, 1))) << s.row(i);
}

// One refusal per rule: the JSON path and the rule, nothing parsed.
struct Refusal {
  std::string patch;  // a JSON merge patch applied to the two-rooms file
  std::string message;
};

class WorldRefusalTest : public ::testing::TestWithParam<Refusal> {};

TEST_P(WorldRefusalTest, NamesThePathAndTheRule) {
  nlohmann::json world = nlohmann::json::parse(TwoRoomsJson());
  world.merge_patch(nlohmann::json::parse(GetParam().patch));
  const absl::StatusOr<WorldSpec> spec = ParseWorldSpec(world.dump(), MapReader());
  EXPECT_THAT(spec.status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(GetParam().message)));
}

INSTANTIATE_TEST_SUITE_P(
    Rules, WorldRefusalTest,
    ::testing::Values(
        Refusal{R"({"format": "vts.world/v2"})", "format: \"vts.world/v2\" is not"},
        Refusal{R"({"format": null})", "format: required field is missing"},
        Refusal{R"({"name": "Two Rooms"})", "name: \"Two Rooms\" must be 1-64"},
        Refusal{R"({"name": "floor"})", "name: \"floor\" is a built-in domain's name"},
        Refusal{R"({"wals": []})", "wals: unknown field"},
        Refusal{R"({"bounds": [0, 0, -1, 1]})", "bounds: x_max -1 is below x_min 0"},
        Refusal{R"({"bounds": [0, 0, 2000, 1]})", "bounds: each side at most 1000"},
        Refusal{R"({"walls": [[0.95, 0, 1.05, 0.4], [0.5, 0, 0.2, 1]]})",
                "walls[1]: x_max 0.2 is below x_min 0.5"},
        Refusal{R"({"walls": [[1.9, 0, 2.5, 1]]})", "walls[0]: [1.9, 0, 2.5, 1] does not lie"},
        Refusal{R"({"walls": [[0, 0, "a", 1]]})", "walls[0]: x_max must be a finite number"},
        Refusal{R"({"start": [[0.96, 0.05, 1.04, 0.35]]})", "start: no wall-free area"},
        Refusal{R"({"start": []})", "start: has 0 entries"},
        Refusal{R"({"goals": []})", "goals: has 0 entries"},
        Refusal{R"({"goals": [{"rect": [0, 0.8, 0.1, 1], "reward": 0}]})",
                "goals[0].reward: 0 is outside (0, 1e+06]"},
        Refusal{R"({"goals": [{"rect": [0.96, 0.1, 1.04, 0.3], "reward": 1}]})",
                "goals[0]: lies entirely inside walls"},
        Refusal{R"({"goals": [{"rect": [0, 0.8, 0.1, 1], "reward": 1, "size": 2}]})",
                "goals[0].size: unknown field"},
        Refusal{R"({"traps": [{"rect": [1.9, 0.8, 2, 1], "reward": 5}]})",
                "traps[0].reward: 5 is outside [-1e+06, 0]"},
        Refusal{R"({"traps": [{"rect": [1.9, 0.8, 2, 1], "reward": -5, "terminal": "yes"}]})",
                "traps[0].terminal: expected true or false"},
        Refusal{R"({"traps": [{"rect": [1.9, 0.8, 2.1, 1], "reward": -5}]})",
                "traps[0].rect: [1.9, 0.8, 2.1, 1] does not lie inside the bounds"},
        Refusal{R"({"step_reward": 1})", "step_reward: 1 is outside [-1e+06, 0]"},
        Refusal{R"({"discount": 1})", "discount: 1 is outside (0, 1)"},
        Refusal{R"({"discount": "high"})", "discount: expected a number"},
        Refusal{R"({"max_steps": 0})", "max_steps: 0 is outside [1, 10000]"},
        Refusal{R"({"max_steps": 1.5})", "max_steps: expected an integer"},
        Refusal{R"({"actions": {"directions": 33, "step": 0.05}})",
                "actions.directions: 33 is outside [1, 32]"},
        Refusal{R"({"actions": {"directions": 8, "step": 0}})", "actions.step: 0 is outside (0,"},
        Refusal{R"({"actions": [[0, 0]]})", "actions: every action is [0, 0]"},
        Refusal{R"({"actions": []})", "actions: has 0 entries"},
        Refusal{R"({"actions": [[0.1]]})", "actions[0]: an action is [dx, dy]"},
        Refusal{R"({"motion_noise": -1})", "motion_noise: -1 is outside [0,"},
        Refusal{R"({"sensor": {"type": "lidar"}})",
                "sensor.type: \"lidar\" is not one of range, image"},
        Refusal{R"({"sensor": {"beams": 0}})", "sensor.beams: 0 is outside [1, 1024]"},
        Refusal{R"({"sensor": {"angles": [0, 1]}})", "sensor: give exactly one of beams and angles"},
        Refusal{R"({"sensor": {"noise": 0}})", "sensor.noise: 0 is outside [1e-06,"},
        Refusal{R"({"sensor": {"max_range": 0}})", "sensor.max_range: 0 is outside (0,"},
        Refusal{R"({"sensor": {"noise_regions": [{"rect": [0, 0, 1, 1], "noise": -1}]}})",
                "sensor.noise_regions[0].noise: -1 is outside"},
        Refusal{R"({"sensor": {"type": "image", "beams": null, "max_range": null, "noise": 0.1,
                    "noise_regions": null, "map": "map.png", "view": 0.5, "pixels": 100}})",
                "sensor.pixels: 100 is outside [8, 64]"},
        Refusal{R"({"sensor": {"type": "image", "beams": null, "max_range": null, "noise": 0.1,
                    "noise_regions": null, "map": "missing.png", "view": 0.5, "pixels": 16}})",
                "sensor.map: no such file: missing.png"},
        Refusal{R"({"sensor": {"type": "image", "beams": null, "max_range": null, "noise": 2,
                    "noise_regions": null, "map": "map.png", "view": 0.5, "pixels": 16}})",
                "sensor.noise: 2 is outside [0, 1]"},
        Refusal{R"({"sensor": {"type": "image", "beams": null, "max_range": null, "noise": 0.1,
                    "noise_regions": null, "map": "map.png", "view": 0.5, "pixels": 16,
                    "pixel_sigma": 0}})",
                "sensor.pixel_sigma: 0 is outside [0.5, 128]"}));

TEST(WorldSpecTest, RefusesTextThatIsNotJsonAndMapsThatAreNotRgbPngs) {
  EXPECT_THAT(ParseWorldSpec("{\"format\": ", MapReader()).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("is not valid JSON")));
  nlohmann::json world = nlohmann::json::parse(ImageWorldJson());
  const WorldFileReader not_png = [](const std::string&) -> absl::StatusOr<std::string> {
    return std::string("GIF89a");
  };
  EXPECT_THAT(ParseWorldSpec(world.dump(), not_png).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("sensor.map: 'map.png' is not a PNG")));
  const WorldFileReader gray = [](const std::string&) -> absl::StatusOr<std::string> {
    std::vector<uint8_t> png;
    cv::imencode(".png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(7)), png);
    return std::string(png.begin(), png.end());
  };
  EXPECT_THAT(ParseWorldSpec(world.dump(), gray).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("expected 8-bit RGB")));
}

TEST(WorldSpecTest, AGoalTheStartCannotReachIsRefused) {
  nlohmann::json world = nlohmann::json::parse(TwoRoomsJson());
  world["start"] = {{0.3, 0.1, 0.9, 0.9}};
  world["walls"].push_back({0.0, 0.7, 0.2, 0.75});
  world["walls"].push_back({0.15, 0.7, 0.2, 1.0});  // overlapping: no seam between them
  const auto spec = std::make_shared<const WorldSpec>(*ParseWorldSpec(world.dump(), MapReader()));
  EXPECT_THAT(World::Create(spec).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("goals: no goal can be reached from the start area")));
}

TEST(WorldSpecTest, FolderReaderStaysInsideItsFolder) {
  const WorldFileReader read = FolderReader("/tmp", 1 << 20);
  EXPECT_THAT(read("../etc/passwd").status(), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(read("/etc/passwd").status(), StatusIs(absl::StatusCode::kInvalidArgument));
}

}  // namespace
}  // namespace vts::domain

namespace vts::testing {
INSTANTIATE_TYPED_TEST_SUITE_P(TwoRooms, DomainConformance, TwoRoomsWorld);
INSTANTIATE_TYPED_TEST_SUITE_P(Painted, DomainConformance, ImageWorld);
}  // namespace vts::testing
