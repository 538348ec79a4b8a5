#include "core/eval/render.h"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/domain/floor_render.h"
#include "core/domain/light_dark_render.h"

namespace vts::eval {
namespace {

absl::StatusOr<cv::Mat> Frame(const domain::Domain& domain, const EpisodeTrace& trace, size_t t) {
  const std::vector<Eigen::RowVectorXf> path(trace.true_states.begin(),
                                             trace.true_states.begin() + t + 1);
  const ParticleSet& belief = trace.beliefs[std::min(t, trace.beliefs.size() - 1)];
  if (const auto* floor = dynamic_cast<const domain::FloorPositioning*>(&domain)) {
    return domain::RenderFloor(*floor, path, belief);
  }
  if (const auto* light_dark = dynamic_cast<const domain::LightDark*>(&domain)) {
    const Observation* image = t < trace.observations.size() ? &trace.observations[t] : nullptr;
    return domain::DrawLightDark(*light_dark, &belief, trace.true_states[t], image);
  }
  return absl::UnimplementedError(
      absl::StrCat("no renderer for domain '", domain.spec().name, "'"));
}

}  // namespace

absl::Status RenderEpisode(const domain::Domain& domain, const EpisodeTrace& trace, int episode,
                           const std::string& directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot create render directory '", directory, "': ", ec.message()));
  }
  if (trace.beliefs.empty()) return absl::InvalidArgumentError("empty episode trace");
  for (size_t t = 0; t < trace.true_states.size(); ++t) {
    auto frame = Frame(domain, trace, t);
    if (!frame.ok()) return frame.status();
    const std::string name = t + 1 == trace.true_states.size()
                                 ? absl::StrFormat("episode_%d.png", episode)
                                 : absl::StrFormat("episode_%d_step_%03d.png", episode, t);
    const std::string path = (std::filesystem::path(directory) / name).string();
    if (!cv::imwrite(path, *frame)) {
      return absl::InternalError(absl::StrCat("failed to write '", path, "'"));
    }
  }
  return absl::OkStatus();
}

}  // namespace vts::eval
