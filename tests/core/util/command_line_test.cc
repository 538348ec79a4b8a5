// File: command_line_test.cc
// FlagfilesFirst moves every --flagfile in front of the other flags (both spellings, order of the
// files kept, "--" and what follows untouched), so the command line overrides a file.
#include "core/util/command_line.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace vts {
namespace {

using ::testing::ElementsAre;

std::vector<std::string> Reorder(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  std::vector<std::string> out;
  for (char* p : FlagfilesFirst(static_cast<int>(argv.size()), argv.data())) out.push_back(p);
  return out;
}

TEST(FlagfilesFirstTest, MovesFlagfilesBeforeTheOtherFlags) {
  EXPECT_THAT(Reorder({"prog", "--workers=4", "--flagfile=a.flags", "--listen", "x:1",
                       "-flagfile", "b.flags"}),
              ElementsAre("prog", "--flagfile=a.flags", "-flagfile", "b.flags", "--workers=4",
                          "--listen", "x:1"));
}

TEST(FlagfilesFirstTest, LeavesACommandLineWithoutFlagfilesAlone) {
  EXPECT_THAT(Reorder({"prog", "--workers", "4", "positional"}),
              ElementsAre("prog", "--workers", "4", "positional"));
}

TEST(FlagfilesFirstTest, StopsAtTheEndOfFlags) {
  EXPECT_THAT(Reorder({"prog", "--a=1", "--", "--flagfile=x", "--flagfile=y"}),
              ElementsAre("prog", "--a=1", "--", "--flagfile=x", "--flagfile=y"));
}

TEST(FlagfilesFirstTest, ATrailingFlagfileWithoutValueIsLeftForAbseilToReject) {
  EXPECT_THAT(Reorder({"prog", "--a=1", "--flagfile"}), ElementsAre("prog", "--flagfile", "--a=1"));
}

TEST(FlagfilesFirstTest, FlagsThatOnlyStartLikeFlagfileStayInPlace) {
  EXPECT_THAT(Reorder({"prog", "--flagfiles=x", "--a=1"}),
              ElementsAre("prog", "--flagfiles=x", "--a=1"));
}

}  // namespace
}  // namespace vts
