// File: misshapen_observations.h
// Observations of the wrong shape for a domain, shared by the domain and model conformance suites.
#pragma once

#include <cmath>
#include <vector>

#include "core/domain/domain.h"

namespace vts::testing {

// Observations no domain may accept: empty, one value too many or too few, a vector where an
// image is expected and the other way round, and non-finite values.
inline std::vector<Observation> MisshapenObservations(const domain::DomainSpec& spec) {
  std::vector<Observation> bad;
  bad.push_back(Observation{});
  if (spec.observation_dim > 0) {
    bad.push_back(Observation::FromValues(std::vector<float>(spec.observation_dim + 1, 0.5f)));
    if (spec.observation_dim > 1) {
      bad.push_back(Observation::FromValues(std::vector<float>(spec.observation_dim - 1, 0.5f)));
    }
    std::vector<float> nan(spec.observation_dim, 0.5f);
    nan.back() = std::nanf("");
    bad.push_back(Observation::FromValues(nan));
    std::vector<float> inf(spec.observation_dim, 0.5f);
    inf.front() = INFINITY;
    bad.push_back(Observation::FromValues(inf));
    Observation image;
    image.height = image.width = 2;
    image.channels = 3;
    image.pixels.assign(12, 0);
    bad.push_back(image);
  } else {
    bad.push_back(Observation::FromValues({0.5f, 0.5f}));
    Observation small;
    small.height = spec.image_height / 2;
    small.width = spec.image_width / 2;
    small.channels = spec.image_channels;
    small.pixels.assign(static_cast<size_t>(small.height) * small.width * small.channels, 0);
    bad.push_back(small);
  }
  return bad;
}

}  // namespace vts::testing
