// File: floor_nets.h
// The Floor Positioning networks as LibTorch modules: Z is mlp_zpg.h's ZNet, P and G the shared
// ProposalNet and CvaeNet in Floor's shapes, all built from the same FloorArchitecture the
// torch-free inference reads from a bundle and exported under the bundle's tensor names
// (ExportMlpZpgTensors: "z_obs.0.weight", …, "g_log_sigma"). Training-only: this and the other
// core/training files are the only places that include <torch/…>.
#pragma once

#include <torch/torch.h>

#include "core/models/mlp_floor_model.h"
#include "core/training/cvae_net.h"
#include "core/training/mlp_zpg.h"

namespace vts::training {

// G: x = the observation o [N, 4] given c = the state s [N, 2]; the encoder reads [s, o].
CvaeShape FloorCvaeShape(const models::FloorArchitecture& arch);

}  // namespace vts::training
