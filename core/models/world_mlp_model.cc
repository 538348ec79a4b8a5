#include "core/models/world_mlp_model.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/domain/world_geometry.h"
#include "core/models/manifest_fields.h"
#include "core/models/z_joint.h"
#include "core/util/status_macros.h"

namespace vts::models {
namespace {

using Json = nlohmann::json;
using Widths = std::vector<int> WorldArchitecture::*;

const std::vector<std::pair<const char*, Widths>> kNets = {
    {"z_obs", &WorldArchitecture::z_obs},   {"z_joint", &WorldArchitecture::z_joint},
    {"p_obs", &WorldArchitecture::p_obs},   {"p_joint", &WorldArchitecture::p_joint},
    {"g_enc", &WorldArchitecture::g_enc},   {"g_dec", &WorldArchitecture::g_dec}};

}  // namespace

WorldArchitecture WorldArchitecture::ForObservationDim(int obs_dim, int width) {
  const int d = obs_dim, w = width;
  const int m = std::clamp(static_cast<int>(std::bit_ceil(static_cast<unsigned>(std::max(d, 1)))),
                           16, 64);
  constexpr int e = 64, noise = 64, latent = 64;
  WorldArchitecture a;
  a.obs_dim = d;
  a.z_obs = {d, w, w, w, std::max(1, w / 2), m};
  a.z_joint = {m + 2, w, w, 1};
  a.p_obs = {d, w, w, e};
  a.p_joint = {e + noise, w, w, w, 2};
  a.g_enc = {2 + d, w, w, w, w, latent};
  a.g_dec = {2 + latent, w, w, w, w, d};
  a.latent_dim = latent;
  a.noise_dim = noise;
  return a;
}

WorldArchitecture WorldArchitecture::ForWorld(const domain::WorldSpec& world, int width) {
  const int dim = world.sensor == domain::SensorType::kRange
                      ? static_cast<int>(world.range.angles.size())
                      : world.image.pixels * world.image.pixels * 3;  // WorldSensor::feature_dim
  return ForObservationDim(dim, width);
}

absl::Status WorldArchitecture::Validate() const {
  const auto fail = [](const std::string& what) {
    return absl::InvalidArgumentError(absl::StrCat("world architecture: ", what));
  };
  for (const auto& [name, member] : kNets) {
    if ((this->*member).size() < 2) return fail(absl::StrCat(name, " needs at least one layer"));
  }
  if (obs_dim < 1) return fail("obs_dim must be positive");
  if (z_obs.front() != obs_dim || p_obs.front() != obs_dim) {
    return fail("z_obs and p_obs must take obs_dim inputs");
  }
  if (z_joint.front() != z_obs.back() + 2 || z_joint.back() != 1) {
    return fail("z_joint must be [m + 2, …, 1]");
  }
  if (p_joint.front() != p_obs.back() + noise_dim || p_joint.back() != 2) {
    return fail("p_joint must be [e + noise_dim, …, 2]");
  }
  if (g_enc.front() != 2 + obs_dim) return fail("g_enc must take [s, o] (2 + obs_dim)");
  if (g_dec.front() != 2 + latent_dim || g_dec.back() != obs_dim) {
    return fail("g_dec must be [2 + latent_dim, …, obs_dim]");
  }
  return absl::OkStatus();
}

Json WorldArchitecture::ToJson() const {
  Json j{{"type", kWorldArchitectureType},
         {"obs_dim", obs_dim},
         {"latent_dim", latent_dim},
         {"noise_dim", noise_dim},
         {"hidden_activation", "relu"},
         {"g_activation", "leaky_relu_0.2"}};
  for (const auto& [name, member] : kNets) j[name] = this->*member;
  return j;
}

absl::StatusOr<WorldArchitecture> WorldArchitecture::FromJson(const Json& j) {
  VTS_ASSIGN_OR_RETURN(const ManifestObject o, ManifestObject::Of(j, "architecture"));
  VTS_ASSIGN_OR_RETURN(const std::string type, o.String("type"));
  if (type != kWorldArchitectureType) {
    return absl::InvalidArgumentError(absl::StrCat("architecture.type is ", DescribeJson(type),
                                                   "; must be '", kWorldArchitectureType, "'"));
  }
  WorldArchitecture a;
  for (const auto& [name, member] : kNets) {
    VTS_ASSIGN_OR_RETURN(a.*member, ReadWidths(j, name, 2));
  }
  VTS_ASSIGN_OR_RETURN(a.obs_dim, o.Int("obs_dim", 1, 65536));
  VTS_ASSIGN_OR_RETURN(a.latent_dim, o.Int("latent_dim", 1, 65536));
  VTS_ASSIGN_OR_RETURN(a.noise_dim, o.Int("noise_dim", 1, 65536));
  VTS_RETURN_IF_ERROR(a.Validate());
  return a;
}

TensorShapes WorldArchitecture::InferenceTensors() const {
  TensorShapes out;
  for (const auto& [name, member] : kNets) {
    if (member != &WorldArchitecture::g_enc) AppendMlpShapes(name, this->*member, out);
  }
  out.push_back({"g_log_sigma", {obs_dim}});
  return out;
}

WorldNormalization WorldNormalization::ForBounds(const domain::WorldSpec& world) {
  const domain::WorldRect& b = world.bounds;
  WorldNormalization n;
  n.state_mean = Eigen::Vector2f(static_cast<float>(0.5 * (b.x_min + b.x_max)),
                                 static_cast<float>(0.5 * (b.y_min + b.y_max)));
  n.state_scale = Eigen::Vector2f(static_cast<float>(0.5 * b.width()),
                                  static_cast<float>(0.5 * b.height()));
  const int groups = ObservationGroups(world);
  n.obs_mean.assign(groups, 0.0f);
  n.obs_scale.assign(groups, 1.0f);
  return n;
}

int WorldNormalization::ObservationGroups(const domain::WorldSpec& world) {
  return world.sensor == domain::SensorType::kRange ? static_cast<int>(world.range.angles.size())
                                                    : 3;
}

Json WorldNormalization::ToJson() const {
  const auto vec = [](const Eigen::Vector2f& v) { return std::vector<float>{v[0], v[1]}; };
  return Json{{"state_mean", vec(state_mean)}, {"state_scale", vec(state_scale)},
              {"obs_mean", obs_mean},          {"obs_scale", obs_scale}};
}

absl::StatusOr<WorldNormalization> WorldNormalization::FromJson(const Json& j, int groups) {
  VTS_RETURN_IF_ERROR(ManifestObject::Of(j, "normalization").status());
  WorldNormalization n;
  n.obs_mean.resize(groups);
  n.obs_scale.resize(groups);
  VTS_RETURN_IF_ERROR(ReadNormalization(j, "state_mean", 2, n.state_mean.data()));
  VTS_RETURN_IF_ERROR(ReadNormalization(j, "state_scale", 2, n.state_scale.data()));
  VTS_RETURN_IF_ERROR(ReadNormalization(j, "obs_mean", groups, n.obs_mean.data()));
  VTS_RETURN_IF_ERROR(ReadNormalization(j, "obs_scale", groups, n.obs_scale.data()));
  const auto positive = [](float v) { return std::isfinite(v) && v > 0; };
  if (!positive(n.state_scale[0]) || !positive(n.state_scale[1]) ||
      !std::all_of(n.obs_scale.begin(), n.obs_scale.end(), positive)) {
    return absl::InvalidArgumentError("normalization scales must be positive");
  }
  return n;
}

WorldMlpModel::WorldMlpModel(std::shared_ptr<const domain::WorldSpec> world)
    : world_(std::move(world)), sensor_(world_) {}

absl::StatusOr<std::unique_ptr<WorldMlpModel>> WorldMlpModel::FromBundle(
    const Bundle& bundle, std::shared_ptr<const domain::WorldSpec> world) {
  if (world == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(
        "bundle ", bundle.path, " has architecture ", kWorldArchitectureType,
        " but carries no world file (manifest key \"world\")"));
  }
  VTS_ASSIGN_OR_RETURN(const ManifestObject m, ManifestObject::Of(bundle.manifest, ""));
  VTS_ASSIGN_OR_RETURN(const std::string domain, m.String("domain"));
  if (domain != world->name) {
    return absl::InvalidArgumentError(absl::StrCat("bundle ", bundle.path, " is for domain '",
                                                   domain, "', not the world '", world->name,
                                                   "' it carries"));
  }
  VTS_ASSIGN_OR_RETURN(const ManifestObject architecture, m.Object("architecture"));
  VTS_ASSIGN_OR_RETURN(const ManifestObject normalization, m.Object("normalization"));
  VTS_ASSIGN_OR_RETURN(const std::string name, m.OptionalString("name", bundle.path));
  std::unique_ptr<WorldMlpModel> model(new WorldMlpModel(std::move(world)));
  VTS_ASSIGN_OR_RETURN(model->arch_, WorldArchitecture::FromJson(architecture.json()));
  const int dim = model->sensor_.feature_dim();
  if (model->arch_.obs_dim != dim) {
    return absl::InvalidArgumentError(absl::StrCat(
        "bundle ", bundle.path, ": architecture.obs_dim is ", model->arch_.obs_dim, " but world '",
        model->world_->name, "' observes ", dim, " values"));
  }
  const int groups = WorldNormalization::ObservationGroups(*model->world_);
  VTS_ASSIGN_OR_RETURN(model->norm_, WorldNormalization::FromJson(normalization.json(), groups));
  const TensorMap& t = bundle.tensors;
  const WorldArchitecture& a = model->arch_;
  VTS_RETURN_IF_ERROR(BuildMlp(t, "z_obs", a.z_obs, Activation::kRelu, model->z_obs_));
  VTS_RETURN_IF_ERROR(BuildMlp(t, "z_joint", a.z_joint, Activation::kRelu, model->z_joint_));
  VTS_RETURN_IF_ERROR(BuildMlp(t, "p_obs", a.p_obs, Activation::kRelu, model->p_obs_));
  VTS_RETURN_IF_ERROR(BuildMlp(t, "p_joint", a.p_joint, Activation::kRelu, model->p_joint_));
  VTS_RETURN_IF_ERROR(BuildMlp(t, "g_dec", a.g_dec, Activation::kLeakyRelu, model->g_dec_));
  const auto sigma = t.find("g_log_sigma");
  if (sigma == t.end() || sigma->second.shape != std::vector<int64_t>{dim}) {
    return absl::InvalidArgumentError(
        absl::StrCat("bundle lacks tensor g_log_sigma of shape [", dim, "]"));
  }
  model->g_sigma_.resize(dim);
  for (int k = 0; k < dim; ++k) model->g_sigma_[k] = std::exp(sigma->second.data[k]);
  if (model->world_->sensor == domain::SensorType::kImage) {
    for (int g = 0; g < groups; ++g) {
      model->lo_.push_back((0.0f - model->norm_.obs_mean[g]) / model->norm_.obs_scale[g]);
      model->hi_.push_back((255.0f - model->norm_.obs_mean[g]) / model->norm_.obs_scale[g]);
    }
  }
  model->specs_ = {name, model->world_->name, 2, a.m_dim() + a.e_dim(), true};
  return model;
}

void WorldMlpModel::EncodeNormalized(const float* o_norm, Features& out) const {
  ModelScratch& s = ThreadModelScratch();
  const int d = arch_.obs_dim, m_dim = arch_.m_dim(), e_dim = arch_.e_dim();
  out.resize(m_dim + e_dim);
  const float* m = z_obs_.Forward(o_norm, d, 1, s.mlp);
  for (int k = 0; k < m_dim; ++k) out[k] = m[k];
  const float* e = p_obs_.Forward(o_norm, d, 1, s.mlp);
  for (int k = 0; k < e_dim; ++k) out[m_dim + k] = e[k];
}

absl::StatusOr<Features> WorldMlpModel::Encode(const Observation& o) const {
  VTS_RETURN_IF_ERROR(sensor_.Validate(o));
  const Features raw = sensor_.Encode(o);
  const int d = arch_.obs_dim, groups = static_cast<int>(norm_.obs_mean.size());
  std::vector<float> o_norm(d);
  for (int k = 0; k < d; ++k) {
    o_norm[k] = (raw[k] - norm_.obs_mean[k % groups]) / norm_.obs_scale[k % groups];
  }
  Features out;
  EncodeNormalized(o_norm.data(), out);
  return out;
}

void WorldMlpModel::Density(const Features& features, const StateMatrix& states,
                            Eigen::VectorXf& out) const {
  ScoreDistinctStates(
      z_joint_, features.data(), arch_.m_dim(), states, norm_.state_mean, norm_.state_scale,
      [](float x, float y) { return Eigen::Vector2f(x, y); }, out);
}

Eigen::Vector2f WorldMlpModel::MoveOutOfWalls(float x, float y, Rng& rng) const {
  const domain::WorldSpec& w = *world_;
  if (domain::IsFreePoint(w, x, y)) return {x, y};
  // The faces of the walls that hold the point, nearest first; a face point stored as float may
  // round into the wall, so it is nudged outwards by single ulps.
  Eigen::Vector2f best(x, y);
  double best_d2 = std::numeric_limits<double>::infinity();
  const auto consider = [&](double cx, double cy, double out_x, double out_y) {
    cx = std::clamp(cx, w.bounds.x_min, w.bounds.x_max);
    cy = std::clamp(cy, w.bounds.y_min, w.bounds.y_max);
    const double d2 = (cx - x) * (cx - x) + (cy - y) * (cy - y);
    if (d2 >= best_d2) return;
    float fx = static_cast<float>(cx), fy = static_cast<float>(cy);
    for (int i = 0; i < 4 && !domain::IsFreePoint(w, fx, fy); ++i) {
      fx = std::nextafter(fx, static_cast<float>(out_x));
      fy = std::nextafter(fy, static_cast<float>(out_y));
    }
    if (fx < w.bounds.x_min || fx > w.bounds.x_max || fy < w.bounds.y_min ||
        fy > w.bounds.y_max || !domain::IsFreePoint(w, fx, fy)) {
      return;
    }
    best = Eigen::Vector2f(fx, fy);
    best_d2 = d2;
  };
  constexpr double kFar = 1e30;
  for (const domain::WorldRect& r : w.walls) {
    if (!r.InteriorContains(x, y)) continue;
    consider(r.x_min, y, -kFar, y);
    consider(r.x_max, y, kFar, y);
    consider(x, r.y_min, x, -kFar);
    consider(x, r.y_max, x, kFar);
  }
  if (std::isfinite(best_d2)) return best;
  for (int attempt = 0; attempt < 256; ++attempt) {  // walls packed together: anywhere free
    const float ux = static_cast<float>(rng.Uniform(w.bounds.x_min, w.bounds.x_max));
    const float uy = static_cast<float>(rng.Uniform(w.bounds.y_min, w.bounds.y_max));
    if (domain::IsFreePoint(w, ux, uy)) return {ux, uy};
  }
  return {x, y};
}

void WorldMlpModel::Propose(const Features& features, int n, Rng& rng, StateMatrix& out) const {
  out.resize(n, 2);
  if (n == 0) return;
  ModelScratch& s = ThreadModelScratch();
  const domain::WorldRect& b = world_->bounds;
  const int e_dim = arch_.e_dim(), width = e_dim + arch_.noise_dim;
  const float* e = features.data() + arch_.m_dim();
  // Rows still to draw: all of them, then those that landed in a wall.
  std::vector<int> pending(n);
  for (int i = 0; i < n; ++i) pending[i] = i;
  for (int round = 0; round <= kRedraws && !pending.empty(); ++round) {
    const int count = static_cast<int>(pending.size());
    const float* y = p_joint_.Forward(
        FillEmbeddingWithNoise(e, e_dim, arch_.noise_dim, count, rng, s.input), width, count,
        s.mlp);
    const int stride = p_joint_.output_stride();
    std::vector<int> walled;
    for (int r = 0; r < count; ++r) {
      const float* row = y + static_cast<size_t>(r) * stride;
      const float px = std::clamp(row[0] * norm_.state_scale[0] + norm_.state_mean[0],
                                  static_cast<float>(b.x_min), static_cast<float>(b.x_max));
      const float py = std::clamp(row[1] * norm_.state_scale[1] + norm_.state_mean[1],
                                  static_cast<float>(b.y_min), static_cast<float>(b.y_max));
      out(pending[r], 0) = px;
      out(pending[r], 1) = py;
      if (!domain::IsFreePoint(*world_, px, py)) walled.push_back(pending[r]);
    }
    pending.swap(walled);
  }
  for (int i : pending) {
    const Eigen::Vector2f p = MoveOutOfWalls(out(i, 0), out(i, 1), rng);
    out(i, 0) = p[0];
    out(i, 1) = p[1];
  }
}

void WorldMlpModel::Imagine(StateRow state, Rng& rng, std::vector<float>& o_norm) const {
  ModelScratch& s = ThreadModelScratch();
  const int d = arch_.obs_dim, width = 2 + arch_.latent_dim;
  if (s.input.size() < static_cast<size_t>(width)) s.input.resize(width);
  s.input[0] = (state[0] - norm_.state_mean[0]) / norm_.state_scale[0];
  s.input[1] = (state[1] - norm_.state_mean[1]) / norm_.state_scale[1];
  for (int k = 0; k < arch_.latent_dim; ++k) s.input[2 + k] = static_cast<float>(rng.Normal());
  const float* mean = g_dec_.Forward(s.input.data(), width, 1, s.mlp);
  o_norm.resize(d);
  for (int k = 0; k < d; ++k) o_norm[k] = mean[k] + g_sigma_[k] * static_cast<float>(rng.Normal());
  if (!lo_.empty()) {
    const int groups = static_cast<int>(lo_.size());
    for (int k = 0; k < d; ++k) o_norm[k] = std::clamp(o_norm[k], lo_[k % groups], hi_[k % groups]);
  }
}

void WorldMlpModel::Generate(StateRow state, Rng& rng, Features& out) const {
  thread_local std::vector<float> o_norm;
  Imagine(state, rng, o_norm);
  EncodeNormalized(o_norm.data(), out);
}

}  // namespace vts::models
