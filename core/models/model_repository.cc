#include "core/models/model_repository.h"

#include <algorithm>
#include <map>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace vts::models {
namespace {

std::vector<std::string> SplitList(absl::string_view list) {
  std::vector<std::string> out;
  for (absl::string_view part : absl::StrSplit(list, ',', absl::SkipWhitespace())) {
    out.emplace_back(absl::StripAsciiWhitespace(part));
  }
  return out;
}

}  // namespace

std::optional<int64_t> VersionNumber(absl::string_view version) {
  if (version.size() < 2 || version.size() > 10 || version[0] != 'v') return std::nullopt;
  const absl::string_view digits = version.substr(1);
  if (!std::all_of(digits.begin(), digits.end(), absl::ascii_isdigit)) return std::nullopt;
  int64_t n = 0;
  if (!absl::SimpleAtoi(digits, &n)) return std::nullopt;
  return n;
}

std::optional<std::pair<std::string, std::string>> SplitModelName(absl::string_view name) {
  const std::vector<absl::string_view> parts = absl::StrSplit(name, '/');
  if (parts.size() != 2 || parts[0].empty() || parts[1].empty()) return std::nullopt;
  return std::make_pair(std::string(parts[0]), std::string(parts[1]));
}

std::optional<std::string> LatestVersionOf(const std::vector<std::string>& names,
                                           absl::string_view model) {
  std::optional<std::string> best;
  int64_t best_number = -1;
  for (const std::string& name : names) {
    const auto split = SplitModelName(name);
    if (!split.has_value() || split->first != model) continue;
    const std::optional<int64_t> n = VersionNumber(split->second);
    if (n.has_value() && *n > best_number) {
      best_number = *n;
      best = name;
    }
  }
  return best;
}

absl::StatusOr<RepositoryPolicy> RepositoryPolicy::Parse(absl::string_view policy,
                                                         absl::string_view specific,
                                                         absl::string_view allow) {
  RepositoryPolicy p;
  if (policy == "all") {
    p.versions = VersionPolicy::kAll;
  } else if (policy == "latest") {
    p.versions = VersionPolicy::kLatest;
  } else if (policy == "specific") {
    p.versions = VersionPolicy::kSpecific;
  } else {
    return absl::InvalidArgumentError(absl::StrCat(
        "--model_policy: '", policy.substr(0, 40), "' is not all, latest or specific"));
  }
  p.specific = SplitList(specific);
  p.allow = SplitList(allow);
  if (p.versions == VersionPolicy::kSpecific && p.specific.empty()) {
    return absl::InvalidArgumentError(
        "--model_policy specific needs --model_versions (e.g. floor/v1,lightdark/v3)");
  }
  if (p.versions != VersionPolicy::kSpecific && !p.specific.empty()) {
    return absl::InvalidArgumentError(
        "--model_versions applies to --model_policy specific only");
  }
  for (const std::string& entry : p.specific) {
    const auto split = SplitModelName(entry);
    if (!split.has_value() || split->second == kLatestVersion) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--model_versions: '", absl::string_view(entry).substr(0, 80),
          "' is not <name>/<version> (latest is an alias, use --model_policy latest)"));
    }
    if (!p.allow.empty() &&
        std::find(p.allow.begin(), p.allow.end(), split->first) == p.allow.end()) {
      return absl::InvalidArgumentError(absl::StrCat("--model_versions names ", entry,
                                                     " but --model_allow leaves out ",
                                                     split->first));
    }
  }
  for (const std::string& name : p.allow) {
    if (name.find('/') != std::string::npos) {
      return absl::InvalidArgumentError(
          absl::StrCat("--model_allow: '", absl::string_view(name).substr(0, 80),
                       "' is not a model name (floor, not floor/v1)"));
    }
  }
  return p;
}

Selection SelectBundles(const std::vector<BundleInfo>& found, const RepositoryPolicy& policy) {
  Selection selection;
  const std::set<std::string> allow(policy.allow.begin(), policy.allow.end());
  std::vector<const BundleInfo*> candidates;
  std::vector<std::string> names;
  for (const BundleInfo& info : found) {
    const auto split = SplitModelName(info.name);
    if (!split.has_value()) continue;  // ListBundles names every entry <name>/<version>
    if (!allow.empty() && allow.count(split->first) == 0) continue;
    if (split->second == kLatestVersion || split->second == kAnalyticVersion) {
      selection.errors.emplace_back(
          info.name, absl::InvalidArgumentError(absl::StrCat(
                         info.path, ": '", split->second,
                         "' is a reserved model name (the highest version, or a world's analytic "
                         "model), not a version folder name; rename it v<N>")));
      continue;
    }
    candidates.push_back(&info);
    names.push_back(info.name);
  }
  std::set<std::string> wanted;
  switch (policy.versions) {
    case VersionPolicy::kAll:
      wanted.insert(names.begin(), names.end());
      break;
    case VersionPolicy::kLatest:
      for (const std::string& name : names) {
        const std::string model = SplitModelName(name)->first;
        if (auto latest = LatestVersionOf(names, model); latest.has_value()) wanted.insert(*latest);
      }
      break;
    case VersionPolicy::kSpecific:
      for (const std::string& entry : policy.specific) {
        if (std::find(names.begin(), names.end(), entry) == names.end()) {
          selection.errors.emplace_back(
              entry, absl::NotFoundError(absl::StrCat(
                         "--model_versions names ", entry, " but the repository has no such "
                         "version folder with a manifest.json")));
        }
        wanted.insert(entry);
      }
      break;
  }
  for (const BundleInfo* info : candidates) {
    if (wanted.count(info->name) > 0) selection.serve.push_back(*info);
  }
  return selection;
}

}  // namespace vts::models
