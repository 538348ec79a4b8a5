// File: log.h
// LogLine: one structured log line on stderr: a JSON object with "ts" (UTC, RFC 3339 with
// microseconds), "level" and the given fields. nlohmann::json escapes every value (quotes,
// newlines, control bytes; invalid UTF-8 is replaced), so a client-sent string cannot forge a line
// or a field. Each line is written with one fwrite, so concurrent lines do not interleave.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <variant>

namespace vts::server {

enum class LogLevel { kInfo, kWarning, kError };

struct LogField {
  std::string_view key;
  std::variant<std::string_view, int64_t, double, bool> value;
};

// The line as written (without the newline); `now_micros` is microseconds since the Unix epoch.
std::string FormatLogLine(LogLevel level, std::initializer_list<LogField> fields,
                          int64_t now_micros);
void LogLine(LogLevel level, std::initializer_list<LogField> fields);

}  // namespace vts::server
