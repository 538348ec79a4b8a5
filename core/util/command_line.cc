// File: command_line.cc
#include "core/util/command_line.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <string_view>

#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/flags/usage_config.h"
#include "absl/strings/match.h"

namespace vts {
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

std::vector<char*> ParseCommandLine(int argc, char** argv, absl::string_view usage) {
  absl::FlagsUsageConfig config;
  // A binary's own flags are all those not defined inside abseil: only the files it links define
  // flags, so these are its main file's and the shared ones (client/channel_credentials.cc's).
  config.contains_help_flags = [](absl::string_view file) {
    return !absl::StrContains(file, "absl/");
  };
  config.contains_helpshort_flags = config.contains_help_flags;
  absl::SetFlagsUsageConfig(config);
  absl::SetProgramUsageMessage(usage);
  std::vector<char*> args = FlagfilesFirst(argc, argv);
  return absl::ParseCommandLine(static_cast<int>(args.size()), args.data());
}

int RunMain(absl::string_view name, int argc, char** argv, absl::string_view usage,
            absl::Status (*run)()) {
  ParseCommandLine(argc, argv, usage);
  const absl::Status status = run();
  if (status.ok()) return 0;
  std::fprintf(stderr, "%s: %s\n", std::string(name).c_str(), status.ToString().c_str());
  return 1;
}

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

}  // namespace vts
