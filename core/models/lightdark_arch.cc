// File: lightdark_arch.cc
// LightDarkArchitecture and LightDarkNormalization: validation and the manifest JSON form. The
// trainer builds its torch modules from the same struct the inference reads back, so training and
// inference cannot disagree on layer sizes.
#include <string>

#include "absl/strings/str_cat.h"
#include "core/models/lightdark_model.h"
#include "core/models/manifest_fields.h"
#include "core/util/status_macros.h"

namespace vts::models {
namespace {

using Json = nlohmann::json;

using Lists = std::vector<std::pair<const char*, std::vector<int> LightDarkArchitecture::*>>;
const Lists& ListMembers() {
  static const Lists kLists = {
      {"conv_channels", &LightDarkArchitecture::conv_channels},
      {"conv_strides", &LightDarkArchitecture::conv_strides},
      {"fc", &LightDarkArchitecture::fc},
      {"z_obs", &LightDarkArchitecture::z_obs},
      {"z_joint", &LightDarkArchitecture::z_joint},
      {"p_obs", &LightDarkArchitecture::p_obs},
      {"p_joint", &LightDarkArchitecture::p_joint},
      {"p_heading", &LightDarkArchitecture::p_heading},
      {"g_enc", &LightDarkArchitecture::g_enc},
      {"g_dec", &LightDarkArchitecture::g_dec}};
  return kLists;
}

}  // namespace

LightDarkArchitecture LightDarkArchitecture::Reference() {
  LightDarkArchitecture a;
  a.conv_channels = {32, 64, 128, 256, 512};
  a.conv_strides = {2, 2, 2, 2, 1};
  a.fc = {2048, 1024, 512, 256};
  a.z_obs = {256, 256, 256, 256};
  a.z_joint = {260, 128, 128, 128, 1};
  a.p_obs = {256, 256};
  a.p_joint = {512, 128, 128, 2};
  a.p_heading = {256, 8};
  a.latent_dim = 128;
  a.noise_dim = 256;
  a.g_enc = {260, 512, 512};
  a.g_dec = {132, 512, 512, 256};
  return a;
}

int LightDarkArchitecture::final_spatial() const {
  int side = image_size;
  for (int s : conv_strides) side = (side + 2 - 3) / s + 1;  // 3×3, padding 1
  return side;
}

absl::Status LightDarkArchitecture::Validate() const {
  const auto fail = [](const std::string& what) {
    return absl::InvalidArgumentError(absl::StrCat("lightdark architecture: ", what));
  };
  if (image_size != 32) return fail("image_size must be 32");
  if (conv_channels.empty() || conv_channels.size() != conv_strides.size()) {
    return fail("conv_channels and conv_strides must be non-empty and of equal length");
  }
  for (int s : conv_strides) {
    if (s != 1 && s != 2) return fail("conv strides must be 1 or 2");
  }
  const int side = final_spatial();
  if (fc.size() < 2 || fc.front() != conv_channels.back() * side * side) {
    return fail(absl::StrCat("fc must start at the flattened conv output ",
                             conv_channels.back() * side * side));
  }
  const int f = feature_dim();
  for (const auto& [key, member] : ListMembers()) {
    if ((this->*member).empty()) return fail(absl::StrCat(key, " is empty"));
  }
  if (z_obs.size() < 2 || z_obs.front() != f) return fail("z_obs must take the feature");
  if (z_joint.front() != m_dim() + 4 || z_joint.back() != 1) return fail("z_joint: m + 4 → 1");
  if (p_obs.size() < 2 || p_obs.front() != f) return fail("p_obs must take the feature");
  if (p_joint.front() != p_obs.back() + noise_dim || p_joint.back() != 2) {
    return fail("p_joint: e + noise → 2");
  }
  if (p_heading.size() < 2 || p_heading.front() != f || p_heading.back() != 8) {
    return fail("p_heading: feature → 8");
  }
  if (g_enc.size() < 2 || g_enc.front() != f + 4) return fail("g_enc must take [f, c] (f + 4)");
  if (g_dec.front() != 4 + latent_dim || g_dec.back() != f) return fail("g_dec: 4 + z → f");
  if (latent_dim < 1 || noise_dim < 1) return fail("latent_dim and noise_dim must be positive");
  return absl::OkStatus();
}

Json LightDarkArchitecture::ToJson() const {
  Json j{{"type", kLightDarkArchitectureType}, {"image_size", image_size},
         {"pointwise", pointwise},             {"latent_dim", latent_dim},
         {"noise_dim", noise_dim},             {"hidden_activation", "relu"},
         {"g_activation", "leaky_relu_0.2"},   {"state_input", "x, y, cos θ, sin θ"}};
  for (const auto& [key, member] : ListMembers()) j[key] = this->*member;
  return j;
}

absl::StatusOr<LightDarkArchitecture> LightDarkArchitecture::FromJson(const Json& j) {
  VTS_ASSIGN_OR_RETURN(const ManifestObject o, ManifestObject::Of(j, "architecture"));
  VTS_ASSIGN_OR_RETURN(const std::string type, o.String("type"));
  if (type != kLightDarkArchitectureType) {
    return absl::InvalidArgumentError(absl::StrCat("architecture.type is ", DescribeJson(type),
                                                   "; must be '", kLightDarkArchitectureType, "'"));
  }
  LightDarkArchitecture a;
  for (const auto& [key, member] : ListMembers()) {
    auto v = ReadWidths(j, key, 1);
    if (!v.ok()) return v.status();
    a.*member = *v;
  }
  VTS_ASSIGN_OR_RETURN(a.image_size, o.Int("image_size", 1, 4096));
  VTS_ASSIGN_OR_RETURN(a.latent_dim, o.Int("latent_dim", 1, 65536));
  VTS_ASSIGN_OR_RETURN(a.noise_dim, o.Int("noise_dim", 1, 65536));
  VTS_ASSIGN_OR_RETURN(a.pointwise, o.Bool("pointwise"));
  if (absl::Status s = a.Validate(); !s.ok()) return s;
  return a;
}

Json LightDarkNormalization::ToJson() const {
  const auto vec = [](const float* v, int n) { return std::vector<float>(v, v + n); };
  return Json{{"pixel_mean", vec(pixel_mean, 3)}, {"pixel_std", vec(pixel_std, 3)},
              {"state_mean", vec(state_mean, 2)}, {"state_scale", vec(state_scale, 2)}};
}

absl::StatusOr<LightDarkNormalization> LightDarkNormalization::FromJson(const Json& j) {
  VTS_RETURN_IF_ERROR(ManifestObject::Of(j, "normalization").status());
  LightDarkNormalization n;
  const std::vector<std::tuple<const char*, float*, int>> fields = {
      {"pixel_mean", n.pixel_mean, 3}, {"pixel_std", n.pixel_std, 3},
      {"state_mean", n.state_mean, 2}, {"state_scale", n.state_scale, 2}};
  for (const auto& [key, out, size] : fields) {
    if (absl::Status s = ReadNormalization(j, key, size, out); !s.ok()) return s;
  }
  for (int k = 0; k < 3; ++k) {
    if (!(n.pixel_std[k] > 0)) return absl::InvalidArgumentError("pixel_std must be positive");
  }
  if (!(n.state_scale[0] > 0 && n.state_scale[1] > 0)) {
    return absl::InvalidArgumentError("state_scale must be positive");
  }
  return n;
}

}  // namespace vts::models
