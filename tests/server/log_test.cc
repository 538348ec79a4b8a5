// File: log_test.cc
// A log line is one JSON object with a timestamp and a level, whatever a client put into a field:
// quotes, newlines and a forged "}\n{" stay inside their string, invalid UTF-8 is replaced.
#include "server/log.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace vts::server {
namespace {

TEST(LogTest, LineIsOneEscapedJsonObjectWithTimestampAndLevel) {
  const std::string forged = "x\"}\n{\"rpc\":\"forged\",\"session\":\"y";
  const std::string line = FormatLogLine(
      LogLevel::kWarning, {{"rpc", "Observe"}, {"session", forged}, {"us", int64_t{42}}},
      /*now_micros=*/1'700'000'000'123'456);
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  const nlohmann::json parsed = nlohmann::json::parse(line);
  EXPECT_EQ(parsed["ts"], "2023-11-14T22:13:20.123456Z");
  EXPECT_EQ(parsed["level"], "warning");
  EXPECT_EQ(parsed["rpc"], "Observe");
  EXPECT_EQ(parsed["session"], forged);
  EXPECT_EQ(parsed["us"], 42);
  EXPECT_EQ(parsed.size(), 5u);
}

TEST(LogTest, InvalidUtf8AndControlBytesDoNotBreakTheLine) {
  const std::string bytes = "\xff\xfe\x01\r\x1b[31m";
  const std::string line = FormatLogLine(LogLevel::kInfo, {{"session", bytes}}, 0);
  EXPECT_EQ(line.find_first_of("\n\r\x1b"), std::string::npos) << line;
  const nlohmann::json parsed = nlohmann::json::parse(line);
  EXPECT_EQ(parsed["level"], "info");
  EXPECT_EQ(parsed["ts"], "1970-01-01T00:00:00.000000Z");
  EXPECT_THAT(parsed["session"].get<std::string>(), ::testing::HasSubstr("[31m"));
}

}  // namespace
}  // namespace vts::server
