// File: auth.cc
#include "server/auth.h"

#include <fstream>
#include <map>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace vts::server {

bool ConstantTimeEquals(absl::string_view a, absl::string_view b) {
  const size_t n = std::max(a.size(), b.size());
  unsigned char difference = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? a[i] : 0, y = i < b.size() ? b[i] : 0;
    difference |= x ^ y;
  }
  return difference == 0;
}

absl::StatusOr<TokenTable::Entries> TokenTable::Parse(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("--auth_tokens_file: cannot read '", path, "'"));
  Entries entries;
  std::map<std::string, std::pair<int, int>> caps;  // tenant -> cap, the line that gave it
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const absl::string_view text = absl::StripAsciiWhitespace(line);
    if (text.empty() || absl::StartsWith(text, "#")) continue;
    const std::vector<absl::string_view> fields =
        absl::StrSplit(text, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (fields.size() != 2 && fields.size() != 3) {
      return absl::InvalidArgumentError(absl::StrCat("--auth_tokens_file: line ", number,
                                                     " must be `token tenant [max_sessions]`, got ",
                                                     fields.size(), " fields"));
    }
    if (fields[0].size() < 16) {
      return absl::InvalidArgumentError(absl::StrCat("--auth_tokens_file: line ", number,
                                                     ": tokens must have at least 16 characters"));
    }
    Tenant tenant{std::string(fields[1]), 0};
    if (fields.size() == 3) {
      if (!absl::SimpleAtoi(fields[2], &tenant.max_sessions) || tenant.max_sessions < 1) {
        return absl::InvalidArgumentError(
            absl::StrCat("--auth_tokens_file: line ", number,
                         ": max_sessions must be an integer >= 1, got '",
                         fields[2].substr(0, 16), "'"));
      }
      const auto [given, fresh] = caps.try_emplace(tenant.name, tenant.max_sessions, number);
      if (!fresh && given->second.first != tenant.max_sessions) {
        return absl::InvalidArgumentError(absl::StrCat(
            "--auth_tokens_file: line ", number, ": tenant '", tenant.name, "' has max_sessions ",
            given->second.first, " on line ", given->second.second));
      }
    }
    entries.emplace_back(std::string(fields[0]), std::move(tenant));
  }
  if (entries.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--auth_tokens_file: '", path, "' has no token"));
  }
  // A cap given on one of a tenant's lines holds for every token of that tenant.
  for (auto& [token, tenant] : entries) {
    if (const auto it = caps.find(tenant.name); it != caps.end()) {
      tenant.max_sessions = it->second.first;
    }
  }
  return entries;
}

absl::StatusOr<std::unique_ptr<TokenTable>> TokenTable::Load(const std::string& path) {
  absl::StatusOr<Entries> entries = Parse(path);
  if (!entries.ok()) return entries.status();
  return std::unique_ptr<TokenTable>(new TokenTable(path, std::move(*entries)));
}

absl::Status TokenTable::Reload() {
  absl::StatusOr<Entries> entries = Parse(path_);
  if (!entries.ok()) return entries.status();
  auto table = std::make_shared<const Entries>(std::move(*entries));
  std::lock_guard<std::mutex> lock(mutex_);
  entries_ = std::move(table);
  return absl::OkStatus();
}

int TokenTable::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(entries_->size());
}

absl::StatusOr<Tenant> TokenTable::Authenticate(absl::string_view authorization) const {
  absl::string_view token = authorization;
  if (!absl::ConsumePrefix(&token, "Bearer ")) {
    return absl::UnauthenticatedError(
        "this server requires `authorization: Bearer <token>` metadata");
  }
  std::shared_ptr<const Entries> entries;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    entries = entries_;
  }
  const Tenant* tenant = nullptr;
  for (const auto& [known, owner] : *entries) {  // every entry, whether or not one matched
    if (ConstantTimeEquals(token, known)) tenant = &owner;
  }
  if (tenant == nullptr) return absl::UnauthenticatedError("the bearer token is not valid");
  return *tenant;
}

absl::StatusOr<Tenant> TokenTable::Authenticate(
    const grpc::CallbackServerContext& context) const {
  const auto& metadata = context.client_metadata();
  const auto found = metadata.find("authorization");
  if (found == metadata.end()) return Authenticate(absl::string_view());
  return Authenticate(absl::string_view(found->second.data(), found->second.size()));
}

}  // namespace vts::server
