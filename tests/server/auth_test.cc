// File: auth_test.cc
// Token files parse or fail by line; a bearer token maps to its tenant and nothing else does;
// Reload takes a rewritten file and keeps the old table when the new one is malformed.
#include "server/auth.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "tests/testing/status_matchers.h"

namespace vts::server {
namespace {

using ::testing::HasSubstr;
using vts::testing::StatusIs;

std::string WriteFile(const std::string& text) {
  const std::string path = ::testing::TempDir() + "/tokens." +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::ofstream(path) << text;
  return path;
}

TEST(TokenTableTest, BearerTokensMapToTheirTenants) {
  const std::string path =
      WriteFile("# comment\n\naaaaaaaaaaaaaaaa1 alpha\n  bbbbbbbbbbbbbbbb2\tbeta  \n");
  auto table = TokenTable::Load(path);
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_EQ((*table)->size(), 2);
  EXPECT_EQ((*table)->Authenticate("Bearer aaaaaaaaaaaaaaaa1")->name, "alpha");
  EXPECT_EQ((*table)->Authenticate("Bearer bbbbbbbbbbbbbbbb2")->name, "beta");
  EXPECT_EQ((*table)->Authenticate("Bearer bbbbbbbbbbbbbbbb2")->max_sessions, 0);
  for (const char* bad :
       {"", "aaaaaaaaaaaaaaaa1", "Bearer ", "Bearer aaaaaaaaaaaaaaaa", "Bearer aaaaaaaaaaaaaaaa1x",
        "bearer aaaaaaaaaaaaaaaa1", "Bearer alpha"}) {
    EXPECT_THAT((*table)->Authenticate(bad), StatusIs(absl::StatusCode::kUnauthenticated)) << bad;
  }
}

TEST(TokenTableTest, AThirdFieldIsTheTenantsSessionCapForAllItsTokens) {
  auto table = TokenTable::Load(
      WriteFile("aaaaaaaaaaaaaaaa1 alpha 3\naaaaaaaaaaaaaaaa2 alpha\nbbbbbbbbbbbbbbbb1 beta\n"));
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_EQ((*table)->Authenticate("Bearer aaaaaaaaaaaaaaaa1")->max_sessions, 3);
  EXPECT_EQ((*table)->Authenticate("Bearer aaaaaaaaaaaaaaaa2")->max_sessions, 3);  // a rotated token
  EXPECT_EQ((*table)->Authenticate("Bearer bbbbbbbbbbbbbbbb1")->max_sessions, 0);
  EXPECT_THAT(TokenTable::Load(WriteFile("aaaaaaaaaaaaaaaa1 alpha 3\naaaaaaaaaaaaaaaa2 alpha 4\n")),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("line 2: tenant 'alpha' has max_sessions 3 on line 1")));
  for (const char* bad : {"0", "-1", "x", "2.5", "99999999999"}) {
    EXPECT_THAT(TokenTable::Load(WriteFile(absl::StrCat("aaaaaaaaaaaaaaaa1 alpha ", bad, "\n"))),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         HasSubstr("line 1: max_sessions must be an integer >= 1")))
        << bad;
  }
}

TEST(TokenTableTest, MalformedFilesAreRefusedByLine) {
  EXPECT_THAT(TokenTable::Load(WriteFile("aaaaaaaaaaaaaaaa1 alpha 1 extra\n")),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("line 1")));
  EXPECT_THAT(TokenTable::Load(WriteFile("# only\nshort alpha\n")),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("line 2")));
  EXPECT_THAT(TokenTable::Load(WriteFile("# nothing\n")),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no token")));
  EXPECT_THAT(TokenTable::Load("/nonexistent/tokens"), StatusIs(absl::StatusCode::kNotFound));
}

TEST(TokenTableTest, ReloadTakesANewFileAndKeepsTheOldOneWhenBroken) {
  const std::string path = WriteFile("aaaaaaaaaaaaaaaa1 alpha\n");
  auto table = TokenTable::Load(path);
  ASSERT_TRUE(table.ok()) << table.status();
  std::ofstream(path) << "cccccccccccccccc3 gamma\n";
  ASSERT_TRUE((*table)->Reload().ok());
  EXPECT_EQ((*table)->Authenticate("Bearer cccccccccccccccc3")->name, "gamma");
  EXPECT_FALSE((*table)->Authenticate("Bearer aaaaaaaaaaaaaaaa1").ok());
  std::ofstream(path) << "broken\n";
  EXPECT_FALSE((*table)->Reload().ok());
  EXPECT_EQ((*table)->Authenticate("Bearer cccccccccccccccc3")->name, "gamma");
}

TEST(TokenTableTest, ConstantTimeEqualsComparesWholeStrings) {
  EXPECT_TRUE(ConstantTimeEquals("abc", "abc"));
  EXPECT_TRUE(ConstantTimeEquals("", ""));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abd"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "ab"));
  EXPECT_FALSE(ConstantTimeEquals("ab", std::string("ab\0", 3)));
}

}  // namespace
}  // namespace vts::server
