// File: image_dataset.h
// Pose-indexed image folders (docs/method.md §3.1): the format in which a user can bring real
// captured Light-Dark images, and in which the renderer exports its own. A folder holds PNG (or
// JPEG) files named `<x>_<y>_<θ>.png` (4 decimals) and, optionally, an `index.csv` with header
// `file,x,y,theta` giving full-precision poses; the loader prefers the index and otherwise parses
// the file names. Images are RGB8 HWC in memory (OpenCV's BGR only on disk).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/domain/hallway_renderer.h"
#include "core/types.h"

namespace vts::domain {

struct PoseImage {
  Eigen::Vector3f state;  // (x, y, θ)
  Observation image;      // RGB8, height×width×3
};

// "<x>_<y>_<θ>.png" with 4 decimals, e.g. "4.2500_0.4000_1.5708.png".
std::string PoseFileName(float x, float y, float theta);
// The pose in a name made by PoseFileName (any of .png/.jpg/.jpeg); INVALID_ARGUMENT otherwise.
absl::StatusOr<Eigen::Vector3f> ParsePoseFileName(absl::string_view file_name);

// Renders every row (x, y, θ) of `poses` noise-free and writes the PNGs plus index.csv into
// `folder` (created if missing). INVALID_ARGUMENT when two poses round to the same file name;
// INTERNAL when a file cannot be written.
absl::Status ExportImageDataset(const HallwayRenderer& renderer, const StateMatrix& poses,
                                const std::string& folder);

struct ImageDatasetOptions {
  int height = 32, width = 32;  // every image must have this size (no silent resizing)
};

// Reads a folder written by ExportImageDataset or by hand, in index order (else file-name order).
// NOT_FOUND for a missing folder, INVALID_ARGUMENT for an empty folder, a bad index line, an
// unparseable name or a wrong image size, DATA_LOSS for an unreadable image; the message names it.
absl::StatusOr<std::vector<PoseImage>> LoadImageDataset(const std::string& folder,
                                                        const ImageDatasetOptions& options = {});

}  // namespace vts::domain
