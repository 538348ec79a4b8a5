// File: command_line.cc
#include "server/command_line.h"

#include <algorithm>
#include <string_view>

namespace vts::server {
namespace {

// "--flagfile=x" / "-flagfile=x": 1 argument; "--flagfile x" / "-flagfile x": 2; otherwise 0.
int FlagfileArguments(std::string_view arg, bool has_next) {
  if (arg.starts_with("--")) {
    arg.remove_prefix(2);
  } else if (arg.starts_with("-")) {
    arg.remove_prefix(1);
  } else {
    return 0;
  }
  if (arg.starts_with("flagfile=")) return 1;
  if (arg == "flagfile") return has_next ? 2 : 1;  // a missing value is abseil's error to report
  return 0;
}

}  // namespace

std::vector<char*> FlagfilesFirst(int argc, char** argv) {
  std::vector<char*> files, rest;
  int i = 1;
  for (; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--") break;
    const int n = FlagfileArguments(argv[i], i + 1 < argc);
    auto& into = n > 0 ? files : rest;
    for (int k = 0; k < std::max(n, 1); ++k) into.push_back(argv[i + k]);
    i += std::max(n, 1) - 1;
  }
  std::vector<char*> out{argv[0]};
  out.insert(out.end(), files.begin(), files.end());
  out.insert(out.end(), rest.begin(), rest.end());
  out.insert(out.end(), argv + i, argv + argc);
  return out;
}

}  // namespace vts::server
