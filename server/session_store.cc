// File: session_store.cc
#include "server/session_store.h"

#include <sys/random.h>

#include <cerrno>
#include <cstring>
#include <cstdio>
#include <cstdlib>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "wire/client_text.h"

namespace vts::server {

absl::Status SessionNotFound(const std::string& id) {
  return absl::NotFoundError(
      absl::StrCat("session ", wire::QuoteClientText(id), " does not exist or has expired"));
}

absl::Status TenantCapReached(const std::string& tenant, int tenant_cap) {
  return absl::ResourceExhaustedError(
      absl::StrCat("tenant ", wire::QuoteClientText(tenant), " has its cap of ", tenant_cap,
                   " live sessions; close one of its sessions or retry later"));
}

std::string NewSessionId() {
  unsigned char bytes[16];
  size_t filled = 0;
  while (filled < sizeof(bytes)) {
    const ssize_t n = getrandom(bytes + filled, sizeof(bytes) - filled, 0);
    if (n < 0 && errno == EINTR) continue;
    // getrandom only fails for bad arguments or a kernel without it; ids must never be weak.
    if (n < 0) {
      std::fprintf(stderr, "fatal: getrandom failed: %s\n", std::strerror(errno));
      std::abort();
    }
    filled += static_cast<size_t>(n);
  }
  return absl::StrCat(
      "s-", absl::BytesToHexString(absl::string_view(reinterpret_cast<char*>(bytes), sizeof(bytes))));
}

}  // namespace vts::server
