// File: image_fuzzer.cc
// fuzz_image: an observation image as a client sends it, through the header readers
// (wire/image_header.h), the limits (wire/limits.h) and the decode (OpenCV's libpng and libjpeg
// behind wire::ObservationFromProto), against the shape of every hosted model. Input: one control
// byte, then the image's bytes. Control bits 0-1: the encoding (RAW_RGB8, PNG, JPEG, or an unknown
// value); bit 2: declare the model's height and width in the message (else leave them 0); bit 3:
// recompute every PNG chunk's CRC first, so that mutated pixels reach libpng's decoder instead of
// its checksum test. Invariants: the header readers never read past the data; an image is either a
// clean INVALID_ARGUMENT or exactly the model's shape; a header that does not declare the model's
// shape is never decoded.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_env.h"
#include "wire/image_header.h"
#include "wire/limits.h"

namespace vts::fuzz {
namespace {

uint32_t ReadBigEndian(const std::string& s, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<uint8_t>(s[at + i]);
  return v;
}

// PNG: signature, then chunks of length(4) type(4) data(length) crc(4).
void FixPngCrcs(std::string& png) {
  size_t at = 8;
  while (at + 12 <= png.size()) {
    const uint32_t length = ReadBigEndian(png, at);
    if (length > png.size() - at - 12) return;
    const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(png.data() + at + 4), length + 4);
    for (int i = 0; i < 4; ++i) png[at + 8 + length + i] = static_cast<char>(crc >> (24 - 8 * i));
    at += 12 + length;
  }
}

void CheckHeader(const absl::StatusOr<wire::ImageHeader>& header, const char* where) {
  CheckCleanError(header.status(), {absl::StatusCode::kInvalidArgument}, where);
  if (header.ok() && (header->height < 0 || header->width < 0 || header->channels < 0 ||
                      header->channels > 255 || header->bits < 0 || header->bits > 255)) {
    Fail(absl::StrCat(where, ": impossible header values"));
  }
}

void CheckImage(uint8_t control, std::string bytes) {
  if (control & 8) FixPngCrcs(bytes);

  const absl::StatusOr<wire::ImageHeader> png = wire::PngHeader(bytes);
  const absl::StatusOr<wire::ImageHeader> jpeg = wire::JpegHeader(bytes);
  CheckHeader(png, "PngHeader");
  CheckHeader(jpeg, "JpegHeader");

  static constexpr v1::Image::Encoding kEncodings[] = {v1::Image::RAW_RGB8, v1::Image::PNG,
                                                        v1::Image::JPEG,
                                                        static_cast<v1::Image::Encoding>(7)};
  const v1::Image::Encoding encoding = kEncodings[control & 3];
  for (const std::shared_ptr<const server::ModelEntry>& hosted : HostedModels()) {
    const server::ModelEntry& entry = *hosted;
    const domain::DomainSpec& spec = entry.default_domain->spec();
    v1::Observation proto;
    v1::Image* image = proto.mutable_image();
    image->set_encoding(encoding);
    image->set_data(bytes);
    if (control & 4 || encoding == v1::Image::RAW_RGB8) {
      image->set_height(spec.image_height);
      image->set_width(spec.image_width);
      image->set_channels(spec.image_channels);
    }
    absl::StatusOr<Observation> o = wire::ObservationFromProto(proto, spec);
    CheckCleanError(o.status(), {absl::StatusCode::kInvalidArgument}, "ObservationFromProto");
    if (!o.ok()) continue;
    if (spec.image_height == 0) Fail("an image was accepted by a vector model");
    if (o->height != spec.image_height || o->width != spec.image_width || o->channels != 3 ||
        o->pixels.size() != static_cast<size_t>(spec.image_height) * spec.image_width * 3) {
      Fail("an accepted image has the wrong shape");
    }
    if (encoding == v1::Image::PNG || encoding == v1::Image::JPEG) {
      const absl::StatusOr<wire::ImageHeader>& header = encoding == v1::Image::PNG ? png : jpeg;
      if (bytes.size() > wire::kMaxEncodedImageBytes || !header.ok() ||
          header->height != spec.image_height || header->width != spec.image_width ||
          header->bits != 8) {
        Fail("an image was decoded although its header does not declare the model's shape");
      }
    }
    if (!entry.default_domain->ValidateObservation(*o).ok()) Fail("the domain refuses an accepted image");
    if (!entry.model->Encode(*o).ok()) Fail("the model refuses an accepted image");
  }
}

}  // namespace
}  // namespace vts::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) { return vts::fuzz::InitializeTarget(); }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return vts::fuzz::WithControlByte(data, size, vts::fuzz::CheckImage);
}
