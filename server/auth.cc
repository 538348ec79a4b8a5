// File: auth.cc
#include "server/auth.h"

#include <fstream>

#include "absl/strings/match.h"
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
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const absl::string_view text = absl::StripAsciiWhitespace(line);
    if (text.empty() || absl::StartsWith(text, "#")) continue;
    const std::vector<absl::string_view> fields =
        absl::StrSplit(text, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (fields.size() != 2) {
      return absl::InvalidArgumentError(absl::StrCat("--auth_tokens_file: line ", number,
                                                     " must be `token tenant`, got ", fields.size(),
                                                     " fields"));
    }
    if (fields[0].size() < 16) {
      return absl::InvalidArgumentError(absl::StrCat("--auth_tokens_file: line ", number,
                                                     ": tokens must have at least 16 characters"));
    }
    entries.emplace_back(std::string(fields[0]), std::string(fields[1]));
  }
  if (entries.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--auth_tokens_file: '", path, "' has no token"));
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

absl::StatusOr<std::string> TokenTable::Authenticate(absl::string_view authorization) const {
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
  const std::string* tenant = nullptr;
  for (const auto& [known, name] : *entries) {  // every entry, whether or not one matched
    if (ConstantTimeEquals(token, known)) tenant = &name;
  }
  if (tenant == nullptr) return absl::UnauthenticatedError("the bearer token is not valid");
  return *tenant;
}

absl::StatusOr<std::string> TokenTable::Authenticate(
    const grpc::CallbackServerContext& context) const {
  const auto& metadata = context.client_metadata();
  const auto found = metadata.find("authorization");
  if (found == metadata.end()) return Authenticate(absl::string_view());
  return Authenticate(absl::string_view(found->second.data(), found->second.size()));
}

}  // namespace vts::server
