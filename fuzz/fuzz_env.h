// File: fuzz_env.h
// What the fuzz targets share: the models the service hosts (the Floor oracle and the bundles in
// models/), loaded and warmed once per process as vts-server does it, before the first input
// (InitializeTarget, every target's LLVMFuzzerInitialize); the input layout of a control byte and
// the bytes it governs (WithControlByte); the agent factory that builds a session as Reset does
// (settings overlaid on the domain's tuned defaults, without time budgets or extra search threads)
// and rebuilds a stored one; and Fail(), which
// turns a broken invariant into a crash so that libFuzzer keeps the input like any other finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <chrono>
#include <cstdlib>
#include <initializer_list>
#include <string>

#include <google/protobuf/stubs/logging.h>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "server/model_registry.h"
#include "server/session_ops.h"
#include "server/session_snapshot.h"
#include "wire/proto_convert.h"

namespace vts::fuzz {

[[noreturn]] inline void Fail(const std::string& what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what.c_str());
  std::abort();
}

// Every model vts-server would serve from the repository's models/ (VTS_SOURCE_DIR is the source
// tree, set by fuzz/CMakeLists.txt).
inline server::ModelRegistry& Registry() {
  static server::ModelRegistry* registry = [] {
    // Parse errors are the fuzzer's daily bread; protobuf need not log each one.
    google::protobuf::SetLogHandler(nullptr);
    auto* r = new server::ModelRegistry();
    const server::ModelRegistry::LoadReport report =
        r->Load(server::ListModelSources(VTS_SOURCE_DIR "/models"), /*retire_missing=*/false);
    if (!report.first_error.ok()) Fail(report.first_error.ToString());
    return r;
  }();
  return *registry;
}

// Every model the registry serves.
inline std::vector<std::shared_ptr<const server::ModelEntry>> HostedModels() {
  std::vector<std::shared_ptr<const server::ModelEntry>> hosted;
  for (const server::RegistryListing::Served& served : Registry().List().served) {
    hosted.push_back(served.entry);
  }
  return hosted;
}

// The models load before the first input, outside libFuzzer's per-input timeout. Returns
// libFuzzer's 0.
inline int InitializeTarget() {
  Registry();
  return 0;
}

// The input of the image, request and snapshot targets: one control byte, then the bytes it
// governs. Calls check(control, bytes) unless the input is empty; returns libFuzzer's 0.
template <typename Check>
int WithControlByte(const uint8_t* data, size_t size, Check check) {
  if (size < 1) return 0;
  check(data[0], std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  return 0;
}

// A run with a fixed -seed and -runs must walk the same inputs on any machine, so nothing a
// target runs may depend on the clock or on thread timing: plans stop at their query cap alone
// (no time budget; the targets pass no deadline either) and search on one thread (a second
// thread's coverage counters race with the first's). Applied to every session's options and to
// every per-decision override.
inline void WithoutClockOrThreads(planner::PlannerOptions& planner) {
  planner.time_budget = std::chrono::microseconds(0);
  planner.threads = 1;
}

// As PlanningService::MakeAgent, with WithoutClockOrThreads: a session on `entry` (Reset passes
// the one it resolved, "<name>/latest" to a version) ...
inline absl::StatusOr<std::unique_ptr<agent::Agent>> MakeAgent(
    const server::ModelEntry& entry, const v1::PlannerSettings& settings,
    const v1::FilterSettings& filter, const domain::TaskOverrides& task, uint64_t seed) {
  absl::StatusOr<agent::AgentOptions> options =
      wire::ApplySettings(settings, filter, entry.defaults);
  if (!options.ok()) return options.status();
  WithoutClockOrThreads(options->planner);
  return server::MakeSessionAgent(entry, task, *options, seed);
}

// ... or on the model a stored session names (UNAVAILABLE for one this process does not host).
inline absl::StatusOr<std::unique_ptr<agent::Agent>> MakeAgent(
    const std::string& model, const v1::PlannerSettings& settings,
    const v1::FilterSettings& filter, const domain::TaskOverrides& task, uint64_t seed) {
  absl::StatusOr<std::shared_ptr<const server::ModelEntry>> entry = Registry().FindForSession(model);
  if (!entry.ok()) return absl::UnavailableError("this process does not host the model");
  return MakeAgent(**entry, settings, filter, task, seed);
}

inline server::SessionAgentFactory AgentFactory() {
  return [](const std::string& model, const v1::PlannerSettings& settings,
            const v1::FilterSettings& filter, const domain::TaskOverrides& task) {
    return MakeAgent(model, settings, filter, task, 0);
  };
}

// A failed call must say what was wrong with a code from `allowed` and a short message (client
// text is quoted as a prefix only, wire/client_text.h).
inline void CheckCleanError(const absl::Status& status,
                            std::initializer_list<absl::StatusCode> allowed, const char* where) {
  if (status.ok()) return;
  bool known = false;
  for (absl::StatusCode code : allowed) known |= status.code() == code;
  if (!known) Fail(absl::StrCat(where, ": unexpected status ", status.ToString()));
  if (status.message().empty()) Fail(absl::StrCat(where, ": error without a message"));
  if (status.message().size() > 600) {
    Fail(absl::StrCat(where, ": error message of ", status.message().size(), " bytes"));
  }
}

// The belief a session keeps must stay a finite, normalized particle set.
inline void CheckBelief(const agent::Agent& agent, const char* where) {
  const ParticleSet& p = agent.belief().particles;
  if (p.size() != agent.options().filter.num_particles || p.dim() != agent.domain().spec().state_dim) {
    Fail(absl::StrCat(where, ": belief of ", p.size(), "x", p.dim()));
  }
  if (!p.states.allFinite() || !p.weights.allFinite() || (p.weights.array() < 0).any()) {
    Fail(absl::StrCat(where, ": non-finite or negative belief"));
  }
  const double sum = p.weights.cast<double>().sum();
  if (std::abs(sum - 1.0) > 1e-3) Fail(absl::StrCat(where, ": weights sum to ", sum));
}

}  // namespace vts::fuzz
