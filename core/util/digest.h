// File: digest.h
// A 64-bit FNV-1a digest: stable across processes, builds and machines (unlike std::hash or
// absl::Hash), which is what values shared by replicas need. Not a cryptographic hash: it guards
// against accidents (truncated snapshots, a retry that differs from the original call).
#pragma once

#include <cstdint>
#include "absl/strings/string_view.h"

namespace vts {

inline uint64_t Fnv1a64(absl::string_view bytes) {
  uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) hash = (hash ^ c) * 0x100000001b3ull;
  return hash;
}

}  // namespace vts
