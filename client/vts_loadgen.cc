// vts-loadgen: a load generator for vts-server after Triton's perf_analyzer. --concurrency
// sessions, each a thread that simulates episodes of the model's own domain locally (Floor
// Positioning's wall distances, Light-Dark's camera frames: the domain comes from ListModels, or
// --domain) and calls ObserveAndPlan once per step (Reset at episode ends). Closed loop (each
// session sends when its last call was answered) or, with --request_rate, open loop (a fixed
// schedule of sends at that total rate, latency counted from the scheduled time). A warm-up
// window, then a measurement window: throughput and p50/p90/p99 per RPC, and status codes
// (RESOURCE_EXHAUSTED shows the session cap or a full queue). Exits 1 when more than
// --max_error_rate of the measured calls failed, when no call was measured, or when the report
// (JSON, and the latency histogram PNG beside it) cannot be written.
//
//   vts-loadgen --server 127.0.0.1:50051 --model lightdark/v3 --concurrency 4 --warmup_s 1
//   --measure_s 5 --json load.json      # also writes load.png
#include <grpcpp/grpcpp.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/channel.h"
#include "client/channel_credentials.h"
#include "client/latency_histogram.h"
#include "client/load_pacer.h"
#include "client/retry.h"
#include "client/session_calls.h"
#include "core/domain/domain_factory.h"
#include "core/eval/environment.h"
#include "core/eval/report.h"
#include "core/planner/planner_options.h"
#include "core/util/command_line.h"
#include "core/util/flag_ranges.h"
#include "core/util/percentile.h"
#include "vts/v1/planner.grpc.pb.h"
#include "wire/proto_convert.h"
#include "wire/status_convert.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051",
          "vts-server address: host:port, a list IP:PORT,IP:PORT (round robin) or a gRPC target");
ABSL_FLAG(std::string, model, "floor/oracle", "model name on the server");
ABSL_FLAG(std::string, domain, "",
          "domain simulated here (floor, lightdark); empty: the model's domain from ListModels");
ABSL_FLAG(int, concurrency, 1, "concurrent sessions (one thread each)");
ABSL_FLAG(double, request_rate, 0,
          "open loop: total requests per second on a fixed schedule (0: closed loop)");
ABSL_FLAG(double, warmup_s, 1, "warm-up window, not measured");
ABSL_FLAG(double, measure_s, 5, "measurement window");
ABSL_FLAG(int64_t, max_requests, 1000000, "stop after this many requests in total");
ABSL_FLAG(int, queries, 100, "PFT-DPW simulations per decision");
ABSL_FLAG(double, deadline_ms, 10000, "gRPC deadline per request");
ABSL_FLAG(uint64_t, seed, 1, "seed of the simulated episodes");
ABSL_FLAG(double, max_error_rate, 0.01,
          "exit 1 when more than this fraction of the measured calls failed");
ABSL_FLAG(std::string, json, "",
          "write the JSON report here, and the latency histogram beside it (.png)");

namespace {

using Clock = std::chrono::steady_clock;
using vts::client::LoadPacer;

struct Sample {
  const char* rpc;
  grpc::StatusCode code;
  Clock::time_point end;
  double ms;
};

class Recorder {
 public:
  void Add(const Sample& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    samples_.push_back(s);
  }
  std::vector<Sample> Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::move(samples_);
  }

 private:
  std::mutex mutex_;
  std::vector<Sample> samples_;
};

std::chrono::system_clock::time_point Deadline() {
  return std::chrono::system_clock::now() +
         std::chrono::microseconds(static_cast<int64_t>(absl::GetFlag(FLAGS_deadline_ms) * 1000));
}

// The domain the server simulates for --model, so the observations sent are the ones it expects.
absl::StatusOr<std::string> ModelDomain(vts::v1::PlannerService::Stub& stub,
                                        const std::string& model) {
  grpc::ClientContext ctx;
  ctx.set_deadline(Deadline());
  vts::v1::ListModelsResponse resp;
  const grpc::Status st = stub.ListModels(&ctx, vts::v1::ListModelsRequest(), &resp);
  if (!st.ok()) {
    return absl::UnavailableError(
        absl::StrCat("ListModels on ", absl::GetFlag(FLAGS_server), ": ", st.error_message()));
  }
  std::vector<std::string> names;
  for (const vts::v1::ModelInfo& info : resp.models()) {
    if (info.name() == model) return info.domain();
    names.push_back(info.name());
  }
  return absl::NotFoundError(absl::StrCat("model '", model, "' is not served (ListModels: ",
                                          absl::StrJoin(names, ", "),
                                          "); --domain skips this check"));
}

// Codes after which the same step can be sent again: the server refused it before applying it.
bool RetrySameStep(grpc::StatusCode code) {
  // Safe for every code a retry can fix: the call carries expected_step.
  return vts::client::IsRetryable(code) || code == grpc::StatusCode::RESOURCE_EXHAUSTED ||
         code == grpc::StatusCode::DEADLINE_EXCEEDED;
}

void RunSession(int index, const vts::domain::Domain& domain, vts::v1::PlannerService::Stub& stub,
                LoadPacer& pacer, Recorder& recorder) {
  using namespace vts;
  eval::Environment env(domain);
  // One call: waits for its send time, records the latency from it (open loop: from the slot).
  auto timed = [&](const char* rpc, auto&& call) -> std::optional<grpc::Status> {
    const std::optional<Clock::time_point> due = pacer.Next();
    if (!due.has_value()) return std::nullopt;
    const auto start = Clock::now();
    pacer.CountDelay(start - *due, std::chrono::milliseconds(10));
    const grpc::Status status = call();
    const auto end = Clock::now();
    recorder.Add({rpc, status.error_code(), end,
                  std::chrono::duration<double, std::milli>(end - *due).count()});
    return status;
  };
  std::string session;
  uint64_t episode = 0;
  while (true) {
    v1::ResetRequest reset;
    reset.set_model(absl::GetFlag(FLAGS_model));
    reset.set_seed(absl::GetFlag(FLAGS_seed) * 1000003 + index * 7919 + episode);
    reset.mutable_settings()->set_queries(absl::GetFlag(FLAGS_queries));
    reset.set_session_id(session);
    v1::ResetResponse reset_resp;
    std::optional<grpc::Status> st = timed("Reset", [&] {
      grpc::ClientContext ctx;
      ctx.set_deadline(Deadline());
      return stub.Reset(&ctx, reset, &reset_resp);
    });
    if (!st.has_value()) break;
    if (!st->ok()) {
      if (st->error_code() == grpc::StatusCode::NOT_FOUND) session.clear();  // it expired
      if (!pacer.open_loop()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    session = reset_resp.session_id();
    Observation observation = env.Reset(reset.seed() ^ 0x5eed);
    std::optional<int> executed;
    int session_step = 0;
    ++episode;
    while (true) {
      const v1::ObserveAndPlanRequest req =
          client::DecisionRequest(session, executed, session_step, observation);
      v1::ObserveAndPlanResponse resp;
      st = timed("ObserveAndPlan", [&] {
        grpc::ClientContext ctx;
        ctx.set_deadline(Deadline());
        return stub.ObserveAndPlan(&ctx, req, &resp);
      });
      if (!st.has_value()) break;
      if (!st->ok()) {
        if (!RetrySameStep(st->error_code())) break;  // a new episode
        if (!pacer.open_loop()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      session_step = resp.observe().step();
      eval::EnvironmentStep step = env.Step(resp.plan().action());
      if (step.done) break;
      executed = resp.plan().action();
      observation = std::move(step.observation);
    }
    if (!st.has_value()) break;
  }
  if (!session.empty()) client::CloseSession(stub, session, Deadline());
}

std::string HistogramPath(const std::string& json_path) {
  const size_t slash = json_path.rfind('/');
  const size_t dot = json_path.rfind('.');
  const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has_extension ? json_path.substr(0, dot) : json_path) + ".png";
}

// The range of every numeric flag (core/util/flag_ranges.h), checked before anything is sent.
const std::vector<vts::FlagRange>& FlagRanges() {
  static const auto* ranges = new std::vector<vts::FlagRange>{
      {FLAGS_concurrency, 1, 1024},
      {FLAGS_request_rate, 0.0, 100000.0, "per s; 0: closed loop"},
      {FLAGS_warmup_s, 0.0, 86400.0, "s"},
      {FLAGS_measure_s, 0.001, 86400.0, "s"},
      {FLAGS_max_requests, 1, 1'000'000'000},
      {FLAGS_queries, 1, vts::planner::PlannerOptions::kMaxQueries},
      {FLAGS_deadline_ms, 1.0, 600000.0, "ms"},
      {FLAGS_max_error_rate, 0.0, 1.0},
  };
  return *ranges;
}

absl::Status Run() {
  if (absl::Status st = vts::CheckFlagRanges(FlagRanges()); !st.ok()) return st;
  const int concurrency = absl::GetFlag(FLAGS_concurrency);
  const double rate = absl::GetFlag(FLAGS_request_rate);
  const auto seconds = [](double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials =
      vts::client::ChannelCredentialsFromFlags();
  if (!credentials.ok()) return credentials.status();
  absl::StatusOr<std::string> token = vts::client::BearerTokenFromFlags();
  if (!token.ok()) return token.status();
  // One channel per 16 sessions: one HTTP/2 connection would serialize on a single TCP stream.
  std::vector<std::unique_ptr<vts::v1::PlannerService::Stub>> stubs;
  for (int i = 0; i < (concurrency + 15) / 16; ++i) {
    // Distinct channel ids → distinct connections.
    auto channel = vts::client::MakeChannel(absl::GetFlag(FLAGS_server), *credentials, i, *token);
    if (!channel.ok()) return channel.status();
    stubs.push_back(vts::v1::PlannerService::NewStub(*channel));
  }
  const std::string model = absl::GetFlag(FLAGS_model);
  std::string domain_name = absl::GetFlag(FLAGS_domain);
  if (domain_name.empty()) {
    absl::StatusOr<std::string> found = ModelDomain(*stubs[0], model);
    if (!found.ok()) return found.status();
    domain_name = *found;
  }
  absl::StatusOr<std::unique_ptr<vts::domain::Domain>> domain = vts::domain::MakeDomain(domain_name);
  if (!domain.ok()) return domain.status();

  const auto start = Clock::now();
  const auto measure_from = start + seconds(absl::GetFlag(FLAGS_warmup_s));
  const auto stop_at = measure_from + seconds(absl::GetFlag(FLAGS_measure_s));
  LoadPacer pacer(rate, start, stop_at, absl::GetFlag(FLAGS_max_requests));
  Recorder recorder;
  std::vector<std::thread> threads;
  for (int i = 0; i < concurrency; ++i) {
    threads.emplace_back([&, i] { RunSession(i, **domain, *stubs[i / 16], pacer, recorder); });
  }
  for (auto& t : threads) t.join();
  const auto finished = Clock::now();

  const double window_s =
      std::chrono::duration<double>(std::min(finished, stop_at) - measure_from).count();
  std::map<std::string, std::vector<double>> ok_ms, error_ms;
  std::map<std::string, std::map<std::string, int64_t>> codes;
  int64_t measured = 0, failed = 0;
  for (const Sample& s : recorder.Take()) {
    if (s.end < measure_from || s.end > stop_at) continue;
    codes[s.rpc][vts::wire::StatusCodeName(s.code)]++;
    (s.code == grpc::StatusCode::OK ? ok_ms : error_ms)[s.rpc].push_back(s.ms);
    ++measured;
    failed += s.code != grpc::StatusCode::OK;
  }
  const double error_rate = measured > 0 ? static_cast<double>(failed) / measured : 1.0;
  const std::string mode =
      rate > 0 ? absl::StrFormat("open loop at %.1f/s", rate) : std::string("closed loop");
  nlohmann::json report = {{"server", absl::GetFlag(FLAGS_server)},
                           {"model", model},
                           {"domain", domain_name},
                           {"concurrency", concurrency},
                           {"mode", rate > 0 ? "open" : "closed"},
                           {"request_rate", rate},
                           {"queries", absl::GetFlag(FLAGS_queries)},
                           {"window_s", window_s},
                           {"calls", measured},
                           {"failed", failed},
                           {"error_rate", error_rate},
                           {"late_sends", pacer.late_sends()},
                           {"rpcs", nlohmann::json::object()}};
  std::printf("%s on %s (%s), concurrency %d, %s, measured %.2f s\n", model.c_str(),
              domain_name.c_str(), absl::GetFlag(FLAGS_server).c_str(), concurrency, mode.c_str(),
              window_s);
  // Failed calls get their own latency: overload must be refused fast, not queued.
  std::printf("%-16s %9s %10s %9s %9s %9s %11s %11s  %s\n", "rpc", "ok", "ok/s", "p50 ms", "p90 ms",
              "p99 ms", "err p50 ms", "err p99 ms", "codes");
  for (const auto& [rpc, by_code] : codes) {
    const std::vector<double>& ms = ok_ms[rpc];
    const std::vector<double>& errors = error_ms[rpc];
    const double throughput = window_s > 0 ? ms.size() / window_s : 0.0;
    std::string code_text;
    for (const auto& [code, n] : by_code) code_text += absl::StrFormat("%s=%d ", code, n);
    std::printf("%-16s %9zu %10.1f %9.3f %9.3f %9.3f %11.3f %11.3f  %s\n", rpc.c_str(), ms.size(),
                throughput, vts::Percentile(ms, 50), vts::Percentile(ms, 90),
                vts::Percentile(ms, 99), vts::Percentile(errors, 50),
                vts::Percentile(errors, 99), code_text.c_str());
    report["rpcs"][rpc] = {{"ok", ms.size()},
                           {"throughput_per_s", throughput},
                           {"p50_ms", vts::Percentile(ms, 50)},
                           {"p90_ms", vts::Percentile(ms, 90)},
                           {"p99_ms", vts::Percentile(ms, 99)},
                           {"errors", errors.size()},
                           {"error_p50_ms", vts::Percentile(errors, 50)},
                           {"error_p99_ms", vts::Percentile(errors, 99)},
                           {"codes", by_code}};
  }
  if (rate > 0 && pacer.late_sends() > 0) {
    std::printf("%lld sends started over 10 ms late: every session was busy (raise --concurrency "
                "or lower --request_rate)\n",
                static_cast<long long>(pacer.late_sends()));
  }
  if (const std::string path = absl::GetFlag(FLAGS_json); !path.empty()) {
    if (absl::Status st = vts::eval::WriteJson(path, report); !st.ok()) return st;
    const std::string title = absl::StrFormat("vts-loadgen %s, concurrency %d, %s, %.1f s", model,
                                              concurrency, mode, window_s);
    if (absl::Status st = vts::client::WriteLatencyHistogram(HistogramPath(path), title, ok_ms);
        !st.ok()) {
      return st;
    }
  }
  if (measured == 0) {
    return absl::UnavailableError("no call finished inside the measurement window");
  }
  if (error_rate > absl::GetFlag(FLAGS_max_error_rate)) {
    return absl::UnavailableError(absl::StrFormat(
        "%d of %d calls failed (%.1f %%), above --max_error_rate %g", failed, measured,
        100 * error_rate, absl::GetFlag(FLAGS_max_error_rate)));
  }
  return absl::OkStatus();
}

}  // namespace

int main(int argc, char** argv) {
  return vts::RunMain("vts-loadgen", argc, argv,
                      "Load generator for vts-server (perf_analyzer style).", Run);
}
