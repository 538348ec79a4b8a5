// File: image_header.cc
// PNG: 8-byte signature, then the IHDR chunk must come first (length 13): width, height (4 bytes
// big-endian each), bit depth, colour type. JPEG: SOI, then marker segments (FF xx, 2-byte
// big-endian length including itself) until a start-of-frame marker (C0-CF except C4 DHT, C8 JPG,
// CC DAC): precision, height, width, component count. Reaching the scan (DA) or the end first is an
// error. Every read is bounds-checked against `data`.
#include "wire/image_header.h"

#include "absl/strings/str_cat.h"

namespace vts::wire {
namespace {

uint32_t BigEndian(std::string_view data, size_t at, int bytes) {
  uint32_t value = 0;
  for (int i = 0; i < bytes; ++i) value = (value << 8) | static_cast<uint8_t>(data[at + i]);
  return value;
}

absl::Status Malformed(const char* format, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat("is not a well-formed ", format, ": ", what));
}

}  // namespace

absl::StatusOr<ImageHeader> PngHeader(std::string_view data) {
  constexpr std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);
  if (data.substr(0, 8) != kSignature) return Malformed("PNG", "no PNG signature");
  if (data.size() < 8 + 8 + 13) return Malformed("PNG", "too short for an IHDR chunk");
  if (BigEndian(data, 8, 4) != 13 || data.substr(12, 4) != "IHDR") {
    return Malformed("PNG", "the first chunk is not a 13-byte IHDR");
  }
  ImageHeader header;
  header.width = BigEndian(data, 16, 4);
  header.height = BigEndian(data, 20, 4);
  header.bits = static_cast<uint8_t>(data[24]);
  switch (static_cast<uint8_t>(data[25])) {
    case 0:
      header.channels = 1;
      break;
    case 2:
    case 3:  // palette entries are colours
      header.channels = 3;
      break;
    case 4:
      header.channels = 2;
      break;
    case 6:
      header.channels = 4;
      break;
    default:
      return Malformed("PNG", absl::StrCat("unknown colour type ", static_cast<uint8_t>(data[25])));
  }
  return header;
}

absl::StatusOr<ImageHeader> JpegHeader(std::string_view data) {
  if (data.size() < 2 || static_cast<uint8_t>(data[0]) != 0xFF ||
      static_cast<uint8_t>(data[1]) != 0xD8) {
    return Malformed("JPEG", "no start-of-image marker");
  }
  size_t at = 2;
  while (true) {
    if (at + 2 > data.size()) return Malformed("JPEG", "ends before a frame header");
    if (static_cast<uint8_t>(data[at]) != 0xFF) {
      return Malformed("JPEG", absl::StrCat("no marker at byte ", at));
    }
    const uint8_t marker = static_cast<uint8_t>(data[at + 1]);
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    at += 2;
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length field
    if (marker == 0xD9 || marker == 0xDA) {
      return Malformed("JPEG", "the scan or the end comes before a frame header");
    }
    if (at + 2 > data.size()) return Malformed("JPEG", "ends inside a segment length");
    const uint32_t length = BigEndian(data, at, 2);
    if (length < 2 || at + length > data.size()) {
      return Malformed("JPEG", absl::StrCat("segment at byte ", at - 2, " overruns the data"));
    }
    const bool frame =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (length < 8) return Malformed("JPEG", "frame header too short");
      ImageHeader header;
      header.bits = static_cast<uint8_t>(data[at + 2]);
      header.height = BigEndian(data, at + 3, 2);
      header.width = BigEndian(data, at + 5, 2);
      header.channels = static_cast<uint8_t>(data[at + 7]);
      return header;
    }
    at += length;
  }
}

}  // namespace vts::wire
