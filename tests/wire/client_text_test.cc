// File: client_text_test.cc
// Client strings in messages: short ones quoted whole, long ones cut to kQuotedPrefixChars with
// their length, control and non-ASCII bytes escaped; over-long names refused by field.
#include "wire/client_text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/status_matchers.h"
#include "wire/limits.h"

namespace vts::wire {
namespace {

using ::testing::HasSubstr;
using vts::testing::StatusIs;

TEST(ClientTextTest, QuotesAShortPrefixEscaped) {
  EXPECT_EQ(QuoteClientText("s-12"), "'s-12'");
  EXPECT_EQ(QuoteClientText("a'b\n\xff"), "'a\\x27b\\x0a\\xff'");
  const std::string huge(1 << 20, 'x');
  const std::string quoted = QuoteClientText(huge);
  EXPECT_EQ(quoted, "'" + std::string(kQuotedPrefixChars, 'x') + "'... (1048576 bytes)");
}

TEST(ClientTextTest, RefusesNamesOverTheLimit) {
  EXPECT_TRUE(CheckNameLength("session_id", std::string(kMaxNameBytes, 'a')).ok());
  EXPECT_THAT(CheckNameLength("session_id", std::string(kMaxNameBytes + 1, 'a')),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("session_id: is 129 bytes; at most 128")));
}

}  // namespace
}  // namespace vts::wire
