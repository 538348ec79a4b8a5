#include "core/training/floor_nets.h"

namespace vts::training {

CvaeShape FloorCvaeShape(const models::FloorArchitecture& arch) {
  // Start wide (σ = 0.3 normalized) and let the NLL shrink it to the sensor noise.
  return {arch.g_enc, arch.g_dec, arch.latent_dim, 0.3, CvaeShape::EncoderInput::kConditionFirst};
}

}  // namespace vts::training
