// File: channel_credentials.cc
#include "client/channel_credentials.h"


#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "core/util/read_file.h"

ABSL_FLAG(std::string, tls_ca_file, "",
          "PEM CA certificate(s) the server's certificate must chain to; set: TLS (default: "
          "plaintext)");
ABSL_FLAG(std::string, tls_cert_file, "", "PEM client certificate for mTLS (with --tls_key_file)");
ABSL_FLAG(std::string, tls_key_file, "", "PEM private key of --tls_cert_file");
ABSL_FLAG(std::string, token_file, "",
          "file holding the bearer token sent with every call (a server with --auth_tokens_file)");

namespace vts::client {
absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentialsFromFlags() {
  const std::string ca = absl::GetFlag(FLAGS_tls_ca_file);
  const std::string cert = absl::GetFlag(FLAGS_tls_cert_file);
  const std::string key = absl::GetFlag(FLAGS_tls_key_file);
  if (cert.empty() != key.empty()) {
    return absl::InvalidArgumentError("--tls_cert_file and --tls_key_file go together");
  }
  if (ca.empty()) {
    if (!cert.empty()) {
      return absl::InvalidArgumentError("--tls_cert_file needs --tls_ca_file (TLS) as well");
    }
    return grpc::InsecureChannelCredentials();
  }
  grpc::SslCredentialsOptions options;
  absl::StatusOr<std::string> roots = ReadFileNamedByFlag("tls_ca_file", ca);
  if (!roots.ok()) return roots.status();
  options.pem_root_certs = *roots;
  if (!cert.empty()) {
    absl::StatusOr<std::string> chain = ReadFileNamedByFlag("tls_cert_file", cert);
    if (!chain.ok()) return chain.status();
    absl::StatusOr<std::string> private_key = ReadFileNamedByFlag("tls_key_file", key);
    if (!private_key.ok()) return private_key.status();
    options.pem_cert_chain = *chain;
    options.pem_private_key = *private_key;
  }
  return grpc::SslCredentials(options);
}

absl::StatusOr<std::string> BearerTokenFromFlags() {
  const std::string path = absl::GetFlag(FLAGS_token_file);
  if (path.empty()) return std::string();
  absl::StatusOr<std::string> text = ReadFileNamedByFlag("token_file", path);
  if (!text.ok()) return text.status();
  const std::string token(absl::StripAsciiWhitespace(*text));
  if (token.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--token_file: '", path, "' is empty"));
  }
  return token;
}

}  // namespace vts::client
