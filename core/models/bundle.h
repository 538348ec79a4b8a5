// File: bundle.h
// A model bundle is a folder models/<name>/<version>/ holding manifest.json (domain, architecture,
// normalization constants, training metadata, optional agent defaults, the list of tensors with
// their shapes) and a weights file in a small torch-free binary format: magic "VTSWGT01", tensor
// count, then per tensor its name, rank, dims and float32 data, and a trailing FNV-1a checksum of
// everything before it.
// ReadBundle validates the files (missing, truncated, corrupt, shapes against the manifest) and
// returns a clear status; interpreting the architecture is the concrete model's job.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/models/mlp.h"

namespace vts::models {

struct Tensor {
  std::vector<int64_t> shape;
  std::vector<float> data;  // row-major, product(shape) values
};

using TensorMap = std::map<std::string, Tensor>;

struct Bundle {
  std::string path;         // the folder it was read from
  nlohmann::json manifest;  // parsed manifest.json
  TensorMap tensors;
};

inline constexpr char kManifestFile[] = "manifest.json";
inline constexpr char kWeightsFile[] = "weights.bin";
// The manifest's optional per-model agent configuration (core/agent/tuned_options.h).
inline constexpr char kAgentDefaultsKey[] = "agent_defaults";

// Writes `tensors` to a weights file.
absl::Status WriteWeights(const std::string& file, const TensorMap& tensors);
// Reads a weights file: NOT_FOUND when missing, DATA_LOSS when truncated or the checksum fails.
absl::StatusOr<TensorMap> ReadWeights(const std::string& file);

// Writes manifest.json (with a "tensors" entry listing every tensor's shape, added here) and the
// weights file into `dir`, creating it.
absl::Status WriteBundle(const std::string& dir, nlohmann::json manifest, const TensorMap& tensors);

// Reads and checks a bundle folder: NOT_FOUND for a missing folder, manifest or weights file;
// DATA_LOSS for unparsable JSON or a damaged weights file; INVALID_ARGUMENT for a manifest field
// of the wrong kind or out of range (domain, weights.file, weights.tensors: the message names the
// file, the field and the rule), when the weights do not match the manifest's tensor list (names
// or shapes) or `expected_domain` (if not empty) differs. Like every reader of a manifest, it
// reads the fields through core/models/manifest_fields.h and throws nothing.
absl::StatusOr<Bundle> ReadBundle(const std::string& dir, const std::string& expected_domain = "");

// The manifest's architecture.type, by which LoadModel picks the concrete model;
// INVALID_ARGUMENT unless architecture is an object and type a string.
absl::StatusOr<std::string> ArchitectureType(const nlohmann::json& manifest);

// The concrete models' reading of their architecture: the list of layer widths `key` of the
// manifest's "architecture" object, at least `min_size` and at most 65 of them, each an integer in
// [1, 65536]; INVALID_ARGUMENT naming the key (or the entry) and the rule otherwise.
absl::StatusOr<std::vector<int>> ReadWidths(const nlohmann::json& architecture, const char* key,
                                            size_t min_size);

// Their reading of their normalization constants: the array `key` of the manifest's
// "normalization" object, exactly `size` finite numbers, into out[0..size) (untouched on error);
// INVALID_ARGUMENT naming the key (or the entry) and the rule otherwise.
absl::Status ReadNormalization(const nlohmann::json& normalization, const char* key, int size,
                               float* out);

// Their building of one network from the weights: the layers "<net>.<i>.weight" [dims[i+1],
// dims[i]] and "<net>.<i>.bias" [dims[i+1]] appended to `mlp`, every layer but the last (linear)
// with `hidden`; INVALID_ARGUMENT naming a tensor that is missing or of another shape.
absl::Status BuildMlp(const TensorMap& tensors, const std::string& net, const std::vector<int>& dims,
                      Activation hidden, Mlp& mlp);

// Tensor names and shapes, as an architecture lists what inference needs.
using TensorShapes = std::vector<std::pair<std::string, std::vector<int64_t>>>;

// The tensors BuildMlp reads for the network `net` of widths `dims`, appended to `out`.
void AppendMlpShapes(const std::string& net, const std::vector<int>& dims, TensorShapes& out);

// Summary of one bundle found under a models directory.
struct BundleInfo {
  std::string name;     // "<name>/<version>", relative to the models directory
  std::string path;     // the folder
  std::string domain;
  nlohmann::json training;  // the manifest's training metadata (may be null)
};

// Lists models_dir/<name>/<version>/manifest.json entries, sorted by name. A manifest that does not
// parse, or whose domain is not a string, is listed all the same (domain empty), so that loading
// it fails loudly instead of the bundle silently not existing. Folders whose name starts with '.' are skipped (a version being
// copied in). NOT_FOUND if models_dir is missing.
absl::StatusOr<std::vector<BundleInfo>> ListBundles(const std::string& models_dir);

}  // namespace vts::models
