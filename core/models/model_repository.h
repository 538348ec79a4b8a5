// File: model_repository.h
// The rules of a models directory beyond one bundle (bundle.h): models/<name>/<version>/ is served
// as "<name>/<version>"; a version folder "v<N>" (N decimal) orders by N, so "<name>/latest"
// means the highest-numbered version of <name> (an alias, never a folder: a folder named "latest"
// is refused); folders whose name starts with '.' are versions being copied in and are not
// listed (ListBundles). A RepositoryPolicy picks which of the versions found a server serves:
// all of them, the latest of each name, or a given list; an allow-list of names applies to all
// three.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/models/bundle.h"

namespace vts::models {

inline constexpr char kLatestVersion[] = "latest";
// "<world>/analytic": a world's analytic model, on the world file of its newest version (reserved
// like "latest": never a folder).
inline constexpr char kAnalyticVersion[] = "analytic";

// N for "vN" (1 to 9 digits); nullopt for any other version name.
std::optional<int64_t> VersionNumber(absl::string_view version);

// "floor/v3" → {"floor", "v3"}; nullopt unless both parts are non-empty around exactly one '/'.
std::optional<std::pair<std::string, std::string>> SplitModelName(absl::string_view name);

// Of `names` ("<name>/<version>"), the highest-numbered version of `model`; nullopt when it has
// no numbered version.
std::optional<std::string> LatestVersionOf(const std::vector<std::string>& names,
                                           absl::string_view model);

enum class VersionPolicy { kAll, kLatest, kSpecific };

struct RepositoryPolicy {
  VersionPolicy versions = VersionPolicy::kAll;
  std::vector<std::string> specific;  // "<name>/<version>" entries, kSpecific only
  std::vector<std::string> allow;     // model names served; empty: every name

  // From the server's flags: `policy` all|latest|specific; `specific` and `allow` comma-separated.
  // INVALID_ARGUMENT naming the flag for an unknown policy, specific without versions or
  // versions without specific, an entry that is not <name>/<version> (or not a bare name in
  // `allow`), or a specific version whose name `allow` leaves out.
  static absl::StatusOr<RepositoryPolicy> Parse(absl::string_view policy,
                                                absl::string_view specific,
                                                absl::string_view allow);
};

// What a policy serves out of a repository listing.
struct Selection {
  std::vector<BundleInfo> serve;  // in the listing's order
  // Named by the policy but missing (NOT_FOUND), or a version folder named "latest"
  // (INVALID_ARGUMENT): reported like a bundle that failed to load.
  std::vector<std::pair<std::string, absl::Status>> errors;
};

Selection SelectBundles(const std::vector<BundleInfo>& found, const RepositoryPolicy& policy);

}  // namespace vts::models
