// File: manifest_fields.h
// Checked reading of a bundle's manifest.json: the one place where manifest JSON becomes values.
// A manifest is a file an operator drops into a running server's repository, and nlohmann::json's
// own accessors are not safe on it: value() and get<>() throw type_error on a value of another
// kind ("domain": 1 ended the server), operator[] on a missing key of a const object is undefined,
// get<int>() silently wraps 4294967297 to 1, and copying or dumping a deeply nested value recurses.
// So every field is read through these: each checks presence, kind and range and returns
// INVALID_ARGUMENT naming the field's path and the rule, e.g.
//   architecture.latent_dim is "8"; must be an integer in [1, 65536]
// ParseManifest reads the file itself, bounded in size and nesting. Nothing here throws.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace vts::models {

inline constexpr size_t kMaxManifestBytes = size_t{16} << 20;
inline constexpr int kMaxManifestDepth = 32;
// The range of a float field: any finite number a float holds.
inline constexpr double kFloatMax = std::numeric_limits<float>::max();

// `file` parsed: NOT_FOUND when it cannot be opened; DATA_LOSS when it is not JSON or not a JSON
// object; INVALID_ARGUMENT when larger than kMaxManifestBytes or nested deeper than
// kMaxManifestDepth. Messages start with `file`.
absl::StatusOr<nlohmann::json> ParseManifest(const std::string& file);

// A short description of a value for an error message, never the whole of a container: a scalar
// as JSON (a string cut to 40 characters), "an array of N" or "an object" otherwise.
std::string DescribeJson(const nlohmann::json& v);

// One value, named `path` in the messages ("<path> is <value>; must be <rule>").
absl::StatusOr<std::string> JsonString(const nlohmann::json& v, absl::string_view path);
absl::StatusOr<bool> JsonBool(const nlohmann::json& v, absl::string_view path);
// An integer (1.0 is not one) in [min, max].
absl::StatusOr<int64_t> JsonInt(const nlohmann::json& v, absl::string_view path, int64_t min,
                                int64_t max);
// A number, integer or not, in [min, max]; [-kFloatMax, kFloatMax] reads "a finite number".
absl::StatusOr<double> JsonNumber(const nlohmann::json& v, absl::string_view path,
                                  double min = -kFloatMax, double max = kFloatMax);

// One JSON object of a manifest and where it is ("" for the root, "architecture", ...). It refers
// to the JSON, which must outlive it.
class ManifestObject {
 public:
  // INVALID_ARGUMENT "<path> is <value>; must be an object" unless `j` is one.
  static absl::StatusOr<ManifestObject> Of(const nlohmann::json& j, std::string path);

  const nlohmann::json& json() const { return *json_; }
  // "architecture.z_obs" for key "z_obs" of "architecture"; the key alone at the root.
  std::string PathOf(absl::string_view key) const;
  // The member, or nullptr when absent.
  const nlohmann::json* Find(absl::string_view key) const;

  // Required members: "<path> is missing; must be <rule>" when absent.
  absl::StatusOr<std::string> String(absl::string_view key) const;
  absl::StatusOr<bool> Bool(absl::string_view key) const;
  absl::StatusOr<int64_t> Int(absl::string_view key, int64_t min, int64_t max) const;
  absl::StatusOr<ManifestObject> Object(absl::string_view key) const;
  // An array of min_size..max_size integers, each in [min, max] ("<path>[i] is ..." for an entry).
  absl::StatusOr<std::vector<int64_t>> IntArray(absl::string_view key, size_t min_size,
                                                size_t max_size, int64_t min, int64_t max) const;
  // An array of exactly `size` numbers, each in [min, max].
  absl::StatusOr<std::vector<double>> NumberArray(absl::string_view key, size_t size,
                                                  double min = -kFloatMax,
                                                  double max = kFloatMax) const;

  // Optional members: `fallback` when absent, an error when present and of another kind.
  absl::StatusOr<std::string> OptionalString(absl::string_view key, std::string fallback) const;
  absl::StatusOr<bool> OptionalBool(absl::string_view key, bool fallback) const;

 private:
  ManifestObject(const nlohmann::json* j, std::string path) : json_(j), path_(std::move(path)) {}
  const nlohmann::json* json_;
  std::string path_;
};

}  // namespace vts::models
