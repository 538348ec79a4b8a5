// File: auth.h
// TokenTable: bearer tokens and the tenant each one stands for, from --auth_tokens_file (one
// `token tenant [max_sessions]` per line; blank lines and lines starting with # are skipped). The
// optional third field is the tenant's own cap on its live sessions; lines of one tenant (several
// tokens, as while one is rotated) that give a cap must give the same one. Reload() reads
// the file again (vts-server does on SIGHUP); a file that fails to parse leaves the previous table
// in force. Authenticate() compares the presented token with every known one in time that does not
// depend on where they differ, so a caller cannot find a token byte by byte. Thread safe.
#pragma once

#include <grpcpp/server_context.h>

#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace vts::server {

struct Tenant {
  std::string name;
  int max_sessions = 0;  // the file's cap for this tenant; 0: none given
};

class TokenTable {
 public:
  // NOT_FOUND / INVALID_ARGUMENT (with the line number) when the file is unreadable or malformed.
  static absl::StatusOr<std::unique_ptr<TokenTable>> Load(const std::string& path);

  absl::Status Reload();
  int size() const;

  // The tenant of `authorization` ("Bearer <token>"); UNAUTHENTICATED otherwise.
  absl::StatusOr<Tenant> Authenticate(absl::string_view authorization) const;
  // Reads the call's `authorization` metadata.
  absl::StatusOr<Tenant> Authenticate(const grpc::CallbackServerContext& context) const;

 private:
  using Entries = std::vector<std::pair<std::string, Tenant>>;  // token, tenant
  static absl::StatusOr<Entries> Parse(const std::string& path);
  explicit TokenTable(std::string path, Entries entries)
      : path_(std::move(path)), entries_(std::make_shared<const Entries>(std::move(entries))) {}

  const std::string path_;
  mutable std::mutex mutex_;  // guards entries_ (the pointer; a table is immutable once built)
  std::shared_ptr<const Entries> entries_;
};

// Equal contents, in time that depends only on the lengths.
bool ConstantTimeEquals(absl::string_view a, absl::string_view b);

}  // namespace vts::server
