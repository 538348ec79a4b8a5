// File: model_registry_test.cc
// How the registry changes under reloads: a new version is served and becomes <name>/latest, a
// removed one is retired (no new sessions, live ones go on) and later dropped, a failure is
// listed and retried only when its files change, a broken replacement or an empty listing takes
// nothing down. The sources load the Floor oracle under bundle names, so no files are involved,
// except in ModelRepositoryOnDiskTest: bundles with manifest fields of the wrong kind, in a
// repository read from disk by a real server at start-up and at a hot reload, are listed with
// their errors while the others go on serving.
#include "server/model_registry.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/server/rpc_helpers.h"
#include "tests/server/test_server.h"
#include "tests/testing/status_matchers.h"

namespace vts::server {
namespace {

using ::testing::HasSubstr;
using ::vts::testing::StatusIs;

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

// The last line of defence: a load that throws nlohmann's exception (a manifest check someone
// forgot) fails like any other, listed with its error, instead of ending the process.
TEST(ModelRegistryTest, ALoadThatThrowsAJsonErrorIsAFailureNotACrash) {
  ModelRegistry registry;
  ModelSource throwing = Source("floor/v2");
  throwing.load = []() -> absl::StatusOr<models::LoadedModel> {
    const nlohmann::json domain = 1;
    (void)domain.get<std::string>();  // type_error, as "domain": 1 once did
    return models::LoadModel("oracle", "floor");
  };
  const auto report = registry.Load({Source("floor/v1"), throwing}, false);
  EXPECT_EQ(report.loaded, 1);
  EXPECT_EQ(report.failed, 1);
  ASSERT_EQ(registry.List().failed.size(), 1u);
  EXPECT_THAT(registry.List().failed[0].error,
              StatusIs(absl::StatusCode::kInternal,
                       HasSubstr("reading the bundle threw (a manifest check is missing)")));
  EXPECT_EQ(Resolve(registry, "floor/latest"), "floor/v1");
}

namespace fs = std::filesystem;
using Json = nlohmann::json;

// A copy of the shipped floor/v1 at `root`/floor/`version`, its manifest edited.
void AddBundle(const fs::path& root, const std::string& version,
               const std::function<void(Json&)>& edit = [](Json&) {}) {
  const fs::path dir = root / "floor" / version;
  fs::create_directories(dir.parent_path());
  fs::copy(fs::path(VTS_SOURCE_DIR) / "models" / "floor" / "v1", dir);
  Json m = Json::parse(std::ifstream(dir / "manifest.json"));
  edit(m);
  std::ofstream(dir / "manifest.json", std::ios::trunc) << m.dump(2);
}

std::map<std::string, v1::ModelInfo> Listed(v1::PlannerService::Stub& stub) {
  grpc::ClientContext ctx;
  v1::ListModelsResponse resp;
  const grpc::Status st = stub.ListModels(&ctx, {}, &resp);
  EXPECT_TRUE(st.ok()) << st.error_message();
  std::map<std::string, v1::ModelInfo> by_name;
  for (const v1::ModelInfo& m : resp.models()) by_name[m.name()] = m;
  return by_name;
}

// One decision on a new session of `model`; the model the session got.
std::string Decide(v1::PlannerService::Stub& stub, const std::string& model) {
  const v1::ResetResponse session = testing::NewSession(stub, model);
  EXPECT_TRUE(testing::Observe(stub, session.session_id(), std::nullopt,
                               testing::Vector(testing::kObservation))
                  .ok());
  v1::PlanResponse plan;
  const grpc::Status st = testing::Plan(stub, session.session_id(), &plan);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return session.model();
}

// A bundle with a bad manifest at start-up, more at a hot reload: each is listed with its error
// naming the field and the rule, none takes sessions or becomes floor/latest, and floor/v1 goes
// on serving; fixed in place, a version is loaded at the next look (its files changed).
TEST(ModelRepositoryOnDiskTest, BundlesWithBadTypesAreListedWithTheirErrorsOthersServe) {
  const fs::path root = fs::path(::testing::TempDir()) / "model_registry_bad_types";
  fs::remove_all(root);
  AddBundle(root, "v1");
  AddBundle(root, "v2", [](Json& m) { m["domain"] = 1; });
  testing::InProcessServer server(testing::InProcessServer::DefaultOptions(),
                                  /*load_models=*/false);
  server.LoadModels(root.string());
  auto listed = Listed(server.stub());
  ASSERT_EQ(listed.count("floor/v2"), 1u);
  EXPECT_THAT(listed["floor/v2"].error(), HasSubstr("domain is 1; must be a string"));
  EXPECT_EQ(listed["floor/v2"].domain(), "");
  EXPECT_TRUE(listed["floor/v1"].error().empty()) << listed["floor/v1"].error();
  EXPECT_EQ(listed["floor/latest"].alias_of(), "floor/v1");
  EXPECT_EQ(Decide(server.stub(), "floor/v1"), "floor/v1");

  const std::map<std::string, std::pair<std::function<void(Json&)>, std::string>> reloaded = {
      {"v3", {[](Json& m) { m["architecture"]["latent_dim"] = "64"; },
              "architecture.latent_dim is \"64\"; must be an integer in [1, 65536]"}},
      {"v4", {[](Json& m) { m["agent_defaults"] = {{"planner", {{"max_queries", "many"}}}}; },
              "agent_defaults.planner.max_queries is \"many\"; must be an integer in"}},
      {"v5", {[](Json& m) { m["weights"]["tensors"]["g_log_sigma"] = "4"; },
              "weights.tensors.g_log_sigma is \"4\"; must be an array of 0 to 8 integers"}},
      {"v6", {[](Json& m) { m["normalization"]["obs_mean"] = {0, 0, "x", 0}; },
              "normalization.obs_mean[2] is \"x\"; must be a finite number"}},
      {"v7", {[](Json& m) { m["architecture"]["type"] = Json::array(); },
              "architecture.type is an array of 0; must be a string"}},
  };
  for (const auto& [version, bad] : reloaded) AddBundle(root, version, bad.first);
  server.service().ReloadModels(ListModelSources(root.string()));
  listed = Listed(server.stub());
  for (const auto& [version, bad] : reloaded) {
    const std::string name = "floor/" + version;
    ASSERT_EQ(listed.count(name), 1u) << name;
    EXPECT_THAT(listed[name].error(), HasSubstr(bad.second)) << name;
    grpc::ClientContext ctx;
    v1::ResetRequest req;
    req.set_model(name);
    v1::ResetResponse resp;
    const grpc::Status st = server.stub().Reset(&ctx, req, &resp);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << name;
    EXPECT_THAT(st.error_message(), HasSubstr(bad.second)) << name;
  }
  EXPECT_THAT(listed["floor/v2"].error(), HasSubstr("domain is 1"));
  EXPECT_EQ(listed["floor/latest"].alias_of(), "floor/v1");
  EXPECT_EQ(Decide(server.stub(), "floor/latest"), "floor/v1");

  fs::remove_all(root / "floor" / "v2");
  AddBundle(root, "v2");
  server.service().ReloadModels(ListModelSources(root.string()));
  listed = Listed(server.stub());
  EXPECT_TRUE(listed["floor/v2"].error().empty()) << listed["floor/v2"].error();
  EXPECT_EQ(listed["floor/latest"].alias_of(), "floor/v2");
  EXPECT_EQ(Decide(server.stub(), "floor/v2"), "floor/v2");
  fs::remove_all(root);
}

}  // namespace
}  // namespace vts::server
