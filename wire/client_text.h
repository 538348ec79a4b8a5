// File: client_text.h
// QuoteClientText: how an error message or a log line shows a string a client sent (a session id,
// a model name): at most kQuotedPrefixChars of it, non-printable bytes escaped, and the full
// length when it was cut, so that a megabyte id neither bloats a reply or a log line nor carries
// control characters into them.
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace vts::wire {

// 'abc' for a short string; 'abcdefgh...' (1048576 bytes) for a long one.
std::string QuoteClientText(absl::string_view text);

// INVALID_ARGUMENT naming `field` when a session id or model name is longer than kMaxNameBytes:
// refused before any lookup, so that it reaches no map, message or log whole.
absl::Status CheckNameLength(absl::string_view field, absl::string_view value);

}  // namespace vts::wire
