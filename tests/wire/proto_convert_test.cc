// File: proto_convert_test.cc
// Proto <-> core conversions: PNG/JPEG/raw images decode to the same RGB8 pixels, settings overlay
// the defaults and are range-checked with field paths, tasks and plans round-trip.
#include "wire/proto_convert.h"

#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>

#include "tests/testing/status_matchers.h"
#include "wire/limits.h"

namespace vts::wire {
namespace {

using ::testing::HasSubstr;
using vts::testing::StatusIs;

// A model that takes `height` x `width` RGB images, and one that takes 4-value vectors.
domain::DomainSpec ImageModel(int height, int width) {
  domain::DomainSpec spec;
  spec.image_height = height;
  spec.image_width = width;
  spec.image_channels = 3;
  return spec;
}
domain::DomainSpec VectorModel() {
  domain::DomainSpec spec;
  spec.observation_dim = 4;
  return spec;
}

v1::Observation Encoded(v1::Image::Encoding encoding, const std::string& bytes) {
  v1::Observation proto;
  proto.mutable_image()->set_encoding(encoding);
  proto.mutable_image()->set_data(bytes);
  return proto;
}

std::string Encode(const char* extension, const cv::Mat& image) {
  std::vector<uchar> bytes;
  EXPECT_TRUE(cv::imencode(extension, image, bytes));
  return std::string(bytes.begin(), bytes.end());
}

TEST(ProtoConvertTest, PngDecodesToRgb) {
  cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(10, 20, 30));  // B, G, R
  std::vector<uchar> png;
  ASSERT_TRUE(cv::imencode(".png", bgr, png));
  v1::Observation proto;
  proto.mutable_image()->set_encoding(v1::Image::PNG);
  proto.mutable_image()->set_data(png.data(), png.size());
  auto o = ObservationFromProto(proto, ImageModel(2, 3));
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->height, 2);
  EXPECT_EQ(o->width, 3);
  EXPECT_EQ(o->channels, 3);
  EXPECT_EQ(o->pixels[0], 30);  // red first
  EXPECT_EQ(o->pixels[2], 10);

  proto.mutable_image()->set_height(5);
  EXPECT_THAT(ObservationFromProto(proto, ImageModel(2, 3)),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("declared shape 5x0; the model takes 2x3")));
}

TEST(ProtoConvertTest, EncodedImagesMustDeclareTheModelsShapeBeforeDecoding) {
  const domain::DomainSpec model = ImageModel(32, 32);
  EXPECT_TRUE(
      ObservationFromProto(
          Encoded(v1::Image::JPEG, Encode(".jpg", cv::Mat(32, 32, CV_8UC3, cv::Scalar(9)))), model)
          .ok());
  // A few hundred bytes that declare 30000x30000: refused from the header, never decoded.
  std::string bomb = Encode(".png", cv::Mat(32, 32, CV_8UC3, cv::Scalar(0)));
  const char huge[4] = {0, 0, 0x75, 0x30};
  bomb.replace(16, 4, huge, 4);
  bomb.replace(20, 4, huge, 4);
  EXPECT_THAT(ObservationFromProto(Encoded(v1::Image::PNG, bomb), model),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("header declares 30000x30000x3 with 8-bit samples; the model "
                                 "takes 32x32x3")));
  EXPECT_THAT(
      ObservationFromProto(
          Encoded(v1::Image::PNG, Encode(".png", cv::Mat(32, 32, CV_8UC1, cv::Scalar(0)))), model),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("declares 32x32x1")));
  EXPECT_THAT(
      ObservationFromProto(
          Encoded(v1::Image::PNG, Encode(".png", cv::Mat(32, 32, CV_16UC3, cv::Scalar(0)))), model),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("16-bit")));
  // The declared encoding must match the bytes: a JPEG sent as PNG reaches no decoder.
  EXPECT_THAT(
      ObservationFromProto(
          Encoded(v1::Image::PNG, Encode(".jpg", cv::Mat(32, 32, CV_8UC3, cv::Scalar(0)))), model),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no PNG signature")));
  std::string oversized = Encode(".png", cv::Mat(32, 32, CV_8UC3, cv::Scalar(0)));
  oversized.resize(wire::kMaxEncodedImageBytes + 1);
  EXPECT_THAT(ObservationFromProto(Encoded(v1::Image::PNG, oversized), model),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("has 1048577 bytes; at most 1048576")));
}

TEST(ProtoConvertTest, ObservationsMustSuitTheModelsKind) {
  v1::Observation vector;
  vector.mutable_vector()->mutable_values()->Resize(wire::kMaxObservationValues + 1, 0.0f);
  EXPECT_THAT(ObservationFromProto(vector, VectorModel()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("observation.vector.values: has 1025 values; at most 1024")));
  EXPECT_THAT(
      ObservationFromProto(
          Encoded(v1::Image::PNG, Encode(".png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(0)))),
          VectorModel()),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("takes vector observations of 4")));
}

TEST(ProtoConvertTest, RawImageRoundTrips) {
  Observation image;
  image.height = 2;
  image.width = 2;
  image.channels = 3;
  image.pixels = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  v1::Observation proto;
  ObservationToProto(image, &proto);
  auto back = ObservationFromProto(proto, ImageModel(2, 2));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->pixels, image.pixels);
  EXPECT_THAT(ObservationFromProto(proto, ImageModel(4, 4)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("the model takes 4x4x3")));
  proto.mutable_image()->set_data("short");
  EXPECT_THAT(ObservationFromProto(proto, ImageModel(2, 2)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("needs 12")));
  proto.mutable_image()->set_channels(1);
  EXPECT_THAT(ObservationFromProto(proto, ImageModel(2, 2)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("raw RGB8 image of 2x2x1")));
}

TEST(ProtoConvertTest, SettingsOverlayDefaultsAndAreChecked) {
  v1::PlannerSettings s;
  s.set_queries(250);
  s.set_time_budget_ms(20);
  s.set_max_backup(0.5);
  v1::FilterSettings f;
  f.set_num_particles(300);
  f.set_min_proposals(7);
  auto options = ApplySettings(s, f, {});
  ASSERT_TRUE(options.ok()) << options.status();
  EXPECT_EQ(options->planner.max_queries, 250);
  EXPECT_EQ(options->planner.time_budget, std::chrono::milliseconds(20));
  EXPECT_EQ(options->filter.num_particles, 300);
  EXPECT_EQ(options->filter.min_proposals, 7);
  EXPECT_EQ(options->planner.max_backup, 0.5);
  EXPECT_EQ(options->planner.exploration, planner::PlannerOptions().exploration);
  f.set_num_particles(20000);
  EXPECT_THAT(ApplySettings(s, f, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("filter.num_particles")));
  f.Clear();
  f.set_min_proposals(101);  // more than the 100 default particles
  EXPECT_THAT(ApplySettings({}, f, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("min_proposals")));
  f.Clear();
  f.set_hold_goal_particles(2);
  EXPECT_THAT(ApplySettings({}, f, {}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("filter: filter hold_goal_particles is 2")));
  f.Clear();
  f.set_roughening(-0.5);
  EXPECT_THAT(ApplySettings({}, f, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("roughening is -0.5")));
  f.Clear();
  f.set_reseed_below(std::numeric_limits<double>::quiet_NaN());
  EXPECT_THAT(ApplySettings({}, f, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("reseed_below is nan")));
  s.Clear();
  s.set_max_backup(1.5);
  EXPECT_THAT(ApplyPlannerSettings(s, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("max_backup")));
  // Unset fields keep the base, e.g. the domain's tuned backup.
  s.Clear();
  s.set_queries(50);
  planner::PlannerOptions tuned;
  tuned.max_backup = 0.75;
  EXPECT_EQ(ApplyPlannerSettings(s, tuned)->max_backup, 0.75);
  s.Clear();
  s.set_time_budget_ms(61000);
  EXPECT_THAT(ApplyPlannerSettings(s, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("settings.time_budget_ms")));
  s.Clear();
  s.set_action_widening_alpha(2);
  EXPECT_THAT(ApplySettings(s, {}, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("action_widening_alpha")));
  for (int threads : {0, -1, planner::PlannerOptions::kMaxThreads + 1}) {
    s.Clear();
    s.set_threads(threads);
    EXPECT_THAT(ApplyPlannerSettings(s, {}),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("settings.threads")));
  }
  s.Clear();
  s.set_threads(2);
  EXPECT_TRUE(HasSettings(s));
  EXPECT_EQ(ApplyPlannerSettings(s, {})->threads, 2);
}

TEST(ProtoConvertTest, TimeBudgetRoundsToTheNearestMicrosecondSoItReadsBackTheSame) {
  v1::PlannerSettings s;
  s.set_time_budget_ms(2.006);  // 2005.9999… µs as a double product
  auto options = wire::ApplySettings(s, v1::FilterSettings(), agent::AgentOptions());
  ASSERT_TRUE(options.ok()) << options.status();
  EXPECT_EQ(options->planner.time_budget, std::chrono::microseconds(2006));
  v1::PlannerSettings written;
  wire::SettingsToProto(options->planner, &written);
  auto again = wire::ApplySettings(written, v1::FilterSettings(), agent::AgentOptions());
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(again->planner.time_budget, std::chrono::microseconds(2006));
}

TEST(ProtoConvertTest, SettingsRoundTrip) {
  agent::AgentOptions options;
  options.planner.max_queries = 321;
  options.planner.time_budget = std::chrono::microseconds(12500);
  options.planner.exploration = 3.5;
  options.planner.action_widening_k = 2.0;
  options.planner.action_widening_alpha = 0.5;
  options.planner.observation_widening_k = 5.0;
  options.planner.observation_widening_alpha = 0.125;
  options.planner.particles_per_node = 40;
  options.planner.max_depth = 7;
  options.planner.max_backup = 0.25;
  options.planner.threads = 3;
  options.filter.num_particles = 200;
  options.filter.min_proposals = 3;
  options.planner.reward_ordered_widening = true;
  options.filter.hold_goal_particles = 1;
  options.filter.roughening = 0.05;
  options.filter.mirrored_start = true;
  options.filter.reseed_below = -2.5;
  v1::PlannerSettings proto;
  v1::FilterSettings filter;
  SettingsToProto(options.planner, &proto);
  FilterSettingsToProto(options.filter, &filter);
  EXPECT_EQ(proto.time_budget_ms(), 12.5);
  auto back = ApplySettings(proto, filter, {});
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->planner.max_queries, 321);
  EXPECT_EQ(back->planner.time_budget, std::chrono::microseconds(12500));
  EXPECT_EQ(back->planner.exploration, 3.5);
  EXPECT_EQ(back->planner.action_widening_k, 2.0);
  EXPECT_EQ(back->planner.action_widening_alpha, 0.5);
  EXPECT_EQ(back->planner.observation_widening_k, 5.0);
  EXPECT_EQ(back->planner.observation_widening_alpha, 0.125);
  EXPECT_EQ(back->planner.particles_per_node, 40);
  EXPECT_EQ(back->planner.max_depth, 7);
  EXPECT_EQ(back->planner.max_backup, 0.25);
  EXPECT_EQ(back->planner.threads, 3);
  EXPECT_EQ(back->filter.num_particles, 200);
  EXPECT_EQ(back->filter.min_proposals, 3);
  EXPECT_TRUE(back->planner.reward_ordered_widening);
  EXPECT_EQ(back->filter.hold_goal_particles, 1);
  EXPECT_EQ(back->filter.roughening, 0.05);
  EXPECT_TRUE(back->filter.mirrored_start);
  EXPECT_EQ(back->filter.reseed_below, -2.5);
  // The default reseed_below (-inf, never) survives the trip too.
  FilterSettingsToProto(belief::FilterOptions(), &filter);
  back = ApplySettings(proto, filter, {});
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->filter.reseed_below, -std::numeric_limits<double>::infinity());
}

TEST(ProtoConvertTest, TaskAndPlanRoundTrip) {
  domain::TaskOverrides task;
  task.extra_traps.push_back({1.0f, 0.3f, 0.1f});
  task.goal = domain::Region{0.5f, 0.2f, 0.1f};
  v1::TaskOverrides proto;
  TaskToProto(task, &proto);
  auto back = TaskFromProto(proto);
  ASSERT_TRUE(back.ok());
  ASSERT_EQ(back->extra_traps.size(), 1u);
  EXPECT_EQ(back->extra_traps[0].x, 1.0f);
  ASSERT_TRUE(back->goal.has_value());
  proto.mutable_extra_traps(0)->set_radius(-1);
  EXPECT_THAT(TaskFromProto(proto),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("task.extra_traps[0]")));
  v1::TaskOverrides crowded;
  for (int i = 0; i <= wire::kMaxExtraTraps; ++i) TaskToProto(task, &crowded);
  EXPECT_THAT(TaskFromProto(crowded),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("task.extra_traps: has 33 regions; at most 32")));

  planner::PlanResult plan;
  plan.action = 3;
  plan.queries = 42;
  plan.root_actions = {{3, 1.5, 7}};
  plan.truncated = true;
  v1::PlanResponse response;
  PlanToProto(plan, Eigen::Vector2f(0.1f, 0.2f), &response);
  const planner::PlanResult again = PlanFromProto(response);
  EXPECT_EQ(again.action, 3);
  EXPECT_EQ(again.queries, 42);
  EXPECT_EQ(again.root_actions[0].visits, 7);
  EXPECT_TRUE(again.truncated);
  EXPECT_EQ(response.action_vector_size(), 2);
}

// Found by fuzz_request: a server's elapsed_ms that no duration holds was cast to int64
// (undefined; INT64_MIN microseconds on x86).
TEST(ProtoConvertTest, PlanFromProtoReadsAnUnrepresentableElapsedTimeAsZero) {
  for (double ms : {std::nan(""), HUGE_VAL, -HUGE_VAL, 4.7e157, -5.0}) {
    v1::PlanResponse response;
    response.mutable_diagnostics()->set_elapsed_ms(ms);
    EXPECT_EQ(PlanFromProto(response).elapsed.count(), 0) << ms;
  }
  v1::PlanResponse response;
  response.mutable_diagnostics()->set_elapsed_ms(2.5);
  EXPECT_EQ(PlanFromProto(response).elapsed.count(), 2500);
}

}  // namespace
}  // namespace vts::wire
