// File: read_file.h
// ReadFileNamedByFlag: the whole text of a file a command-line flag names (TLS certificates and
// keys), NOT_FOUND naming the flag and the path when it cannot be read or is empty. Header-only,
// so the server and the clients share it without linking each other.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"

namespace vts {

inline absl::StatusOr<std::string> ReadFileNamedByFlag(const char* flag, const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in || text.str().empty()) {
    return absl::NotFoundError(absl::StrCat("--", flag, ": cannot read '", path, "'"));
  }
  return text.str();
}

}  // namespace vts
