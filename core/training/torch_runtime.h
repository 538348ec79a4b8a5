// File: torch_runtime.h
// The process-wide LibTorch settings a training run starts with (thread counts, the global torch
// seed that initializes the networks) and a description of the BLAS serving it, for the bundle's
// manifest. Torch-free header.
#pragma once

#include <cstdint>
#include <string>

namespace vts::training {

// torch intra-op threads = `threads`, OpenBLAS threads = 1, torch's global seed = `seed`. Called
// before the networks are built, so that their initial weights are a function of the seed.
void SeedTorch(uint64_t seed, int threads);

// The BLAS LibTorch was built with, plus "+openblas" when OpenBLAS serves it in this process.
std::string TorchBlasInfo();

// "major.minor.patch" of the LibTorch in use.
std::string TorchVersion();

}  // namespace vts::training
