// File: render.h
// RenderEpisode: writes the pictures of one traced episode to a folder — one PNG per step
// (episode_<k>_step_<t>.png: map, true path so far, current particles) and a summary
// (episode_<k>.png: the whole path with the final belief).
#pragma once

#include <string>

#include "absl/status/status.h"
#include "core/domain/domain.h"
#include "core/eval/episode_runner.h"

namespace vts::eval {

absl::Status RenderEpisode(const domain::Domain& domain, const EpisodeTrace& trace, int episode,
                           const std::string& directory);

}  // namespace vts::eval
