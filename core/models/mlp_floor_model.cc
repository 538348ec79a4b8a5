#include "core/models/mlp_floor_model.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/domain/floor_positioning.h"
#include "core/models/manifest_fields.h"
#include "core/models/z_joint.h"
#include "core/util/status_macros.h"

namespace vts::models {
namespace {

using Json = nlohmann::json;

const std::vector<std::pair<const char*, const std::vector<int> FloorArchitecture::*>> kNets = {
    {"z_obs", &FloorArchitecture::z_obs},   {"z_joint", &FloorArchitecture::z_joint},
    {"p_obs", &FloorArchitecture::p_obs},   {"p_joint", &FloorArchitecture::p_joint},
    {"g_dec", &FloorArchitecture::g_dec}};

using domain::FloorPositioning;

float SeenY(bool fold, float x, float y) { return fold ? FoldedFloorY(x, y) : y; }

}  // namespace

float FoldedFloorY(float x, float y) {
  return FloorPositioning::FloorsLookAlike(x, y) && FloorPositioning::IsUpperFloor(y)
             ? y - FloorPositioning::kMiddleWall
             : y;
}

FloorArchitecture FloorArchitecture::WithHiddenWidth(int width) {
  FloorArchitecture a;
  for (std::vector<int>* v : {&a.z_obs, &a.z_joint, &a.p_obs, &a.p_joint, &a.g_enc, &a.g_dec}) {
    for (size_t i = 1; i + 1 < v->size(); ++i) (*v)[i] = width;
  }
  return a;
}

absl::Status FloorArchitecture::Validate() const {
  const auto fail = [](const std::string& what) {
    return absl::InvalidArgumentError(absl::StrCat("floor architecture: ", what));
  };
  if (z_obs.front() != 4 || p_obs.front() != 4) return fail("z_obs and p_obs must take 4 inputs");
  if (z_joint.front() != z_obs.back() + 2) return fail("z_joint input must be m + 2");
  if (z_joint.back() != 1) return fail("z_joint must end in 1 output");
  if (p_joint.front() != p_obs.back() + noise_dim) return fail("p_joint input must be e + noise");
  if (p_joint.back() != 2) return fail("p_joint must end in 2 outputs");
  if (g_enc.front() != 6) return fail("g_enc must take [s, o] (6)");
  if (g_dec.front() != 2 + latent_dim || g_dec.back() != 4) return fail("g_dec must be 2+z → 4");
  for (const auto* v : {&z_obs, &z_joint, &p_obs, &p_joint, &g_enc, &g_dec}) {
    if (v->size() < 2) return fail("every net needs at least one layer");
  }
  return absl::OkStatus();
}

Json FloorArchitecture::ToJson() const {
  return Json{{"type", kFloorArchitectureType}, {"z_obs", z_obs},     {"z_joint", z_joint},
              {"p_obs", p_obs},                 {"p_joint", p_joint}, {"g_enc", g_enc},
              {"g_dec", g_dec},                 {"latent_dim", latent_dim},
              {"noise_dim", noise_dim},         {"hidden_activation", "relu"},
              {"g_activation", "leaky_relu_0.2"}, {"fold_floors", fold_floors}};
}

absl::StatusOr<FloorArchitecture> FloorArchitecture::FromJson(const Json& j) {
  VTS_ASSIGN_OR_RETURN(const ManifestObject o, ManifestObject::Of(j, "architecture"));
  VTS_ASSIGN_OR_RETURN(const std::string type, o.String("type"));
  if (type != kFloorArchitectureType) {
    return absl::InvalidArgumentError(absl::StrCat("architecture.type is ", DescribeJson(type),
                                                   "; must be '", kFloorArchitectureType, "'"));
  }
  FloorArchitecture a;
  for (const auto& [key, member] : std::vector<std::pair<const char*, std::vector<int> FloorArchitecture::*>>{
           {"z_obs", &FloorArchitecture::z_obs}, {"z_joint", &FloorArchitecture::z_joint},
           {"p_obs", &FloorArchitecture::p_obs}, {"p_joint", &FloorArchitecture::p_joint},
           {"g_enc", &FloorArchitecture::g_enc}, {"g_dec", &FloorArchitecture::g_dec}}) {
    auto v = ReadWidths(j, key, 2);
    if (!v.ok()) return v.status();
    a.*member = *v;
  }
  VTS_ASSIGN_OR_RETURN(a.latent_dim, o.Int("latent_dim", 1, 65536));
  VTS_ASSIGN_OR_RETURN(a.noise_dim, o.Int("noise_dim", 1, 65536));
  VTS_ASSIGN_OR_RETURN(a.fold_floors, o.OptionalBool("fold_floors", false));
  if (absl::Status s = a.Validate(); !s.ok()) return s;
  return a;
}

TensorShapes FloorArchitecture::InferenceTensors() const {
  TensorShapes out;
  for (const auto& [net, member] : kNets) AppendMlpShapes(net, this->*member, out);
  out.push_back({"g_log_sigma", {4}});
  return out;
}

Json FloorNormalization::ToJson() const {
  const auto vec = [](const auto& v) { return std::vector<float>(v.data(), v.data() + v.size()); };
  return Json{{"state_mean", vec(state_mean)}, {"state_scale", vec(state_scale)},
              {"obs_mean", vec(obs_mean)},     {"obs_scale", vec(obs_scale)}};
}

absl::StatusOr<FloorNormalization> FloorNormalization::FromJson(const Json& j) {
  VTS_RETURN_IF_ERROR(ManifestObject::Of(j, "normalization").status());
  FloorNormalization n;
  for (absl::Status s : {ReadNormalization(j, "state_mean", 2, n.state_mean.data()),
                         ReadNormalization(j, "state_scale", 2, n.state_scale.data()),
                         ReadNormalization(j, "obs_mean", 4, n.obs_mean.data()),
                         ReadNormalization(j, "obs_scale", 4, n.obs_scale.data())}) {
    if (!s.ok()) return s;
  }
  if ((n.state_scale.array() <= 0).any() || (n.obs_scale.array() <= 0).any()) {
    return absl::InvalidArgumentError("normalization scales must be positive");
  }
  return n;
}

absl::StatusOr<std::unique_ptr<MlpFloorModel>> MlpFloorModel::FromBundle(const Bundle& bundle) {
  VTS_ASSIGN_OR_RETURN(const ManifestObject m, ManifestObject::Of(bundle.manifest, ""));
  VTS_ASSIGN_OR_RETURN(const std::string domain, m.String("domain"));
  if (domain != "floor") {
    return absl::InvalidArgumentError(
        absl::StrCat("bundle ", bundle.path, " is for domain '", domain, "', not 'floor'"));
  }
  VTS_ASSIGN_OR_RETURN(const ManifestObject architecture, m.Object("architecture"));
  VTS_ASSIGN_OR_RETURN(const ManifestObject normalization, m.Object("normalization"));
  VTS_ASSIGN_OR_RETURN(const std::string name, m.OptionalString("name", bundle.path));
  auto arch = FloorArchitecture::FromJson(architecture.json());
  if (!arch.ok()) return arch.status();
  auto norm = FloorNormalization::FromJson(normalization.json());
  if (!norm.ok()) return norm.status();
  std::unique_ptr<MlpFloorModel> model(new MlpFloorModel());
  model->arch_ = *arch;
  model->norm_ = *norm;
  const TensorMap& t = bundle.tensors;
  for (absl::Status s : {BuildMlp(t, "z_obs", arch->z_obs, Activation::kRelu, model->z_obs_),
                         BuildMlp(t, "z_joint", arch->z_joint, Activation::kRelu, model->z_joint_),
                         BuildMlp(t, "p_obs", arch->p_obs, Activation::kRelu, model->p_obs_),
                         BuildMlp(t, "p_joint", arch->p_joint, Activation::kRelu, model->p_joint_),
                         BuildMlp(t, "g_dec", arch->g_dec, Activation::kLeakyRelu, model->g_dec_)}) {
    if (!s.ok()) return s;
  }
  auto sigma = t.find("g_log_sigma");
  if (sigma == t.end() || sigma->second.shape != std::vector<int64_t>{4}) {
    return absl::InvalidArgumentError("bundle lacks tensor g_log_sigma of shape [4]");
  }
  for (int k = 0; k < 4; ++k) model->g_sigma_[k] = std::exp(sigma->second.data[k]);
  model->specs_ = {name, "floor", 2, arch->z_obs.back() + 4, true};
  return model;
}

void MlpFloorModel::EncodeNormalized(const float* o_norm, Features& out) const {
  ModelScratch& s = ThreadModelScratch();
  const int m_dim = z_obs_.output_dim();
  const float* m = z_obs_.Forward(o_norm, 4, 1, s.mlp);
  out.resize(m_dim + 4);
  for (int k = 0; k < m_dim; ++k) out[k] = m[k];
  for (int k = 0; k < 4; ++k) out[m_dim + k] = o_norm[k];
}

absl::StatusOr<Features> MlpFloorModel::Encode(const Observation& o) const {
  if (absl::Status s = domain::FloorPositioning().ValidateObservation(o); !s.ok()) return s;
  float o_norm[4];
  for (int k = 0; k < 4; ++k) o_norm[k] = (o.values[k] - norm_.obs_mean[k]) / norm_.obs_scale[k];
  Features out;
  EncodeNormalized(o_norm, out);
  return out;
}

void MlpFloorModel::Density(const Features& features, const StateMatrix& states,
                            Eigen::VectorXf& out) const {
  const bool fold = arch_.fold_floors;
  ScoreDistinctStates(
      z_joint_, features.data(), z_obs_.output_dim(), states, norm_.state_mean, norm_.state_scale,
      [fold](float x, float y) { return Eigen::Vector2f(x, SeenY(fold, x, y)); }, out);
}

void MlpFloorModel::Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const {
  out.resize(n, 2);
  if (n == 0) return;
  ModelScratch& s = ThreadModelScratch();
  const int m_dim = z_obs_.output_dim(), e_dim = p_obs_.output_dim();
  const int width = e_dim + arch_.noise_dim;
  float o_norm[4];
  for (int k = 0; k < 4; ++k) o_norm[k] = features[m_dim + k];
  const float* e = p_obs_.Forward(o_norm, 4, 1, s.mlp);
  const float* y = p_joint_.Forward(
      FillEmbeddingWithNoise(e, e_dim, arch_.noise_dim, n, rng, s.input), width, n, s.mlp);
  const int stride = p_joint_.output_stride();
  for (int i = 0; i < n; ++i) {
    const float* r = y + static_cast<size_t>(i) * stride;
    const float px = std::clamp(r[0] * norm_.state_scale[0] + norm_.state_mean[0], 0.0f,
                                FloorPositioning::kWidth);
    float py = std::clamp(r[1] * norm_.state_scale[1] + norm_.state_mean[1], 0.0f,
                          FloorPositioning::kHeight);
    // Where the floors look alike the posterior is the same on both: every other proposal goes
    // to the upper floor (stratified, so n proposals split as evenly as they can).
    if (arch_.fold_floors && FloorPositioning::FloorsLookAlike(px, py)) {
      py = FoldedFloorY(px, py) + (i % 2 == 1 ? FloorPositioning::kMiddleWall : 0.0f);
    }
    out(i, 0) = px;
    out(i, 1) = py;
  }
}

void MlpFloorModel::Generate(StateRow state, Rng& rng, Features& out) const {
  ModelScratch& s = ThreadModelScratch();
  const int width = 2 + arch_.latent_dim;
  if (s.input.size() < static_cast<size_t>(width)) s.input.resize(width);
  s.input[0] = (state[0] - norm_.state_mean[0]) / norm_.state_scale[0];
  s.input[1] = (SeenY(arch_.fold_floors, state[0], state[1]) - norm_.state_mean[1]) /
               norm_.state_scale[1];
  for (int k = 0; k < arch_.latent_dim; ++k) s.input[2 + k] = static_cast<float>(rng.Normal());
  const float* mean = g_dec_.Forward(s.input.data(), width, 1, s.mlp);
  float o_norm[4];
  for (int k = 0; k < 4; ++k) o_norm[k] = mean[k] + g_sigma_[k] * static_cast<float>(rng.Normal());
  EncodeNormalized(o_norm, out);
}

}  // namespace vts::models
