// vts-client: runs N evaluation episodes with the environment simulated here and every decision
// made by a vts-server session (exactly as a robot would use the service). Same episode loop, table
// and JSON as vts-eval, so per-episode outcomes match an in-process run with the same --seed; adds
// the round-trip time and the service overhead (round-trip p50 minus server planning time p50).
//
//   vts-client --server 127.0.0.1:50051 --model floor/oracle --episodes 20 --concurrency 2 --json
//   r.json
#include <grpcpp/grpcpp.h>

#include <atomic>
#include <iostream>
#include <mutex>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/channel_credentials.h"
#include "client/channel.h"
#include "client/remote_controller.h"
#include "client/world_fetch.h"
#include "core/domain/domain_factory.h"
#include "core/eval/render.h"
#include "core/eval/report.h"
#include "core/planner/planner_options.h"
#include "core/util/command_line.h"
#include "core/util/flag_ranges.h"
#include "core/util/percentile.h"
#include "core/util/status_macros.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051",
          "vts-server address: host:port, a list IP:PORT,IP:PORT (calls balanced round robin), or "
          "a gRPC target such as dns:///name:port");
ABSL_FLAG(int, max_retries, 8,
          "retries of a call that failed UNAVAILABLE or ABORTED (exponential backoff; safe: "
          "decisions carry expected_step)");
ABSL_FLAG(std::string, domain, "floor",
          "built-in domain simulated on the client: floor, lightdark or lightdark-occlusion (a "
          "world model's world comes from the server, or from --world)");
ABSL_FLAG(std::string, model, "oracle",
          "model name on the server ('oracle' means <domain>/oracle; a world model such as "
          "two_rooms/v1 is simulated in the world the server sends, GetWorld)");
ABSL_FLAG(std::string, world, "",
          "simulate this vts.world/v1 file instead of fetching the model's world");
ABSL_FLAG(int, episodes, 10, "number of episodes");
ABSL_FLAG(int, concurrency, 1, "episodes run in parallel, one session each");
ABSL_FLAG(uint64_t, seed, 1, "evaluation seed; episode seeds derive from it as in vts-eval");
ABSL_FLAG(int, queries, 100, "PFT-DPW simulations per decision");
ABSL_FLAG(double, time_budget_ms, 0, "per-decision time budget in ms (0: queries only)");
ABSL_FLAG(double, deadline_ms, 0, "gRPC deadline per decision in ms (0: none)");
ABSL_FLAG(std::string, json, "", "write the JSON report here");
ABSL_FLAG(std::string, render, "",
          "write PNG pictures of the first --render_episodes episodes here");
ABSL_FLAG(int, render_episodes, 1, "episodes to render with --render");

namespace {

// The range of every numeric flag (core/util/flag_ranges.h), checked before anything is sent.
const std::vector<vts::FlagRange>& FlagRanges() {
  static const auto* ranges = new std::vector<vts::FlagRange>{
      {FLAGS_max_retries, 0, 100},
      {FLAGS_episodes, 1, 1'000'000},
      {FLAGS_concurrency, 1, 1024},
      {FLAGS_queries, 1, vts::planner::PlannerOptions::kMaxQueries},
      {FLAGS_time_budget_ms, 0.0, 600000.0, "ms; 0: queries only"},
      {FLAGS_deadline_ms, 0.0, 600000.0, "ms; 0: none"},
      {FLAGS_render_episodes, 1, 1000},
  };
  return *ranges;
}

absl::Status Run() {
  using namespace vts;
  VTS_RETURN_IF_ERROR(CheckFlagRanges(FlagRanges()));
  std::string domain_name = absl::GetFlag(FLAGS_domain);
  client::RemoteOptions remote;
  remote.model = absl::GetFlag(FLAGS_model);
  if (remote.model == "oracle") remote.model = domain_name + "/oracle";
  remote.settings.set_queries(absl::GetFlag(FLAGS_queries));
  remote.settings.set_time_budget_ms(absl::GetFlag(FLAGS_time_budget_ms));
  remote.deadline =
      std::chrono::milliseconds(static_cast<int64_t>(absl::GetFlag(FLAGS_deadline_ms)));

  const int episodes = absl::GetFlag(FLAGS_episodes);
  if (episodes < 1) return absl::InvalidArgumentError("--episodes must be at least 1");
  const uint64_t seed = absl::GetFlag(FLAGS_seed);
  const int jobs = std::max(1, std::min(absl::GetFlag(FLAGS_concurrency), episodes));
  const std::string render_dir = absl::GetFlag(FLAGS_render);
  const int render_episodes = render_dir.empty() ? 0 : absl::GetFlag(FLAGS_render_episodes);
  absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      client::ChannelCredentialsFromFlags();
  if (!credentials.ok()) return credentials.status();
  absl::StatusOr<std::string> token = client::BearerTokenFromFlags();
  if (!token.ok()) return token.status();
  remote.retry.max_retries = absl::GetFlag(FLAGS_max_retries);
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel =
      client::MakeChannel(absl::GetFlag(FLAGS_server), *credentials, 0, *token);
  if (!channel.ok()) return channel.status();
  std::shared_ptr<v1::PlannerService::StubInterface> stub = v1::PlannerService::NewStub(*channel);
  // The world simulated here: a given file, the world a world model plans in, or a built-in.
  std::shared_ptr<const domain::WorldSpec> world;
  if (const std::string file = absl::GetFlag(FLAGS_world); !file.empty()) {
    VTS_ASSIGN_OR_RETURN(domain::WorldSpec spec, domain::LoadWorldFile(file));
    world = std::make_shared<const domain::WorldSpec>(std::move(spec));
  } else if (!client::IsBuiltInModel(remote.model)) {
    VTS_ASSIGN_OR_RETURN(world, client::FetchWorld(*stub, remote.model));
  }
  if (world != nullptr) domain_name = world->name;
  VTS_ASSIGN_OR_RETURN(std::shared_ptr<const domain::Domain> domain,
                       domain::MakeDomain(domain_name, {}, world));

  std::vector<eval::EpisodeResult> results(episodes);
  std::vector<double> round_trips;
  int retries = 0;
  std::atomic<int> next{0};
  std::mutex mutex;
  absl::Status first_error;
  auto worker = [&] {
    client::RemoteController controller(stub, remote);
    for (int e = next++; e < episodes; e = next++) {
      eval::EpisodeTrace trace;
      const bool render = e < render_episodes;
      auto result = eval::RunEpisode(*domain, controller, seed, e, render ? &trace : nullptr);
      absl::Status status = result.status();
      if (result.ok()) {
        results[e] = std::move(*result);
        if (render) status = eval::RenderEpisode(*domain, trace, e, render_dir);
      }
      std::lock_guard<std::mutex> lock(mutex);
      first_error.Update(status);
      if (!status.ok()) break;
    }
    std::lock_guard<std::mutex> lock(mutex);
    round_trips.insert(round_trips.end(), controller.round_trip_ms().begin(),
                       controller.round_trip_ms().end());
    retries += controller.retries();
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (!first_error.ok()) return first_error;

  const eval::Summary summary = eval::Summarize(results);
  const double rtt_p50 = Percentile(round_trips, 50);
  const double overhead = rtt_p50 - summary.plan_ms_p50;
  std::cout << eval::FormatTable(absl::StrCat(domain_name, " vts/", remote.model, " (remote)"),
                                 summary);
  std::cout << absl::StrFormat(
      "round trip ms: p50 %.3f  p90 %.3f  p99 %.3f   server plan ms p50 %.3f   service overhead "
      "p50 %.3f ms   retries %d\n",
      rtt_p50, Percentile(round_trips, 90), Percentile(round_trips, 99),
      summary.plan_ms_p50, overhead, retries);
  const std::string json_path = absl::GetFlag(FLAGS_json);
  if (!json_path.empty()) {
    nlohmann::json config = {{"domain", domain_name},
                             {"model", remote.model},
                             {"planner", "vts"},
                             {"seed", seed},
                             {"queries", absl::GetFlag(FLAGS_queries)},
                             {"time_budget_ms", absl::GetFlag(FLAGS_time_budget_ms)},
                             {"server", absl::GetFlag(FLAGS_server)},
                             {"jobs", jobs},
                             {"runner", "vts-client"}};
    nlohmann::json report = eval::ToJson(summary, results, config);
    report["service"] = {{"round_trip_ms_p50", rtt_p50},
                         {"round_trip_ms_p90", Percentile(round_trips, 90)},
                         {"round_trip_ms_p99", Percentile(round_trips, 99)},
                         {"server_plan_ms_p50", summary.plan_ms_p50},
                         {"overhead_ms_p50", overhead},
                         {"decisions", round_trips.size()},
                         {"retries", retries}};
    return eval::WriteJson(json_path, report);
  }
  return absl::OkStatus();
}

}  // namespace

int main(int argc, char** argv) {
  return vts::RunMain("vts-client", argc, argv,
                      "Evaluates a remote VTS planning service over N episodes.", Run);
}
