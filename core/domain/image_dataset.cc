// File: image_dataset.cc
// Exporter and loader for pose-indexed image folders. The index stores poses with 9 significant
// digits so a round trip is exact in float; file names carry 4 decimals, enough to identify a pose.
#include "core/domain/image_dataset.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"

namespace vts::domain {
namespace fs = std::filesystem;
namespace {

constexpr char kIndexName[] = "index.csv";

bool IsImageName(absl::string_view name) {
  return absl::EndsWithIgnoreCase(name, ".png") || absl::EndsWithIgnoreCase(name, ".jpg") ||
         absl::EndsWithIgnoreCase(name, ".jpeg");
}

absl::StatusOr<Observation> ReadImage(const fs::path& path, const ImageDatasetOptions& options) {
  const cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) {
    return absl::DataLossError(absl::StrCat("cannot read image '", path.string(), "'"));
  }
  if (bgr.rows != options.height || bgr.cols != options.width) {
    return absl::InvalidArgumentError(absl::StrCat("image '", path.string(), "' is ", bgr.cols,
                                                   "x", bgr.rows, "; expected ", options.width,
                                                   "x", options.height));
  }
  Observation o;
  o.height = bgr.rows;
  o.width = bgr.cols;
  o.channels = 3;
  o.pixels.resize(static_cast<size_t>(o.height) * o.width * 3);
  cv::Mat rgb(o.height, o.width, CV_8UC3, o.pixels.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return o;
}

}  // namespace

std::string PoseFileName(float x, float y, float theta) {
  return absl::StrFormat("%.4f_%.4f_%.4f.png", x, y, theta);
}

absl::StatusOr<Eigen::Vector3f> ParsePoseFileName(absl::string_view file_name) {
  const size_t dot = file_name.rfind('.');
  if (dot == absl::string_view::npos || !IsImageName(file_name)) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", file_name, "' is not a .png/.jpg image name of the form x_y_theta.png"));
  }
  const std::vector<absl::string_view> parts = absl::StrSplit(file_name.substr(0, dot), '_');
  Eigen::Vector3f pose;
  bool ok = parts.size() == 3;
  for (size_t k = 0; ok && k < 3; ++k) ok = absl::SimpleAtof(parts[k], &pose[k]);
  if (!ok) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot parse a pose from '", file_name, "': expected <x>_<y>_<theta>.png"));
  }
  return pose;
}

absl::Status ExportImageDataset(const HallwayRenderer& renderer, const StateMatrix& poses,
                                const std::string& folder) {
  if (poses.cols() != 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("poses have ", poses.cols(), " columns; expected (x, y, theta)"));
  }
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) {
    return absl::InternalError(absl::StrCat("cannot create '", folder, "': ", error.message()));
  }
  std::ofstream index(fs::path(folder) / kIndexName);
  if (!index) return absl::InternalError(absl::StrCat("cannot write ", folder, "/", kIndexName));
  index << "file,x,y,theta\n";
  std::set<std::string> names;
  const int size = renderer.size();
  cv::Mat rgb(size, size, CV_8UC3), bgr;
  for (int i = 0; i < poses.rows(); ++i) {
    const float x = poses(i, 0), y = poses(i, 1), theta = poses(i, 2);
    const std::string name = PoseFileName(x, y, theta);
    if (!names.insert(name).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("poses ", i, " and an earlier one both round to '", name, "'"));
    }
    renderer.Render(x, y, theta, rgb.data);
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    const fs::path path = fs::path(folder) / name;
    if (!cv::imwrite(path.string(), bgr)) {
      return absl::InternalError(absl::StrCat("cannot write '", path.string(), "'"));
    }
    index << absl::StrFormat("%s,%.9g,%.9g,%.9g\n", name, x, y, theta);
  }
  index.close();
  if (!index) return absl::InternalError(absl::StrCat("error writing ", folder, "/", kIndexName));
  return absl::OkStatus();
}

absl::StatusOr<std::vector<PoseImage>> LoadImageDataset(const std::string& folder,
                                                        const ImageDatasetOptions& options) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) {
    return absl::NotFoundError(absl::StrCat("image folder '", folder, "' does not exist"));
  }
  std::vector<std::pair<std::string, Eigen::Vector3f>> entries;
  const fs::path index_path = fs::path(folder) / kIndexName;
  if (fs::exists(index_path, error)) {
    std::ifstream index(index_path);
    std::string line;
    int line_number = 0;
    while (std::getline(index, line)) {
      ++line_number;
      const absl::string_view text = absl::StripAsciiWhitespace(line);
      if (text.empty() || (line_number == 1 && absl::StartsWith(text, "file"))) continue;
      const std::vector<absl::string_view> f = absl::StrSplit(text, ',');
      Eigen::Vector3f pose;
      bool ok = f.size() == 4 && !f[0].empty();
      for (size_t k = 0; ok && k < 3; ++k) {
        ok = absl::SimpleAtof(absl::StripAsciiWhitespace(f[k + 1]), &pose[k]);
      }
      if (!ok) {
        return absl::InvalidArgumentError(absl::StrCat(index_path.string(), ":", line_number,
                                                       ": expected file,x,y,theta, got '", text,
                                                       "'"));
      }
      entries.emplace_back(std::string(f[0]), pose);
    }
  } else {
    for (const fs::directory_entry& e : fs::directory_iterator(folder, error)) {
      const std::string name = e.path().filename().string();
      if (!e.is_regular_file() || !IsImageName(name)) continue;
      auto pose = ParsePoseFileName(name);
      if (!pose.ok()) return pose.status();
      entries.emplace_back(name, *pose);
    }
    std::sort(entries.begin(), entries.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  if (entries.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("image folder '", folder,
                                                   "' holds no images (and no index.csv rows)"));
  }
  std::vector<PoseImage> out;
  out.reserve(entries.size());
  for (const auto& [name, pose] : entries) {
    auto image = ReadImage(fs::path(folder) / name, options);
    if (!image.ok()) return image.status();
    out.push_back(PoseImage{pose, std::move(*image)});
  }
  return out;
}

}  // namespace vts::domain
