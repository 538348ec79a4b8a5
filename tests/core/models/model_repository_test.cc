// File: model_repository_test.cc
// Version numbers, the latest version of a name, the flags of a RepositoryPolicy and what each
// policy selects from a listing, with the listings written out by hand.
#include "core/models/model_repository.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/status_matchers.h"

namespace vts::models {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::StatusIs;

std::vector<BundleInfo> Listing(const std::vector<std::string>& names) {
  std::vector<BundleInfo> found;
  for (const std::string& name : names) found.push_back({name, "/m/" + name, "floor", {}});
  return found;
}

std::vector<std::string> Names(const std::vector<BundleInfo>& infos) {
  std::vector<std::string> names;
  for (const BundleInfo& info : infos) names.push_back(info.name);
  return names;
}

TEST(ModelRepositoryTest, VersionNumbersAreVFollowedByDigits) {
  EXPECT_EQ(VersionNumber("v1"), 1);
  EXPECT_EQ(VersionNumber("v0"), 0);
  EXPECT_EQ(VersionNumber("v10"), 10);
  EXPECT_EQ(VersionNumber("v007"), 7);
  EXPECT_EQ(VersionNumber("v123456789"), 123456789);
  for (const char* other : {"", "v", "1", "V1", "v1a", "v-1", "v+1", "v 1", "oracle", "latest",
                            "v1234567890"}) {
    EXPECT_EQ(VersionNumber(other), std::nullopt) << other;
  }
}

TEST(ModelRepositoryTest, ModelNamesSplitAtTheirOneSlash) {
  EXPECT_EQ(SplitModelName("floor/v3"), std::make_pair(std::string("floor"), std::string("v3")));
  for (const char* bad : {"floor", "floor/", "/v3", "a/b/c", ""}) {
    EXPECT_EQ(SplitModelName(bad), std::nullopt) << bad;
  }
}

TEST(ModelRepositoryTest, LatestIsTheHighestNumberNotTheLastInTextOrder) {
  const std::vector<std::string> names = {"floor/v10", "floor/v9", "floor/v2", "floor/oracle",
                                          "floor/zzz", "lightdark/v3", "floorx/v99"};
  EXPECT_EQ(LatestVersionOf(names, "floor"), "floor/v10");
  EXPECT_EQ(LatestVersionOf(names, "lightdark"), "lightdark/v3");
  EXPECT_EQ(LatestVersionOf({"floor/oracle", "floor/exp"}, "floor"), std::nullopt);
  EXPECT_EQ(LatestVersionOf(names, "nope"), std::nullopt);
}

TEST(ModelRepositoryTest, PolicyFlagsParse) {
  absl::StatusOr<RepositoryPolicy> all = RepositoryPolicy::Parse("all", "", "");
  ASSERT_TRUE(all.ok()) << all.status();
  EXPECT_EQ(all->versions, VersionPolicy::kAll);
  EXPECT_TRUE(all->allow.empty());
  absl::StatusOr<RepositoryPolicy> latest = RepositoryPolicy::Parse("latest", "", "floor, lightdark");
  ASSERT_TRUE(latest.ok()) << latest.status();
  EXPECT_EQ(latest->versions, VersionPolicy::kLatest);
  EXPECT_THAT(latest->allow, ElementsAre("floor", "lightdark"));
  absl::StatusOr<RepositoryPolicy> specific =
      RepositoryPolicy::Parse("specific", "floor/v1,lightdark/v3", "");
  ASSERT_TRUE(specific.ok()) << specific.status();
  EXPECT_EQ(specific->versions, VersionPolicy::kSpecific);
  EXPECT_THAT(specific->specific, ElementsAre("floor/v1", "lightdark/v3"));
}

TEST(ModelRepositoryTest, BadPolicyFlagsAreRefusedNamingTheFlag) {
  const auto refused = [](absl::string_view p, absl::string_view v, absl::string_view a,
                          const std::string& fragment) {
    EXPECT_THAT(RepositoryPolicy::Parse(p, v, a),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(fragment)))
        << p << " | " << v << " | " << a;
  };
  refused("newest", "", "", "--model_policy: 'newest' is not all, latest or specific");
  refused("", "", "", "--model_policy: '' is not");
  refused("specific", "", "", "needs --model_versions");
  refused("latest", "floor/v1", "", "--model_versions applies to --model_policy specific only");
  refused("specific", "floor", "", "--model_versions: 'floor' is not <name>/<version>");
  refused("specific", "floor/latest", "", "latest is an alias");
  refused("specific", "floor/v1/x", "", "is not <name>/<version>");
  refused("specific", "floor/v1", "lightdark", "--model_allow leaves out floor");
  refused("all", "", "floor/v1", "--model_allow: 'floor/v1' is not a model name");
}

TEST(ModelRepositoryTest, AllServesEveryVersion) {
  const Selection s = SelectBundles(Listing({"floor/v1", "floor/v2", "lightdark/v3"}), {});
  EXPECT_THAT(Names(s.serve), ElementsAre("floor/v1", "floor/v2", "lightdark/v3"));
  EXPECT_TRUE(s.errors.empty());
}

TEST(ModelRepositoryTest, LatestServesTheHighestNumberedVersionOfEachName) {
  RepositoryPolicy policy;
  policy.versions = VersionPolicy::kLatest;
  const Selection s = SelectBundles(
      Listing({"floor/exp", "floor/v10", "floor/v9", "lightdark/v3", "other/exp"}), policy);
  EXPECT_THAT(Names(s.serve), ElementsAre("floor/v10", "lightdark/v3"));
  EXPECT_TRUE(s.errors.empty());
}

TEST(ModelRepositoryTest, SpecificServesTheListAndReportsWhatIsMissing) {
  absl::StatusOr<RepositoryPolicy> policy =
      RepositoryPolicy::Parse("specific", "floor/v1,floor/v7", "");
  ASSERT_TRUE(policy.ok());
  const Selection s = SelectBundles(Listing({"floor/v1", "floor/v2", "lightdark/v3"}), *policy);
  EXPECT_THAT(Names(s.serve), ElementsAre("floor/v1"));
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_EQ(s.errors[0].first, "floor/v7");
  EXPECT_THAT(s.errors[0].second,
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("names floor/v7 but the repository")));
}

TEST(ModelRepositoryTest, TheAllowListFiltersEveryPolicy) {
  absl::StatusOr<RepositoryPolicy> policy = RepositoryPolicy::Parse("all", "", "lightdark");
  ASSERT_TRUE(policy.ok());
  const Selection s = SelectBundles(Listing({"floor/v1", "floor/v2", "lightdark/v3"}), *policy);
  EXPECT_THAT(Names(s.serve), ElementsAre("lightdark/v3"));
  EXPECT_TRUE(s.errors.empty());
}

TEST(ModelRepositoryTest, AFolderNamedLatestIsAnErrorNotAVersion) {
  const Selection s = SelectBundles(Listing({"floor/latest", "floor/v1"}), {});
  EXPECT_THAT(Names(s.serve), ElementsAre("floor/v1"));
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_EQ(s.errors[0].first, "floor/latest");
  EXPECT_THAT(s.errors[0].second,
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("/m/floor/latest")));
}

}  // namespace
}  // namespace vts::models
