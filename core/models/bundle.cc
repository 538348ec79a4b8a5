#include "core/models/bundle.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/models/manifest_fields.h"
#include "core/util/status_macros.h"

namespace vts::models {
namespace {

namespace fs = std::filesystem;
constexpr char kMagic[8] = {'V', 'T', 'S', 'W', 'G', 'T', '0', '1'};
constexpr int64_t kMaxElements = int64_t{1} << 28;
constexpr size_t kMaxLayers = 64;  // per network, in a manifest's architecture
constexpr int64_t kMaxWidth = 65536;

uint64_t Fnv1a(const char* data, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

template <typename T>
void Put(std::string& buf, T value) {
  buf.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// Bounds-checked reader over the file contents; every failure is truncation.
class Reader {
 public:
  Reader(const std::string& buf, size_t end) : buf_(buf), end_(end) {}
  template <typename T>
  bool Get(T& value) {
    if (pos_ + sizeof(T) > end_) return false;
    std::memcpy(&value, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool GetBytes(void* out, size_t n) {
    if (n > end_ - pos_) return false;
    std::memcpy(out, buf_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  size_t pos() const { return pos_; }

 private:
  const std::string& buf_;
  size_t end_;
  size_t pos_ = 0;
};

std::string ShapeString(const std::vector<int64_t>& shape) {
  return absl::StrCat("[", absl::StrJoin(shape, ", "), "]");
}

}  // namespace

absl::Status WriteWeights(const std::string& file, const TensorMap& tensors) {
  std::string buf(kMagic, sizeof(kMagic));
  Put<uint32_t>(buf, static_cast<uint32_t>(tensors.size()));
  for (const auto& [name, t] : tensors) {
    Put<uint32_t>(buf, static_cast<uint32_t>(name.size()));
    buf += name;
    Put<uint32_t>(buf, static_cast<uint32_t>(t.shape.size()));
    for (int64_t d : t.shape) Put<int64_t>(buf, d);
    buf.append(reinterpret_cast<const char*>(t.data.data()), t.data.size() * sizeof(float));
  }
  Put<uint64_t>(buf, Fnv1a(buf.data(), buf.size()));
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("could not write weights file ", file));
  return absl::OkStatus();
}

absl::StatusOr<TensorMap> ReadWeights(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("weights file ", file, " not found"));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string buf = ss.str();
  const auto truncated = [&file](const std::string& what) {
    return absl::DataLossError(absl::StrCat("weights file ", file, " is truncated (", what, ")"));
  };
  if (buf.size() < sizeof(kMagic) + sizeof(uint32_t) + sizeof(uint64_t)) return truncated("header");
  if (std::memcmp(buf.data(), kMagic, sizeof(kMagic)) != 0) {
    return absl::DataLossError(absl::StrCat("weights file ", file, " has a bad magic number"));
  }
  const size_t body = buf.size() - sizeof(uint64_t);
  Reader r(buf, body);
  char magic[sizeof(kMagic)];
  r.GetBytes(magic, sizeof(kMagic));
  uint32_t count = 0;
  r.Get(count);
  TensorMap tensors;
  for (uint32_t t = 0; t < count; ++t) {
    uint32_t name_len = 0, rank = 0;
    if (!r.Get(name_len) || name_len > 4096) return truncated("tensor name");
    std::string name(name_len, '\0');
    if (!r.GetBytes(name.data(), name_len) || !r.Get(rank) || rank > 8) return truncated(name);
    Tensor tensor;
    int64_t elements = 1;
    for (uint32_t k = 0; k < rank; ++k) {
      int64_t d = 0;
      if (!r.Get(d) || d < 0 || d > kMaxElements) return truncated(name);
      tensor.shape.push_back(d);
      elements *= d;
      if (elements > kMaxElements) return truncated(name);
    }
    tensor.data.resize(static_cast<size_t>(elements));
    if (!r.GetBytes(tensor.data.data(), tensor.data.size() * sizeof(float))) return truncated(name);
    tensors.emplace(std::move(name), std::move(tensor));
  }
  if (r.pos() != body) {
    return absl::DataLossError(absl::StrCat("weights file ", file, " has ", body - r.pos(),
                                            " unexpected bytes (corrupt)"));
  }
  uint64_t stored = 0;
  std::memcpy(&stored, buf.data() + body, sizeof(stored));
  if (stored != Fnv1a(buf.data(), body)) {
    return absl::DataLossError(absl::StrCat("weights file ", file, " fails its checksum (corrupt)"));
  }
  return tensors;
}

absl::Status WriteBundle(const std::string& dir, nlohmann::json manifest, const TensorMap& tensors) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return absl::InternalError(absl::StrCat("could not create ", dir, ": ", ec.message()));
  nlohmann::json list = nlohmann::json::object();
  for (const auto& [name, t] : tensors) list[name] = t.shape;
  manifest["weights"] = {{"file", kWeightsFile}, {"format", "VTSWGT01"}, {"tensors", list}};
  if (absl::Status s = WriteWeights((fs::path(dir) / kWeightsFile).string(), tensors); !s.ok()) {
    return s;
  }
  std::ofstream out(fs::path(dir) / kManifestFile, std::ios::trunc);
  out << manifest.dump(2) << "\n";
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("could not write the manifest in ", dir));
  return absl::OkStatus();
}

absl::StatusOr<Bundle> ReadBundle(const std::string& dir, const std::string& expected_domain) {
  if (!fs::is_directory(dir)) {
    return absl::NotFoundError(absl::StrCat("model bundle folder ", dir, " not found"));
  }
  const std::string manifest_path = (fs::path(dir) / kManifestFile).string();
  if (!fs::exists(manifest_path)) {
    return absl::NotFoundError(absl::StrCat("model bundle ", dir, " has no ", kManifestFile));
  }
  Bundle bundle;
  bundle.path = dir;
  VTS_ASSIGN_OR_RETURN(bundle.manifest, ParseManifest(manifest_path));
  // Every field below is read through manifest_fields.h; its errors name the field and the rule.
  const auto in_manifest = [&manifest_path](const absl::Status& s) {
    return absl::Status(s.code(), absl::StrCat(manifest_path, ": ", s.message()));
  };
  absl::StatusOr<ManifestObject> m = ManifestObject::Of(bundle.manifest, "");
  if (!m.ok()) return in_manifest(m.status());
  absl::StatusOr<std::string> domain = m->String("domain");
  if (!domain.ok()) return in_manifest(domain.status());
  if (!expected_domain.empty() && *domain != expected_domain) {
    return absl::InvalidArgumentError(absl::StrCat("model bundle ", dir, " is for domain '",
                                                   *domain, "', not '", expected_domain, "'"));
  }
  absl::StatusOr<ManifestObject> weights = m->Object("weights");
  if (!weights.ok()) return in_manifest(weights.status());
  absl::StatusOr<std::string> file = weights->String("file");
  if (!file.ok()) return in_manifest(file.status());
  if (file->empty() || *file == "." || *file == ".." || file->find('/') != std::string::npos) {
    return in_manifest(absl::InvalidArgumentError(
        absl::StrCat("weights.file is ", DescribeJson(*file),
                     "; must be the name of a file in the bundle folder")));
  }
  absl::StatusOr<ManifestObject> listed = weights->Object("tensors");
  if (!listed.ok()) return in_manifest(listed.status());
  // Every listed shape is read before the weights file, so that a bad manifest is reported as such.
  std::map<std::string, std::vector<int64_t>> shapes;
  for (const auto& [name, shape_json] : listed->json().items()) {
    absl::StatusOr<std::vector<int64_t>> shape = listed->IntArray(name, 0, 8, 0, kMaxElements);
    if (!shape.ok()) return in_manifest(shape.status());
    shapes[name] = std::move(*shape);
  }
  const std::string weights_path = (fs::path(dir) / *file).string();
  auto tensors = ReadWeights(weights_path);
  if (!tensors.ok()) return tensors.status();
  for (const auto& [name, shape] : shapes) {
    auto it = tensors->find(name);
    if (it == tensors->end()) {
      return absl::InvalidArgumentError(
          absl::StrCat("tensor ", name, " is in the manifest but not in ", weights_path));
    }
    if (shape != it->second.shape) {
      return absl::InvalidArgumentError(absl::StrCat("tensor ", name, " has shape ",
                                                     ShapeString(it->second.shape), " in ",
                                                     weights_path, " but the manifest says ",
                                                     ShapeString(shape)));
    }
  }
  for (const auto& [name, t] : *tensors) {
    if (shapes.count(name) == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("tensor ", name, " in ", weights_path, " is not in the manifest"));
    }
  }
  bundle.tensors = std::move(*tensors);
  return bundle;
}

absl::StatusOr<std::string> ArchitectureType(const nlohmann::json& manifest) {
  VTS_ASSIGN_OR_RETURN(const ManifestObject m, ManifestObject::Of(manifest, ""));
  VTS_ASSIGN_OR_RETURN(const ManifestObject architecture, m.Object("architecture"));
  return architecture.String("type");
}

absl::StatusOr<std::vector<int>> ReadWidths(const nlohmann::json& architecture, const char* key,
                                            size_t min_size) {
  VTS_ASSIGN_OR_RETURN(const ManifestObject a, ManifestObject::Of(architecture, "architecture"));
  VTS_ASSIGN_OR_RETURN(const std::vector<int64_t> widths,
                       a.IntArray(key, min_size, kMaxLayers + 1, 1, kMaxWidth));
  return std::vector<int>(widths.begin(), widths.end());
}

absl::Status ReadNormalization(const nlohmann::json& normalization, const char* key, int size,
                               float* out) {
  VTS_ASSIGN_OR_RETURN(const ManifestObject n, ManifestObject::Of(normalization, "normalization"));
  VTS_ASSIGN_OR_RETURN(const std::vector<double> values, n.NumberArray(key, size));
  for (int k = 0; k < size; ++k) out[k] = static_cast<float>(values[k]);
  return absl::OkStatus();
}

absl::Status BuildMlp(const TensorMap& tensors, const std::string& net, const std::vector<int>& dims,
                      Activation hidden, Mlp& mlp) {
  for (size_t i = 0; i + 1 < dims.size(); ++i) {
    const Tensor* layer[2] = {nullptr, nullptr};
    const std::vector<int64_t> shapes[2] = {{dims[i + 1], dims[i]}, {dims[i + 1]}};
    const char* parts[2] = {"weight", "bias"};
    for (int k = 0; k < 2; ++k) {
      const std::string name = absl::StrCat(net, ".", i, ".", parts[k]);
      auto it = tensors.find(name);
      if (it == tensors.end() || it->second.shape != shapes[k]) {
        return absl::InvalidArgumentError(absl::StrCat(
            "bundle lacks tensor ", name, " of shape ", absl::StrJoin(shapes[k], "x"),
            " (the manifest's architecture)"));
      }
      layer[k] = &it->second;
    }
    const Activation act = i + 2 == dims.size() ? Activation::kNone : hidden;
    if (absl::Status s = mlp.AddLayer(layer[0]->data, layer[1]->data, dims[i], dims[i + 1], act);
        !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

void AppendMlpShapes(const std::string& net, const std::vector<int>& dims, TensorShapes& out) {
  for (size_t i = 0; i + 1 < dims.size(); ++i) {
    out.push_back({absl::StrCat(net, ".", i, ".weight"), {dims[i + 1], dims[i]}});
    out.push_back({absl::StrCat(net, ".", i, ".bias"), {dims[i + 1]}});
  }
}

absl::StatusOr<std::vector<BundleInfo>> ListBundles(const std::string& models_dir) {
  std::error_code ec;
  if (!fs::is_directory(models_dir, ec)) {
    return absl::NotFoundError(absl::StrCat("models directory ", models_dir, " not found"));
  }
  std::vector<BundleInfo> found;
  // A folder named .something is being written (a version copied in before its rename).
  const auto hidden = [](const fs::path& p) { return p.filename().string().rfind('.', 0) == 0; };
  for (const auto& name : fs::directory_iterator(models_dir, ec)) {
    if (!name.is_directory() || hidden(name.path())) continue;
    for (const auto& version : fs::directory_iterator(name.path(), ec)) {
      if (hidden(version.path())) continue;
      const fs::path manifest = version.path() / kManifestFile;
      if (!fs::exists(manifest, ec)) continue;
      BundleInfo info;
      info.name = absl::StrCat(name.path().filename().string(), "/",
                               version.path().filename().string());
      info.path = version.path().string();
      // Whatever is wrong with the manifest, the bundle is listed; ReadBundle says what.
      if (absl::StatusOr<nlohmann::json> m = ParseManifest(manifest.string()); m.ok()) {
        const ManifestObject root = *ManifestObject::Of(*m, "");
        info.domain = root.OptionalString("domain", "").value_or("");
        if (const nlohmann::json* training = root.Find("training")) info.training = *training;
      }
      found.push_back(std::move(info));
    }
  }
  std::sort(found.begin(), found.end(),
            [](const BundleInfo& a, const BundleInfo& b) { return a.name < b.name; });
  return found;
}

}  // namespace vts::models
