// File: image_header_test.cc
// Headers read from real encoder output (OpenCV) agree with the image; forged headers (a huge
// declared size in a few bytes) are read without decoding; truncated or malformed headers are
// refused with the format named.
#include "wire/image_header.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "tests/testing/status_matchers.h"

namespace vts::wire {
namespace {

using ::testing::HasSubstr;
using vts::testing::StatusIs;

std::string Encode(const char* extension, const cv::Mat& image) {
  std::vector<uchar> bytes;
  EXPECT_TRUE(cv::imencode(extension, image, bytes));
  return std::string(bytes.begin(), bytes.end());
}

TEST(ImageHeaderTest, PngHeaderMatchesTheEncodedImage) {
  auto colour = PngHeader(Encode(".png", cv::Mat(5, 7, CV_8UC3, cv::Scalar(1, 2, 3))));
  ASSERT_TRUE(colour.ok()) << colour.status();
  EXPECT_EQ(colour->height, 5);
  EXPECT_EQ(colour->width, 7);
  EXPECT_EQ(colour->channels, 3);
  EXPECT_EQ(colour->bits, 8);
  auto gray = PngHeader(Encode(".png", cv::Mat(4, 2, CV_8UC1, cv::Scalar(9))));
  ASSERT_TRUE(gray.ok()) << gray.status();
  EXPECT_EQ(gray->channels, 1);
  auto deep = PngHeader(Encode(".png", cv::Mat(3, 3, CV_16UC4, cv::Scalar(1, 2, 3, 4))));
  ASSERT_TRUE(deep.ok()) << deep.status();
  EXPECT_EQ(deep->channels, 4);
  EXPECT_EQ(deep->bits, 16);
}

TEST(ImageHeaderTest, JpegHeaderMatchesTheEncodedImage) {
  for (const std::vector<int>& params : {std::vector<int>{}, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}}) {
    std::vector<uchar> bytes;
    ASSERT_TRUE(
        cv::imencode(".jpg", cv::Mat(9, 16, CV_8UC3, cv::Scalar(50, 60, 70)), bytes, params));
    auto header = JpegHeader(std::string(bytes.begin(), bytes.end()));
    ASSERT_TRUE(header.ok()) << header.status();
    EXPECT_EQ(header->height, 9);
    EXPECT_EQ(header->width, 16);
    EXPECT_EQ(header->channels, 3);
    EXPECT_EQ(header->bits, 8);
  }
}

TEST(ImageHeaderTest, ForgedHugePngIsReadFromItsHeaderOnly) {
  std::string png = Encode(".png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(0)));
  const char huge[4] = {0, 0, 0x75, 0x30};  // 30000
  png.replace(16, 4, huge, 4);
  png.replace(20, 4, huge, 4);
  auto header = PngHeader(png);
  ASSERT_TRUE(header.ok()) << header.status();
  EXPECT_EQ(header->height, 30000);
  EXPECT_EQ(header->width, 30000);
}

TEST(ImageHeaderTest, MalformedHeadersAreRefused) {
  const std::string png = Encode(".png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(0)));
  const std::string jpeg = Encode(".jpg", cv::Mat(2, 2, CV_8UC3, cv::Scalar(0)));
  for (size_t cut : {0, 7, 20, 28}) {
    EXPECT_THAT(PngHeader(png.substr(0, cut)),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("PNG")))
        << cut;
  }
  for (size_t cut : {0, 1, 2, 3, 10, 40}) {
    EXPECT_THAT(JpegHeader(jpeg.substr(0, cut)),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("JPEG")))
        << cut;
  }
  EXPECT_THAT(PngHeader(jpeg),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("signature")));
  EXPECT_THAT(JpegHeader(png), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("start")));
  std::string bad_chunk = png;
  bad_chunk[12] = 'X';
  EXPECT_THAT(PngHeader(bad_chunk),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("IHDR")));
  // A segment whose length runs past the data must not be followed.
  const std::string overrun("\xFF\xD8\xFF\xE0\xFF\xFF", 6);
  EXPECT_THAT(JpegHeader(overrun),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("overruns")));
  // A scan before any frame header.
  const std::string scan_first("\xFF\xD8\xFF\xDA\x00\x02", 6);
  EXPECT_THAT(JpegHeader(scan_first),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("before a frame header")));
}

}  // namespace
}  // namespace vts::wire
