// vts-loadgen: a load generator for vts-server after Triton's perf_analyzer. --concurrency
// sessions, each a thread simulating Floor episodes locally and calling ObserveAndPlan once per
// step (Reset at episode ends), either closed-loop (next request when the last answered) or at a
// fixed total
// --request_rate. A warm-up window, then a measurement window: throughput and p50/p90/p99 per RPC,
// and status codes (RESOURCE_EXHAUSTED shows the session cap or a full queue). Bounded by
// --max_requests and the windows.
//
//   vts-loadgen --server 127.0.0.1:50051 --concurrency 4 --warmup_s 1 --measure_s 5 --json
//   load.json
#include <grpcpp/grpcpp.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_format.h"
#include "client/latency_stats.h"
#include "core/domain/domain_factory.h"
#include "core/eval/environment.h"
#include "server/metrics.h"
#include "server/proto_convert.h"
#include "vts/v1/planner.grpc.pb.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051", "vts-server address");
ABSL_FLAG(std::string, model, "floor/oracle", "model name on the server");
ABSL_FLAG(int, concurrency, 1, "concurrent sessions (one thread each)");
ABSL_FLAG(double, request_rate, 0, "total requests per second (0: closed loop)");
ABSL_FLAG(double, warmup_s, 1, "warm-up window, not measured");
ABSL_FLAG(double, measure_s, 5, "measurement window");
ABSL_FLAG(int64_t, max_requests, 1000000, "stop after this many requests in total");
ABSL_FLAG(int, queries, 100, "PFT-DPW simulations per decision");
ABSL_FLAG(double, deadline_ms, 10000, "gRPC deadline per request");
ABSL_FLAG(uint64_t, seed, 1, "seed of the simulated episodes");
ABSL_FLAG(std::string, json, "", "write the JSON report here");

namespace {

using Clock = std::chrono::steady_clock;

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

void RunSession(int index, vts::v1::PlannerService::Stub& stub, Clock::time_point stop_at,
                std::atomic<int64_t>& budget, Recorder& recorder) {
  using namespace vts;
  auto domain = domain::MakeDomain("floor");
  if (!domain.ok()) return;
  eval::Environment env(**domain);
  const double rate = absl::GetFlag(FLAGS_request_rate);
  const auto interval =
      rate > 0 ? std::chrono::duration_cast<Clock::duration>(
                     std::chrono::duration<double>(absl::GetFlag(FLAGS_concurrency) / rate))
               : Clock::duration::zero();
  auto next_send = Clock::now();
  auto deadline = [] {
    return std::chrono::system_clock::now() +
           std::chrono::microseconds(static_cast<int64_t>(absl::GetFlag(FLAGS_deadline_ms) * 1000));
  };
  auto timed = [&](const char* rpc, auto&& call) {
    if (interval.count() > 0) {
      std::this_thread::sleep_until(next_send);
      next_send += interval;
    }
    const auto start = Clock::now();
    const grpc::Status status = call();
    const auto end = Clock::now();
    recorder.Add({rpc, status.error_code(), end,
                  std::chrono::duration<double, std::milli>(end - start).count()});
    return status;
  };
  std::string session;
  uint64_t episode = 0;
  while (Clock::now() < stop_at && budget.fetch_sub(1) > 0) {
    v1::ResetRequest reset;
    reset.set_model(absl::GetFlag(FLAGS_model));
    reset.set_seed(absl::GetFlag(FLAGS_seed) * 1000003 + index * 7919 + episode);
    reset.mutable_settings()->set_queries(absl::GetFlag(FLAGS_queries));
    reset.set_session_id(session);
    v1::ResetResponse reset_resp;
    grpc::Status st = timed("Reset", [&] {
      grpc::ClientContext ctx;
      ctx.set_deadline(deadline());
      return stub.Reset(&ctx, reset, &reset_resp);
    });
    if (!st.ok()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));  // cap reached: back off
      continue;
    }
    session = reset_resp.session_id();
    Observation observation = env.Reset(reset.seed() ^ 0x5eed);
    std::optional<int> executed;
    ++episode;
    while (Clock::now() < stop_at && budget.fetch_sub(1) > 0) {
      v1::ObserveAndPlanRequest req;
      req.set_session_id(session);
      if (executed.has_value()) req.set_executed_action(*executed);
      server::ObservationToProto(observation, req.mutable_observation());
      v1::ObserveAndPlanResponse resp;
      st = timed("ObserveAndPlan", [&] {
        grpc::ClientContext ctx;
        ctx.set_deadline(deadline());
        return stub.ObserveAndPlan(&ctx, req, &resp);
      });
      if (!st.ok()) {
        // The belief did not change, so the same step can be retried.
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        if (st.error_code() == grpc::StatusCode::NOT_FOUND) break;
        continue;
      }
      eval::EnvironmentStep step = env.Step(resp.plan().action());
      if (step.done) break;
      executed = resp.plan().action();
      observation = std::move(step.observation);
    }
  }
  if (!session.empty()) {
    grpc::ClientContext ctx;
    ctx.set_deadline(deadline());
    v1::CloseSessionRequest req;
    req.set_session_id(session);
    v1::CloseSessionResponse resp;
    stub.CloseSession(&ctx, req, &resp).ok();
  }
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage("Load generator for vts-server (perf_analyzer style).");
  absl::ParseCommandLine(argc, argv);
  const int concurrency = std::max(1, absl::GetFlag(FLAGS_concurrency));
  const auto seconds = [](double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };
  const auto start = Clock::now();
  const auto measure_from = start + seconds(absl::GetFlag(FLAGS_warmup_s));
  const auto stop_at = measure_from + seconds(absl::GetFlag(FLAGS_measure_s));
  // One channel per 16 sessions: one HTTP/2 connection would serialize on a single TCP stream.
  std::vector<std::unique_ptr<vts::v1::PlannerService::Stub>> stubs;
  for (int i = 0; i < (concurrency + 15) / 16; ++i) {
    grpc::ChannelArguments args;
    args.SetInt("grpc.channel_id", i);  // distinct args → distinct connections
    stubs.push_back(vts::v1::PlannerService::NewStub(grpc::CreateCustomChannel(
        absl::GetFlag(FLAGS_server), grpc::InsecureChannelCredentials(), args)));
  }
  std::atomic<int64_t> budget{absl::GetFlag(FLAGS_max_requests)};
  Recorder recorder;
  std::vector<std::thread> threads;
  for (int i = 0; i < concurrency; ++i) {
    threads.emplace_back([&, i] { RunSession(i, *stubs[i / 16], stop_at, budget, recorder); });
  }
  for (auto& t : threads) t.join();
  const auto finished = Clock::now();

  const double window_s =
      std::chrono::duration<double>(std::min(finished, stop_at) - measure_from).count();
  std::map<std::string, std::vector<double>> ok_ms, error_ms;
  std::map<std::string, std::map<std::string, int64_t>> codes;
  for (const Sample& s : recorder.Take()) {
    if (s.end < measure_from || s.end > stop_at) continue;
    codes[s.rpc][vts::server::StatusCodeName(s.code)]++;
    (s.code == grpc::StatusCode::OK ? ok_ms : error_ms)[s.rpc].push_back(s.ms);
  }
  nlohmann::json report = {{"server", absl::GetFlag(FLAGS_server)},
                           {"concurrency", concurrency},
                           {"request_rate", absl::GetFlag(FLAGS_request_rate)},
                           {"queries", absl::GetFlag(FLAGS_queries)},
                           {"window_s", window_s},
                           {"rpcs", nlohmann::json::object()}};
  std::printf("concurrency %d, %s, measured %.2f s\n", concurrency,
              absl::GetFlag(FLAGS_request_rate) > 0
                  ? absl::StrFormat("rate %.1f/s", absl::GetFlag(FLAGS_request_rate)).c_str()
                  : "closed loop",
              window_s);
  // Failed calls get their own latency: overload must be refused fast, not queued.
  std::printf("%-16s %9s %10s %9s %9s %9s %11s %11s  %s\n", "rpc", "ok", "ok/s", "p50 ms",
              "p90 ms", "p99 ms", "err p50 ms", "err p99 ms", "codes");
  for (const auto& [rpc, by_code] : codes) {
    const std::vector<double>& ms = ok_ms[rpc];
    const std::vector<double>& errors = error_ms[rpc];
    const double throughput = window_s > 0 ? ms.size() / window_s : 0.0;
    std::string code_text;
    for (const auto& [code, n] : by_code) code_text += absl::StrFormat("%s=%d ", code, n);
    std::printf("%-16s %9zu %10.1f %9.3f %9.3f %9.3f %11.3f %11.3f  %s\n", rpc.c_str(), ms.size(),
                throughput, vts::client::Percentile(ms, 50), vts::client::Percentile(ms, 90),
                vts::client::Percentile(ms, 99), vts::client::Percentile(errors, 50),
                vts::client::Percentile(errors, 99), code_text.c_str());
    report["rpcs"][rpc] = {{"ok", ms.size()},
                           {"throughput_per_s", throughput},
                           {"p50_ms", vts::client::Percentile(ms, 50)},
                           {"p90_ms", vts::client::Percentile(ms, 90)},
                           {"p99_ms", vts::client::Percentile(ms, 99)},
                           {"errors", errors.size()},
                           {"error_p50_ms", vts::client::Percentile(errors, 50)},
                           {"error_p99_ms", vts::client::Percentile(errors, 99)},
                           {"codes", by_code}};
  }
  if (!absl::GetFlag(FLAGS_json).empty()) {
    std::ofstream(absl::GetFlag(FLAGS_json)) << report.dump(2) << "\n";
  }
  return 0;
}
