// File: image_dataset_test.cc
// Pose-indexed image folders: the loader reads back exactly what the exporter wrote (with and
// without index.csv), and every bad folder gives a clear status naming the problem.
#include "core/domain/image_dataset.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/domain/light_dark.h"
#include "tests/testing/status_matchers.h"

namespace vts::domain {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using vts::testing::IsOk;
using vts::testing::StatusIs;

// A fresh, empty folder per test.
std::string Folder(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("vts_image_dataset_" + name);
  fs::remove_all(dir);
  return dir.string();
}

StateMatrix Poses(int n, uint64_t seed) {
  const LightDark ld;
  Rng rng(seed);
  StateMatrix poses;
  ld.SampleFreeStates(rng, n, poses);
  return poses;
}

TEST(ImageDatasetTest, FileNamesRoundTrip) {
  EXPECT_EQ(PoseFileName(4.25f, 0.4f, 1.5707964f), "4.2500_0.4000_1.5708.png");
  auto pose = ParsePoseFileName("4.2500_0.4000_1.5708.png");
  ASSERT_THAT(pose, IsOk());
  EXPECT_FLOAT_EQ((*pose)[0], 4.25f);
  EXPECT_FLOAT_EQ((*pose)[2], 1.5708f);
  EXPECT_THAT(ParsePoseFileName("1.0_2.0_3.0.JPG"), IsOk());
  EXPECT_THAT(ParsePoseFileName("1.0_2.0.png"), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(ParsePoseFileName("a_b_c.png"), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(ParsePoseFileName("1_2_3.txt"), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(ImageDatasetTest, LoaderReadsWhatTheExporterWrites) {
  const std::string dir = Folder("roundtrip");
  const HallwayRenderer renderer;
  const StateMatrix poses = Poses(25, 1);
  ASSERT_THAT(ExportImageDataset(renderer, poses, dir), IsOk());
  EXPECT_TRUE(fs::exists(fs::path(dir) / "index.csv"));
  auto loaded = LoadImageDataset(dir);
  ASSERT_THAT(loaded, IsOk());
  ASSERT_EQ(loaded->size(), 25u);
  for (int i = 0; i < poses.rows(); ++i) {
    const PoseImage& p = (*loaded)[i];
    EXPECT_EQ(p.state[0], poses(i, 0));  // index.csv keeps full float precision
    EXPECT_EQ(p.state[1], poses(i, 1));
    EXPECT_EQ(p.state[2], poses(i, 2));
    EXPECT_EQ(p.image.height, 32);
    EXPECT_EQ(p.image.channels, 3);
    EXPECT_EQ(p.image.pixels, renderer.Render(poses(i, 0), poses(i, 1), poses(i, 2)));
  }
}

TEST(ImageDatasetTest, WithoutAnIndexTheFileNamesGiveThePoses) {
  const std::string dir = Folder("names");
  const HallwayRenderer renderer;
  const StateMatrix poses = Poses(10, 2);
  ASSERT_THAT(ExportImageDataset(renderer, poses, dir), IsOk());
  fs::remove(fs::path(dir) / "index.csv");
  auto loaded = LoadImageDataset(dir);
  ASSERT_THAT(loaded, IsOk());
  ASSERT_EQ(loaded->size(), 10u);
  for (const PoseImage& p : *loaded) {  // file-name order; match each to its pose
    bool found = false;
    for (int i = 0; i < poses.rows() && !found; ++i) {
      if ((p.state - poses.row(i).transpose()).cwiseAbs().maxCoeff() <= 6e-5f) {
        found = true;
        EXPECT_EQ(p.image.pixels, renderer.Render(poses(i, 0), poses(i, 1), poses(i, 2)));
      }
    }
    EXPECT_TRUE(found) << p.state.transpose();
  }
}

TEST(ImageDatasetTest, ExportRejectsPosesWithTheSameName) {
  StateMatrix poses(2, 3);
  poses << 1.0f, 1.0f, 0.0f, 1.00001f, 1.0f, 0.0f;
  EXPECT_THAT(ExportImageDataset(HallwayRenderer(), poses, Folder("dup")),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("1.0000_1.0000_0.0000")));
}

TEST(ImageDatasetTest, MissingAndEmptyFolders) {
  EXPECT_THAT(LoadImageDataset("/nonexistent/vts/images"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("does not exist")));
  const std::string dir = Folder("empty");
  fs::create_directories(dir);
  EXPECT_THAT(LoadImageDataset(dir),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no images")));
}

TEST(ImageDatasetTest, UnreadableImage) {
  const std::string dir = Folder("garbage");
  fs::create_directories(dir);
  std::ofstream(fs::path(dir) / "1.0000_1.0000_0.0000.png") << "not a png";
  EXPECT_THAT(LoadImageDataset(dir),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("cannot read image")));
}

TEST(ImageDatasetTest, WrongImageSize) {
  const std::string dir = Folder("size");
  fs::create_directories(dir);
  cv::imwrite((fs::path(dir) / "1.0000_1.0000_0.0000.png").string(),
              cv::Mat(16, 16, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_THAT(LoadImageDataset(dir),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("expected 32x32")));
  ImageDatasetOptions sixteen;
  sixteen.height = sixteen.width = 16;
  auto loaded = LoadImageDataset(dir, sixteen);
  ASSERT_THAT(loaded, IsOk());
  EXPECT_EQ((*loaded)[0].image.pixels[0], 3);  // BGR on disk → RGB in memory
}

TEST(ImageDatasetTest, UnparseableNameAndBadIndex) {
  const std::string dir = Folder("badname");
  fs::create_directories(dir);
  cv::imwrite((fs::path(dir) / "hallway.png").string(), cv::Mat(32, 32, CV_8UC3));
  EXPECT_THAT(LoadImageDataset(dir),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("hallway.png")));
  std::ofstream(fs::path(dir) / "index.csv") << "file,x,y,theta\nhallway.png,1.0,oops,0\n";
  EXPECT_THAT(LoadImageDataset(dir),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("index.csv:2")));
  std::ofstream(fs::path(dir) / "index.csv") << "file,x,y,theta\nhallway.png,1.0,0.5,0\n";
  EXPECT_THAT(LoadImageDataset(dir), IsOk());  // an index lets any file name through
  std::ofstream(fs::path(dir) / "index.csv") << "file,x,y,theta\nmissing.png,1.0,0.5,0\n";
  EXPECT_THAT(LoadImageDataset(dir),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("missing.png")));
}

}  // namespace
}  // namespace vts::domain
