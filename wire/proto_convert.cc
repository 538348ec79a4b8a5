// File: proto_convert.cc
// Proto <-> core conversions with field-path validation errors. Image decoding uses OpenCV
// (imdecode returns BGR; the core wants RGB), and only after the PNG/JPEG header has declared
// exactly the model's shape, so a small file that would decode to gigapixels costs nothing; the
// header's format signature also keeps imdecode from reaching any other codec. Bounds on sizes
// and counts come from wire/limits.h. Numbers are range-checked here only where a bad
// value could not be represented in core types (NaN durations); the rest is
// PlannerOptions::Validate.
#include "wire/proto_convert.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "wire/image_header.h"
#include "wire/limits.h"

namespace vts::wire {
namespace {

absl::Status Invalid(const std::string& field, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": ", what));
}

std::string ShapeText(int64_t height, int64_t width, int64_t channels) {
  return absl::StrCat(height, "x", width, "x", channels);
}

// The model's shape, from the header alone: a mismatch is refused before a decoder allocates.
absl::Status CheckEncodedHeader(const v1::Image& image, const domain::DomainSpec& model,
                                const std::string& field) {
  if (image.data().size() > wire::kMaxEncodedImageBytes) {
    return Invalid(field + ".data", absl::StrCat("has ", image.data().size(), " bytes; at most ",
                                                 wire::kMaxEncodedImageBytes, " are accepted"));
  }
  const std::string_view data(image.data());
  absl::StatusOr<wire::ImageHeader> header =
      image.encoding() == v1::Image::PNG ? wire::PngHeader(data) : wire::JpegHeader(data);
  if (!header.ok()) return Invalid(field + ".data", std::string(header.status().message()));
  if (header->height != model.image_height || header->width != model.image_width ||
      header->channels != model.image_channels || header->bits != 8) {
    return Invalid(
        field, absl::StrCat("the ", v1::Image::Encoding_Name(image.encoding()), " header declares ",
                            ShapeText(header->height, header->width, header->channels), " with ",
                            header->bits, "-bit samples; the model takes ",
                            ShapeText(model.image_height, model.image_width, model.image_channels),
                            " with 8-bit samples"));
  }
  return absl::OkStatus();
}

absl::StatusOr<Observation> ImageFromProto(const v1::Image& image, const domain::DomainSpec& model,
                                           const std::string& field) {
  if (model.image_height == 0) {
    return Invalid(field, absl::StrCat("the model takes vector observations of ",
                                       model.observation_dim, " values, not images"));
  }
  Observation o;
  if (image.encoding() == v1::Image::RAW_RGB8) {
    if (image.height() != model.image_height || image.width() != model.image_width ||
        image.channels() != model.image_channels) {
      return Invalid(field, absl::StrCat("raw RGB8 image of ",
                                         ShapeText(image.height(), image.width(), image.channels()),
                                         "; the model takes ",
                                         ShapeText(model.image_height, model.image_width,
                                                   model.image_channels)));
    }
    const int64_t expected = int64_t{image.height()} * image.width() * image.channels();
    if (static_cast<int64_t>(image.data().size()) != expected) {
      return Invalid(field + ".data",
                     absl::StrCat("has ", image.data().size(), " bytes; a ",
                                  ShapeText(image.height(), image.width(), image.channels()),
                                  " image needs ", expected));
    }
    o.pixels.assign(image.data().begin(), image.data().end());
    o.height = image.height();
    o.width = image.width();
    o.channels = image.channels();
    return o;
  }
  if (image.encoding() != v1::Image::PNG && image.encoding() != v1::Image::JPEG) {
    return Invalid(field + ".encoding", absl::StrCat("unknown value ", image.encoding()));
  }
  if (image.data().empty()) return Invalid(field + ".data", "is empty");
  if ((image.height() != 0 && image.height() != model.image_height) ||
      (image.width() != 0 && image.width() != model.image_width)) {
    return Invalid(field,
                   absl::StrCat("declared shape ", image.height(), "x", image.width(),
                                "; the model takes ", model.image_height, "x", model.image_width));
  }
  VTS_RETURN_IF_ERROR(CheckEncodedHeader(image, model, field));
  const cv::Mat bytes(1, static_cast<int>(image.data().size()), CV_8UC1,
                      const_cast<char*>(image.data().data()));
  cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    return Invalid(field + ".data",
                   absl::StrCat("is not a decodable ", v1::Image::Encoding_Name(image.encoding()),
                                " image (", image.data().size(), " bytes)"));
  }
  if (bgr.rows != model.image_height || bgr.cols != model.image_width) {
    return Invalid(field, absl::StrCat("the image decodes to ", bgr.rows, "x", bgr.cols,
                                       " although its header declares ", model.image_height, "x",
                                       model.image_width));
  }
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  o.height = rgb.rows;
  o.width = rgb.cols;
  o.channels = 3;
  o.pixels.resize(static_cast<size_t>(rgb.rows) * rgb.cols * 3);
  for (int r = 0; r < rgb.rows; ++r) {
    const uint8_t* row = rgb.ptr<uint8_t>(r);
    std::copy(row, row + rgb.cols * 3, o.pixels.begin() + static_cast<size_t>(r) * rgb.cols * 3);
  }
  return o;
}

absl::StatusOr<domain::Region> RegionFromProto(const v1::Region& r, const std::string& field) {
  for (float v : {r.x(), r.y(), r.radius(), r.width(), r.height()}) {
    if (!std::isfinite(v)) return Invalid(field, "has a non-finite coordinate");
  }
  if (r.radius() < 0 || r.width() < 0 || r.height() < 0) {
    return Invalid(field, "radius, width and height must not be negative");
  }
  if (r.radius() == 0 && (r.width() == 0 || r.height() == 0)) {
    return Invalid(field, "needs a radius (disc) or a width and height (rectangle)");
  }
  domain::Region region;
  region.x = r.x();
  region.y = r.y();
  region.radius = r.radius();
  region.width = r.width();
  region.height = r.height();
  return region;
}

}  // namespace

absl::StatusOr<Observation> ObservationFromProto(const v1::Observation& proto,
                                                 const domain::DomainSpec& model,
                                                 const std::string& field) {
  switch (proto.kind_case()) {
    case v1::Observation::kVector: {
      if (proto.vector().values_size() > wire::kMaxObservationValues) {
        return Invalid(field + ".vector.values",
                       absl::StrCat("has ", proto.vector().values_size(), " values; at most ",
                                    wire::kMaxObservationValues, " are accepted"));
      }
      Observation o;
      o.values.assign(proto.vector().values().begin(), proto.vector().values().end());
      return o;  // size and finiteness are the domain's to judge
    }
    case v1::Observation::kImage:
      return ImageFromProto(proto.image(), model, field + ".image");
    default:
      return Invalid(field, "is missing (set vector or image)");
  }
}

void ObservationToProto(const Observation& observation, v1::Observation* proto) {
  if (!observation.is_image()) {
    proto->mutable_vector()->mutable_values()->Assign(observation.values.begin(),
                                                      observation.values.end());
    return;
  }
  v1::Image* image = proto->mutable_image();
  image->set_encoding(v1::Image::RAW_RGB8);
  image->set_height(observation.height);
  image->set_width(observation.width);
  image->set_channels(observation.channels);
  image->set_data(observation.pixels.data(), observation.pixels.size());
}

bool HasSettings(const v1::PlannerSettings& s) {
  return s.has_queries() || s.has_time_budget_ms() || s.has_exploration() ||
         s.has_action_widening_k() || s.has_action_widening_alpha() ||
         s.has_observation_widening_k() || s.has_observation_widening_alpha() ||
         s.has_particles_per_node() || s.has_max_depth() || s.has_max_backup() || s.has_threads();
}

absl::StatusOr<planner::PlannerOptions> ApplyPlannerSettings(const v1::PlannerSettings& s,
                                                             planner::PlannerOptions p,
                                                             const std::string& field) {
  if (s.has_queries()) p.max_queries = s.queries();
  if (s.has_time_budget_ms()) {
    const double ms = s.time_budget_ms();
    const double max_ms = 1000.0 * planner::PlannerOptions::kMaxTimeBudget.count();
    if (!std::isfinite(ms) || ms < 0 || ms > max_ms) {
      return Invalid(field + ".time_budget_ms",
                     absl::StrCat("is ", ms, "; must be in [0, ", max_ms, "]"));
    }
    // Rounded, not truncated: 2.006 ms is 2005.99… µs, and what SettingsToProto writes back
    // (a stored session's effective settings) must read as the same budget (found by fuzz_request).
    p.time_budget = std::chrono::microseconds(std::llround(ms * 1000.0));
  }
  if (s.has_exploration()) p.exploration = s.exploration();
  if (s.has_action_widening_k()) p.action_widening_k = s.action_widening_k();
  if (s.has_action_widening_alpha()) p.action_widening_alpha = s.action_widening_alpha();
  if (s.has_observation_widening_k()) p.observation_widening_k = s.observation_widening_k();
  if (s.has_observation_widening_alpha()) {
    p.observation_widening_alpha = s.observation_widening_alpha();
  }
  if (s.has_particles_per_node()) p.particles_per_node = s.particles_per_node();
  if (s.has_max_depth()) p.max_depth = s.max_depth();
  if (s.has_max_backup()) p.max_backup = s.max_backup();
  if (s.has_reward_ordered_widening()) p.reward_ordered_widening = s.reward_ordered_widening();
  if (s.has_threads()) {
    if (s.threads() < 1 || s.threads() > planner::PlannerOptions::kMaxThreads) {
      return Invalid(field + ".threads", absl::StrCat("is ", s.threads(), "; must be in [1, ",
                                                     planner::PlannerOptions::kMaxThreads, "]"));
    }
    p.threads = s.threads();
  }
  if (absl::Status st = p.Validate(); !st.ok()) return Invalid(field, std::string(st.message()));
  return p;
}

absl::StatusOr<belief::FilterOptions> ApplyFilterSettings(const v1::FilterSettings& s,
                                                          belief::FilterOptions f,
                                                          const std::string& field) {
  if (s.has_min_proposals()) f.min_proposals = s.min_proposals();
  if (s.has_hold_goal_particles()) f.hold_goal_particles = s.hold_goal_particles();
  if (s.has_roughening()) f.roughening = s.roughening();
  if (s.has_mirrored_start()) f.mirrored_start = s.mirrored_start();
  if (s.has_reseed_below()) f.reseed_below = s.reseed_below();
  if (s.has_num_particles()) {
    if (s.num_particles() < 1 || s.num_particles() > planner::PlannerOptions::kMaxParticles) {
      return Invalid(field + ".num_particles",
                     absl::StrCat("is ", s.num_particles(), "; must be in [1, ",
                                  planner::PlannerOptions::kMaxParticles, "]"));
    }
    f.num_particles = s.num_particles();
  }
  if (absl::Status st = f.Validate(); !st.ok()) return Invalid(field, std::string(st.message()));
  return f;
}

absl::StatusOr<agent::AgentOptions> ApplySettings(const v1::PlannerSettings& settings,
                                                  const v1::FilterSettings& filter,
                                                  agent::AgentOptions base) {
  VTS_ASSIGN_OR_RETURN(base.planner, ApplyPlannerSettings(settings, base.planner, "settings"));
  VTS_ASSIGN_OR_RETURN(base.filter, ApplyFilterSettings(filter, base.filter, "filter"));
  if (absl::Status st = base.Validate(); !st.ok())
    return Invalid("settings", std::string(st.message()));
  return base;
}

void SettingsToProto(const planner::PlannerOptions& p, v1::PlannerSettings* s) {
  s->set_queries(p.max_queries);
  s->set_time_budget_ms(p.time_budget.count() / 1000.0);
  s->set_exploration(p.exploration);
  s->set_action_widening_k(p.action_widening_k);
  s->set_action_widening_alpha(p.action_widening_alpha);
  s->set_observation_widening_k(p.observation_widening_k);
  s->set_observation_widening_alpha(p.observation_widening_alpha);
  s->set_particles_per_node(p.particles_per_node);
  s->set_max_depth(p.max_depth);
  s->set_max_backup(p.max_backup);
  s->set_threads(p.threads);
  s->set_reward_ordered_widening(p.reward_ordered_widening);
}

void FilterSettingsToProto(const belief::FilterOptions& f, v1::FilterSettings* s) {
  s->set_num_particles(f.num_particles);
  s->set_min_proposals(f.min_proposals);
  s->set_hold_goal_particles(f.hold_goal_particles);
  s->set_roughening(f.roughening);
  s->set_mirrored_start(f.mirrored_start);
  s->set_reseed_below(f.reseed_below);
}

absl::StatusOr<domain::TaskOverrides> TaskFromProto(const v1::TaskOverrides& proto,
                                                    const std::string& field) {
  domain::TaskOverrides task;
  if (proto.extra_traps_size() > wire::kMaxExtraTraps) {
    return Invalid(field + ".extra_traps",
                   absl::StrCat("has ", proto.extra_traps_size(), " regions; at most ",
                                wire::kMaxExtraTraps, " are accepted"));
  }
  for (int i = 0; i < proto.extra_traps_size(); ++i) {
    VTS_ASSIGN_OR_RETURN(
        domain::Region r,
        RegionFromProto(proto.extra_traps(i), absl::StrCat(field, ".extra_traps[", i, "]")));
    task.extra_traps.push_back(r);
  }
  if (proto.has_goal()) {
    VTS_ASSIGN_OR_RETURN(task.goal, RegionFromProto(proto.goal(), field + ".goal"));
  }
  return task;
}

void TaskToProto(const domain::TaskOverrides& task, v1::TaskOverrides* proto) {
  auto set = [](const domain::Region& r, v1::Region* out) {
    out->set_x(r.x);
    out->set_y(r.y);
    out->set_radius(r.radius);
    out->set_width(r.width);
    out->set_height(r.height);
  };
  for (const domain::Region& r : task.extra_traps) set(r, proto->add_extra_traps());
  if (task.goal.has_value()) set(*task.goal, proto->mutable_goal());
}

void PlanToProto(const planner::PlanResult& plan, const Eigen::VectorXf& action_vector,
                 v1::PlanResponse* proto) {
  proto->set_action(plan.action);
  proto->mutable_action_vector()->Assign(action_vector.data(),
                                         action_vector.data() + action_vector.size());
  v1::PlanDiagnostics* d = proto->mutable_diagnostics();
  d->set_queries(plan.queries);
  d->set_belief_nodes(plan.belief_nodes);
  d->set_action_nodes(plan.action_nodes);
  d->set_max_depth(plan.max_depth);
  for (const planner::RootActionStats& a : plan.root_actions) {
    v1::RootAction* r = d->add_root_actions();
    r->set_action(a.action);
    r->set_q(a.q);
    r->set_visits(a.visits);
  }
  d->set_elapsed_ms(plan.elapsed.count() / 1000.0);
  d->set_truncated(plan.truncated);
  d->set_fallback(plan.fallback);
}

planner::PlanResult PlanFromProto(const v1::PlanResponse& proto) {
  planner::PlanResult plan;
  const v1::PlanDiagnostics& d = proto.diagnostics();
  plan.action = proto.action();
  plan.queries = d.queries();
  plan.belief_nodes = d.belief_nodes();
  plan.action_nodes = d.action_nodes();
  plan.max_depth = d.max_depth();
  for (const v1::RootAction& r : d.root_actions()) {
    plan.root_actions.push_back({r.action(), r.q(), r.visits()});
  }
  // A server's diagnostic: a value no duration holds (NaN, infinite, negative, past int64
  // microseconds, where the cast would be undefined) reads as zero.
  const double elapsed_us = d.elapsed_ms() * 1000.0;
  plan.elapsed = std::chrono::microseconds(
      std::isfinite(elapsed_us) && elapsed_us >= 0 && elapsed_us < 9e18
          ? static_cast<int64_t>(elapsed_us)
          : 0);
  plan.truncated = d.truncated();
  plan.fallback = d.fallback();
  return plan;
}

void BeliefToProto(const belief::ParticleBelief& belief, v1::GetBeliefResponse* proto) {
  const ParticleSet& p = belief.particles;
  proto->set_step(belief.step);
  proto->set_num_particles(p.size());
  proto->set_state_dim(p.dim());
  proto->mutable_states()->Assign(p.states.data(), p.states.data() + p.states.size());
  proto->mutable_weights()->Assign(p.weights.data(), p.weights.data() + p.weights.size());
}

absl::StatusOr<ParticleSet> BeliefFromProto(const v1::GetBeliefResponse& proto) {
  const int n = proto.num_particles(), d = proto.state_dim();
  if (n < 0 || d < 0 || proto.states_size() != int64_t{n} * d || proto.weights_size() != n) {
    return absl::InvalidArgumentError(
        absl::StrCat("belief: ", proto.states_size(), " state values and ", proto.weights_size(),
                     " weights do not fit ", n, " particles of dimension ", d));
  }
  ParticleSet set;
  set.Resize(n, d);
  std::copy(proto.states().begin(), proto.states().end(), set.states.data());
  std::copy(proto.weights().begin(), proto.weights().end(), set.weights.data());
  return set;
}

}  // namespace vts::wire
