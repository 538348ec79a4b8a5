// File: store_test_env.h
// What session-store tests share: the Floor Positioning oracle loaded once, an agent factory that
// builds sessions as the service does (settings overlaid on the model's tuned defaults), and a
// few steps of a real episode.
#pragma once

#include <gtest/gtest.h>

#include "server/model_registry.h"
#include "server/session_ops.h"
#include "server/session_snapshot.h"
#include "tests/server/rpc_helpers.h"
#include "wire/proto_convert.h"

namespace vts::server::testing {

// Every entry of `models_dir` (plus the oracles), loaded once per process.
inline ModelRegistry& TestRegistry(const std::string& models_dir = "") {
  static std::map<std::string, std::unique_ptr<ModelRegistry>> registries;
  std::unique_ptr<ModelRegistry>& registry = registries[models_dir];
  if (registry == nullptr) {
    registry = std::make_unique<ModelRegistry>();
    const ModelRegistry::LoadReport report = registry->Load(ListModelSources(models_dir), false);
    EXPECT_TRUE(report.first_error.ok()) << report.first_error;
  }
  return *registry;
}

inline SessionAgentFactory TestAgentFactory(const std::string& models_dir = "") {
  return [models_dir](const std::string& model, const v1::PlannerSettings& settings,
                      const v1::FilterSettings& filter, const domain::TaskOverrides& task)
             -> absl::StatusOr<std::unique_ptr<agent::Agent>> {
    absl::StatusOr<std::shared_ptr<const ModelEntry>> entry =
        TestRegistry(models_dir).FindForSession(model);
    if (!entry.ok()) return absl::UnavailableError("no such model in the test registry");
    absl::StatusOr<agent::AgentOptions> options =
        wire::ApplySettings(settings, filter, (*entry)->defaults);
    if (!options.ok()) return options.status();
    return MakeSessionAgent(**entry, task, *options, 0);
  };
}

// A session on `model` reset with `seed`, as Reset makes it.
inline Session NewTestSession(const std::string& model, uint64_t seed,
                              const std::string& models_dir = "") {
  Session session;
  session.model = model;
  absl::StatusOr<std::unique_ptr<agent::Agent>> agent =
      TestAgentFactory(models_dir)(model, {}, {}, {});
  EXPECT_TRUE(agent.ok()) << agent.status();
  if (agent.ok()) {
    session.agent = std::move(*agent);
    session.agent->Reset(seed);
  }
  return session;
}

}  // namespace vts::server::testing
