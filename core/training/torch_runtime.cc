#include "core/training/torch_runtime.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>
#include <torch/torch.h>
#include <torch/version.h>

#include <fstream>

#include "absl/strings/str_cat.h"

namespace vts::training {
namespace {

void SetBlasThreads(int threads) {
  // OpenBLAS's own pthreads fight torch's OpenMP pool on 2 cores (measured 5x slower); the
  // small matrices here gain nothing from BLAS-level threading.
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
    f(threads);
  }
}

}  // namespace

void SeedTorch(uint64_t seed, int threads) {
  torch::set_num_threads(threads);
  SetBlasThreads(1);
  torch::manual_seed(seed);
}

std::string TorchBlasInfo() {
  const std::string config = at::show_config();
  const size_t at = config.find("BLAS_INFO=");
  std::string built = "unknown";
  if (at != std::string::npos) {
    const size_t end = config.find_first_of(", \n", at);
    built = config.substr(at + 10, end == std::string::npos ? std::string::npos : end - at - 10);
  }
  // Debian builds LibTorch against the generic libblas.so.3 interface; which library serves it is
  // chosen by update-alternatives, so look at what is actually mapped into the process.
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (line.find("openblas") != std::string::npos) return absl::StrCat(built, "+openblas");
  }
  return built;
}

std::string TorchVersion() {
  return absl::StrCat(TORCH_VERSION_MAJOR, ".", TORCH_VERSION_MINOR, ".", TORCH_VERSION_PATCH);
}

}  // namespace vts::training
