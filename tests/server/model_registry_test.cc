// File: model_registry_test.cc
// How the registry changes under reloads: a new version is served and becomes <name>/latest, a
// removed one is retired (no new sessions, live ones go on) and later dropped, a failure is
// listed and retried only when its files change, a broken replacement or an empty listing takes
// nothing down. The sources load the Floor oracle under bundle names, so no files are involved.
#include "server/model_registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/status_matchers.h"

namespace vts::server {
namespace {

using ::testing::HasSubstr;
using testing::StatusIs;

// A source named like a bundle that loads the oracle, counting its loads.
ModelSource Source(const std::string& name, int* loads = nullptr,
                   const std::string& fingerprint = "f") {
  return {name, "floor", "/models/" + name, fingerprint,
          [loads]() -> absl::StatusOr<models::LoadedModel> {
            if (loads != nullptr) ++*loads;
            return models::LoadModel("oracle", "floor");
          }};
}

ModelSource Broken(const std::string& name, int* loads, const std::string& fingerprint) {
  return {name, "floor", "/models/" + name, fingerprint,
          [loads]() -> absl::StatusOr<models::LoadedModel> {
            ++*loads;
            return absl::DataLossError("weights file is truncated");
          }};
}

std::string Resolve(const ModelRegistry& registry, const std::string& name) {
  absl::StatusOr<std::shared_ptr<const ModelEntry>> entry = registry.FindForNewSession(name);
  return entry.ok() ? (*entry)->name : entry.status().ToString();
}

TEST(ModelRegistryTest, LatestFollowsTheHighestVersionLoaded) {
  ModelRegistry registry;
  EXPECT_EQ(registry.Load({Source("floor/v2"), Source("floor/v9")}, false).loaded, 2);
  EXPECT_EQ(Resolve(registry, "floor/latest"), "floor/v9");
  absl::StatusOr<std::shared_ptr<const ModelEntry>> held = registry.FindForNewSession("floor/latest");
  ASSERT_TRUE(held.ok());

  const auto report =
      registry.Load({Source("floor/v2"), Source("floor/v9"), Source("floor/v10")}, true);
  EXPECT_EQ(report.loaded, 1);  // v2 and v9 are not loaded again
  EXPECT_EQ(report.retired, 0);
  EXPECT_EQ(Resolve(registry, "floor/latest"), "floor/v10");
  EXPECT_EQ((*held)->name, "floor/v9");  // a session keeps the version it started on
  const RegistryListing listing = registry.List();
  EXPECT_EQ(listing.aliases.at("floor/latest"), "floor/v10");
  EXPECT_EQ(listing.served.size(), 3u);
}

TEST(ModelRegistryTest, ARemovedVersionServesLiveSessionsOnlyThenIsDropped) {
  ModelRegistry registry(std::chrono::milliseconds(0));
  registry.Load({Source("floor/v1"), Source("floor/v2")}, false);
  absl::StatusOr<std::shared_ptr<const ModelEntry>> live = registry.FindForNewSession("floor/v1");
  ASSERT_TRUE(live.ok());

  const auto report = registry.Load({Source("floor/v2")}, true);
  EXPECT_EQ(report.retired, 1);
  EXPECT_THAT(registry.FindForNewSession("floor/v1"),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr("'floor/v1' was removed from the model repository")));
  // A stored session on it is still rebuilt, on the same object a session in memory holds.
  absl::StatusOr<std::shared_ptr<const ModelEntry>> rebuilt = registry.FindForSession("floor/v1");
  ASSERT_TRUE(rebuilt.ok()) << rebuilt.status();
  EXPECT_EQ(rebuilt->get(), live->get());
  const RegistryListing listing = registry.List();
  ASSERT_EQ(listing.served.size(), 2u);
  EXPECT_EQ(listing.served[0].entry->name, "floor/v1");
  EXPECT_TRUE(listing.served[0].retired);
  EXPECT_FALSE(listing.served[1].retired);

  // Unused for retire_after (0 here): dropped at the next look; a live in-memory session still
  // holds its model.
  EXPECT_EQ(registry.Load({Source("floor/v2")}, true).dropped, 1);
  EXPECT_THAT(registry.FindForSession("floor/v1"),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr("'floor/v1' was removed from this replica's model repository")));
  EXPECT_THAT(registry.FindForNewSession("floor/v1"),
              StatusIs(absl::StatusCode::kFailedPrecondition));
  EXPECT_EQ((*live)->name, "floor/v1");
  EXPECT_THAT(registry.FindForSession("floor/v7"),
              StatusIs(absl::StatusCode::kUnavailable,
                       HasSubstr("this replica does not host model 'floor/v7'")));
}

TEST(ModelRegistryTest, AVersionPutBackIsLoadedAgain) {
  ModelRegistry registry;
  int loads = 0;
  registry.Load({Source("floor/v1", &loads), Source("floor/v2")}, false);
  registry.Load({Source("floor/v2")}, true);
  EXPECT_EQ(registry.Load({Source("floor/v1", &loads), Source("floor/v2")}, true).loaded, 1);
  EXPECT_EQ(loads, 2);
  EXPECT_EQ(Resolve(registry, "floor/v1"), "floor/v1");
}

TEST(ModelRegistryTest, AFailureIsListedAndRetriedOnlyWhenItsFilesChange) {
  ModelRegistry registry;
  int loads = 0;
  auto report = registry.Load({Source("floor/v1"), Broken("floor/v2", &loads, "half")}, false);
  EXPECT_EQ(report.failed, 1);
  EXPECT_THAT(report.first_error,
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("model 'floor/v2': weights")));
  EXPECT_THAT(registry.FindForNewSession("floor/v2"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("'floor/v2' failed to load (model 'floor/v2': weights")));
  ASSERT_EQ(registry.List().failed.size(), 1u);
  EXPECT_EQ(registry.List().failed[0].name, "floor/v2");

  registry.Load({Source("floor/v1"), Broken("floor/v2", &loads, "half")}, true);
  EXPECT_EQ(loads, 1);  // the same files: not tried again
  report = registry.Load({Source("floor/v1"), Source("floor/v2", &loads, "whole")}, true);
  EXPECT_EQ(report.loaded, 1);
  EXPECT_EQ(loads, 2);
  EXPECT_TRUE(registry.List().failed.empty());
  EXPECT_EQ(Resolve(registry, "floor/latest"), "floor/v2");
}

TEST(ModelRegistryTest, ABrokenReplacementDoesNotTakeItsPredecessorDown) {
  ModelRegistry registry;
  int loads = 0;
  registry.Load({Source("floor/v1")}, false);
  const auto report = registry.Load({Broken("floor/v2", &loads, "x")}, true);
  EXPECT_EQ(report.retired, 0);
  EXPECT_EQ(Resolve(registry, "floor/v1"), "floor/v1");
  EXPECT_EQ(Resolve(registry, "floor/latest"), "floor/v1");
}

TEST(ModelRegistryTest, AListingWithoutBundlesRetiresNothing) {
  ModelRegistry registry;
  registry.Load({Source("floor/v1"), Source("lightdark/v3")}, false);
  ModelSource oracle = Source("floor/oracle");
  oracle.path.clear();
  const auto report = registry.Load({oracle}, true);
  EXPECT_EQ(report.retired, 0);
  EXPECT_EQ(Resolve(registry, "floor/v1"), "floor/v1");
  EXPECT_EQ(Resolve(registry, "lightdark/v3"), "lightdark/v3");
}

TEST(ModelRegistryTest, AnUnknownNameListsWhatIsAvailableAliasesIncluded) {
  ModelRegistry registry;
  ModelSource oracle = Source("floor/oracle");
  oracle.path.clear();
  registry.Load({oracle, Source("floor/v1")}, false);
  EXPECT_THAT(registry.FindForNewSession("floor/v3"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("'floor/v3' is not loaded; available: floor/latest, floor/oracle, "
                                 "floor/v1")));
  EXPECT_THAT(registry.FindForNewSession("lightdark/latest"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("is not loaded")));
}

}  // namespace
}  // namespace vts::server
