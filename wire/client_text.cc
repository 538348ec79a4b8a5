// File: client_text.cc
#include "wire/client_text.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "wire/limits.h"

namespace vts::wire {

std::string QuoteClientText(absl::string_view text) {
  std::string out = "'";
  const absl::string_view shown = text.substr(0, kQuotedPrefixChars);
  for (const char c : shown) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte >= 0x7f || c == '\'' || c == '\\') {
      absl::StrAppendFormat(&out, "\\x%02x", byte);
    } else {
      out.push_back(c);
    }
  }
  out += "'";
  if (shown.size() < text.size()) absl::StrAppend(&out, "... (", text.size(), " bytes)");
  return out;
}

absl::Status CheckNameLength(absl::string_view field, absl::string_view value) {
  if (value.size() <= kMaxNameBytes) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(field, ": is ", value.size(), " bytes; at most ",
                                                 kMaxNameBytes, " are accepted"));
}

}  // namespace vts::wire
