// File: image_header.h
// EncodedImageShape: the height, width, channel count and sample depth a PNG (IHDR) or JPEG (the
// first SOFn frame header) declares, read from its first bytes without decoding, so that an image
// whose header does not match the model's shape is refused before a decoder allocates anything.
// The decoders (libpng, libjpeg through OpenCV) size their output from exactly these fields.
#pragma once

#include <cstdint>
#include <string_view>

#include "absl/status/statusor.h"

namespace vts::wire {

struct ImageHeader {
  int64_t height = 0;
  int64_t width = 0;
  int channels = 0;  // after decoding: 1 gray, 2 gray+alpha, 3 colour, 4 colour+alpha / CMYK
  int bits = 0;      // per sample
};

// INVALID_ARGUMENT when `data` does not start with a well-formed header of that format.
absl::StatusOr<ImageHeader> PngHeader(std::string_view data);
absl::StatusOr<ImageHeader> JpegHeader(std::string_view data);

}  // namespace vts::wire
