#include "core/models/world_bundle.h"

#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"

namespace vts::models {
namespace {

absl::Status WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::error_code error;
  std::filesystem::create_directories(path.parent_path(), error);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("cannot write ", path.string()));
  return absl::OkStatus();
}

}  // namespace

absl::Status WriteBundleWorld(const domain::WorldSpec& world, const std::string& dir,
                              nlohmann::json& manifest) {
  VTS_RETURN_IF_ERROR(WriteFile(std::filesystem::path(dir) / kWorldFile, world.source));
  if (world.sensor == domain::SensorType::kImage) {
    VTS_RETURN_IF_ERROR(WriteFile(std::filesystem::path(dir) / world.image.map,
                                  std::string(world.image.map_png.begin(),
                                              world.image.map_png.end())));
  }
  manifest["domain"] = world.name;
  manifest[kWorldKey] = kWorldFile;
  manifest[kWorldDigestKey] = domain::WorldDigest(world);
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<const domain::WorldSpec>> ReadBundleWorld(
    const std::string& dir, const nlohmann::json& manifest) {
  if (!manifest.is_object() || !manifest.contains(kWorldKey)) return nullptr;
  const nlohmann::json& file = manifest[kWorldKey];
  if (!file.is_string()) {
    return absl::InvalidArgumentError(absl::StrCat(dir, ": manifest.json's \"world\" must be a file name"));
  }
  const domain::WorldFileReader read = domain::FolderReader(dir, domain::WorldLimits::kMaxMapBytes);
  absl::StatusOr<std::string> text = domain::FolderReader(dir, domain::WorldLimits::kMaxFileBytes)(
      file.get<std::string>());
  if (!text.ok()) return absl::InvalidArgumentError(absl::StrCat(dir, ": ", text.status().message()));
  absl::StatusOr<domain::WorldSpec> world = domain::ParseWorldSpec(*text, read);
  if (!world.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(dir, "/", file.get<std::string>(), ": ", world.status().message()));
  }
  const auto digest = manifest.find(kWorldDigestKey);
  if (digest == manifest.end() || !digest->is_string() ||
      digest->get<std::string>() != domain::WorldDigest(*world)) {
    return absl::InvalidArgumentError(absl::StrCat(
        dir, ": the world file or its map is not the one the bundle was trained on (world_digest ",
        digest != manifest.end() && digest->is_string() ? digest->get<std::string>().substr(0, 16)
                                                        : "missing",
        ", files ", domain::WorldDigest(*world), ")"));
  }
  const auto domain = manifest.find("domain");
  if (domain == manifest.end() || !domain->is_string() || domain->get<std::string>() != world->name) {
    return absl::InvalidArgumentError(
        absl::StrCat(dir, ": manifest.json's domain is not the world's name '", world->name, "'"));
  }
  return std::make_shared<const domain::WorldSpec>(*std::move(world));
}

}  // namespace vts::models
