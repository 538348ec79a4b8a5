// File: main.cc
// vts-server: hosts planning sessions over gRPC. Flags → ServiceOptions; starts the server with
// health (NOT_SERVING) and optional reflection, loads and warms every model, turns SERVING. SIGHUP
// (and every --model_poll_s) looks at the model repository again; SIGHUP also reloads the tokens
// file. SIGTERM/SIGINT drains: NOT_SERVING, no new sessions, but every other call is still served for
// --lame_duck_s (so that proxies' health checks and balancing clients' health watches move traffic
// away before the listener closes); with the in-memory store, live sessions keep being served for
// up to --drain_sessions_s more (until the last one closes or expires, or a second signal); then
// in-flight calls finish within --drain_timeout_s; exit 0.
//
//   vts-server --listen 127.0.0.1:50051 --models models --metrics_address 127.0.0.1:9464
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <vector>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "core/planner/planner_options.h"
#include "core/util/command_line.h"
#include "core/util/flag_ranges.h"
#include "core/util/read_file.h"
#include "server/auth.h"
#include "server/grpc_server.h"
#include "server/log.h"
#include "server/metrics_http.h"
#include "server/periodic_task.h"
#include "server/planning_service.h"
#include "server/redis_session_store.h"

ABSL_FLAG(std::string, listen, "127.0.0.1:50051", "host:port to serve gRPC on (port 0: any)");
ABSL_FLAG(std::string, models, "models", "models directory (models/<name>/<version>/)");
ABSL_FLAG(bool, require_models, false,
          "refuse to start unless a learned bundle loads from --models and none fails (a missing "
          "or empty directory is fatal instead of serving the oracles alone)");
ABSL_FLAG(std::string, model_policy, "all",
          "which versions of each model to serve: all, latest (the highest v<N> of each name) or "
          "specific (--model_versions); <name>/latest always names the highest version served");
ABSL_FLAG(std::string, model_versions, "",
          "with --model_policy specific: the versions to serve, e.g. floor/v1,lightdark/v3");
ABSL_FLAG(std::string, model_allow, "",
          "comma-separated model names (e.g. floor,lightdark) the repository may serve; empty: all");
ABSL_FLAG(double, model_poll_s, 0,
          "look at --models again every this many seconds and load new versions, retire removed "
          "ones (0: only on SIGHUP)");
ABSL_FLAG(std::string, metrics_address, "",
          "host:port of the Prometheus /metrics endpoint, independent of --listen (port 0: any free "
          "one; empty: off)");
ABSL_FLAG(int, max_sessions, 1000, "cap on live sessions");
ABSL_FLAG(int, max_sessions_per_tenant, 0,
          "each tenant's cap on its live sessions unless its --auth_tokens_file line gives one "
          "(0: none; needs --auth_tokens_file)");
ABSL_FLAG(double, idle_timeout_s, 600, "sessions idle this long expire");
ABSL_FLAG(int, workers, 2, "planning worker threads");
ABSL_FLAG(int, search_threads, 1,
          "search threads per decision (root-parallel trees): the sessions' default and the most "
          "they may ask for; keep --workers x --search_threads at most the cores");
ABSL_FLAG(int, queue_capacity, 64, "queued requests beyond which calls get RESOURCE_EXHAUSTED");
ABSL_FLAG(double, lame_duck_s, 0,
          "on SIGTERM, time the server keeps serving after health turns NOT_SERVING and before it "
          "stops taking calls; set it longer than a proxy's health checks take to notice (HAProxy: "
          "inter + (fall - 1) x fastinter) in a fleet; a second signal ends it early");
ABSL_FLAG(double, drain_timeout_s, 10, "on SIGTERM, time in-flight calls get to finish");
ABSL_FLAG(double, drain_sessions_s, 0,
          "on SIGTERM, time live sessions keep being served before the server stops (new sessions "
          "are refused; ends early when none is left or on a second signal)");
ABSL_FLAG(bool, reflection, false, "enable gRPC server reflection");
ABSL_FLAG(int, max_message_mb, 4, "maximum gRPC message size in MiB");
ABSL_FLAG(bool, log_requests, true, "one JSON line per request on stderr");
ABSL_FLAG(std::string, tls_cert_file, "", "PEM server certificate chain; with --tls_key_file: TLS");
ABSL_FLAG(std::string, tls_key_file, "", "PEM private key of --tls_cert_file");
ABSL_FLAG(std::string, tls_client_ca_file, "",
          "PEM CA that client certificates must chain to; set: mTLS (clients without one are "
          "refused in the handshake)");
ABSL_FLAG(std::string, auth_tokens_file, "",
          "file of `token tenant` lines; set: every RPC but health needs `authorization: Bearer "
          "<token>` (reloaded on SIGHUP, as the models are)");
ABSL_FLAG(std::string, session_store, "memory",
          "where sessions live: 'memory' (this process) or redis://[[USER]:PASSWORD@]HOST:PORT[/DB], "
          "shared by replicas so that any of them serves any session (a password here is visible "
          "in ps: use --session_store_file)");
ABSL_FLAG(std::string, session_store_file, "",
          "file whose one line is the --session_store value (e.g. redis://:PASSWORD@redis:6379), "
          "so that a Redis password stays off the command line; replaces --session_store");
ABSL_FLAG(std::string, session_key_prefix, "vts:",
          "prefix of every Redis key (several fleets may share one Redis)");
ABSL_FLAG(std::string, port_file, "", "write the bound gRPC port here once listening (tests)");

namespace {

// The range of every numeric flag, checked first thing (core/util/flag_ranges.h): a value outside
// refuses to start, naming the flag and its range. The bounds are what the code can take
// (--max_message_mb << 20 must fit gRPC's int; a timeout in seconds becomes int64 milliseconds)
// and generous beyond any sensible setting; the rules between flags follow in Run().
const std::vector<vts::FlagRange>& FlagRanges() {
  static const auto* ranges = new std::vector<vts::FlagRange>{
      {FLAGS_model_poll_s, 0.0, 86400.0, "s; 0: on SIGHUP only"},
      {FLAGS_max_sessions, 1, 1'000'000},
      {FLAGS_max_sessions_per_tenant, 0, 1'000'000, "0: none"},
      {FLAGS_idle_timeout_s, 1.0, 604800.0, "s"},
      {FLAGS_workers, 1, 256},
      {FLAGS_search_threads, 1, vts::planner::PlannerOptions::kMaxThreads},
      {FLAGS_queue_capacity, 1, 1'000'000},
      {FLAGS_lame_duck_s, 0.0, 3600.0, "s"},
      {FLAGS_drain_timeout_s, 0.0, 3600.0, "s"},
      {FLAGS_drain_sessions_s, 0.0, 86400.0, "s"},
      {FLAGS_max_message_mb, 1, 1024, "MiB"},
  };
  return *ranges;
}

std::string HostOf(const std::string& address) {
  const size_t colon = address.rfind(':');
  return colon == std::string::npos ? address : address.substr(0, colon);
}

void Log(std::string_view event, std::string_view detail) {
  vts::server::LogLine(vts::server::LogLevel::kInfo, {{"event", event}, {"detail", detail}});
}

sigset_t StopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  return set;
}

// --session_store, or the one line of --session_store_file; `origin` names where it came from.
absl::StatusOr<std::string> SessionStoreSpec(std::string* origin) {
  const std::string path = absl::GetFlag(FLAGS_session_store_file);
  if (path.empty()) {
    *origin = "--session_store";
    return absl::GetFlag(FLAGS_session_store);
  }
  if (absl::GetFlag(FLAGS_session_store) != "memory") {
    return absl::InvalidArgumentError("--session_store and --session_store_file: give one");
  }
  absl::StatusOr<std::string> text = vts::ReadFileNamedByFlag("session_store_file", path);
  if (!text.ok()) return text.status();
  const std::string spec(absl::StripAsciiWhitespace(*text));
  *origin = absl::StrCat("--session_store_file '", path, "'");
  // The file is a secret: errors never quote its text.
  if (spec.empty() || spec.find_first_of("\r\n") != std::string::npos) {
    return absl::InvalidArgumentError(
        absl::StrCat(*origin, ": must hold one line, the session store URL"));
  }
  return spec;
}

std::chrono::milliseconds FlagMs(double seconds) {
  return std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000));
}

// Health says NOT_SERVING but every call is still served: whoever routes by health moves away
// before the listener closes, so no call arrives at a server that would cancel it undispatched.
void LameDuck(const sigset_t& stop_signals) {
  const double seconds = absl::GetFlag(FLAGS_lame_duck_s);
  if (seconds <= 0) return;
  Log("draining", absl::StrCat("lame duck for ", seconds, " s"));
  const auto until = std::chrono::steady_clock::now() + FlagMs(seconds);
  const timespec poll{0, 50'000'000};
  while (std::chrono::steady_clock::now() < until) {
    if (sigtimedwait(&stop_signals, nullptr, &poll) > 0) {
      Log("draining", "second signal; lame duck ends now");
      return;
    }
  }
}

// The session grace of a drain: live sessions may finish their episodes while new ones are refused.
void WaitForSessionsToEnd(vts::server::PlanningService& service, const sigset_t& stop_signals) {
  const auto until =
      std::chrono::steady_clock::now() + FlagMs(absl::GetFlag(FLAGS_drain_sessions_s));
  const timespec poll{0, 50'000'000};
  while (std::chrono::steady_clock::now() < until) {
    const int live = service.sessions().Count().value_or(0);
    if (live == 0) return;
    if (sigtimedwait(&stop_signals, nullptr, &poll) > 0) {
      Log("draining", absl::StrCat("second signal; ", live, " live sessions end now"));
      return;
    }
  }
  Log("draining", absl::StrCat("session grace over; ", service.sessions().Count().value_or(0),
                               " live sessions end now"));
}

absl::Status Run() {
  const sigset_t stop_signals = StopSignals();
  using namespace vts::server;
  if (absl::Status st = vts::CheckFlagRanges(FlagRanges()); !st.ok()) return st;

  ServiceOptions options;
  options.max_sessions = absl::GetFlag(FLAGS_max_sessions);
  options.max_sessions_per_tenant = absl::GetFlag(FLAGS_max_sessions_per_tenant);
  options.idle_timeout = FlagMs(absl::GetFlag(FLAGS_idle_timeout_s));
  options.workers = absl::GetFlag(FLAGS_workers);
  options.search_threads = absl::GetFlag(FLAGS_search_threads);
  options.queue_capacity = absl::GetFlag(FLAGS_queue_capacity);
  options.log_requests = absl::GetFlag(FLAGS_log_requests);
  std::unique_ptr<TokenTable> tokens;
  if (const std::string path = absl::GetFlag(FLAGS_auth_tokens_file); !path.empty()) {
    absl::StatusOr<std::unique_ptr<TokenTable>> loaded = TokenTable::Load(path);
    if (!loaded.ok()) return loaded.status();
    tokens = std::move(*loaded);
    options.tokens = tokens.get();
    Log("auth", absl::StrCat(tokens->size(), " tokens; every RPC but health needs one"));
  }
  options.require_models = absl::GetFlag(FLAGS_require_models);
  if (options.max_sessions_per_tenant > 0 && options.tokens == nullptr) {
    return absl::InvalidArgumentError(
        "--max_sessions_per_tenant needs --auth_tokens_file (tenants come from its tokens)");
  }
  const std::string models_dir = absl::GetFlag(FLAGS_models);
  absl::StatusOr<vts::models::RepositoryPolicy> policy = vts::models::RepositoryPolicy::Parse(
      absl::GetFlag(FLAGS_model_policy), absl::GetFlag(FLAGS_model_versions),
      absl::GetFlag(FLAGS_model_allow));
  if (!policy.ok()) return policy.status();
  StoreFactory make_store;
  std::string store_origin;
  absl::StatusOr<std::string> store_spec = SessionStoreSpec(&store_origin);
  if (!store_spec.ok()) return store_spec.status();
  // What the logs say of the store: never its password (RedisAddress::ToString redacts it).
  std::string store_name = "in memory";
  if (*store_spec != "memory") {
    absl::StatusOr<RedisAddress> redis = RedisAddress::Parse(*store_spec);
    if (!redis.ok()) {
      return absl::Status(redis.status().code(),
                          absl::StrCat(store_origin, " ", redis.status().message()));
    }
    store_name = redis->ToString();
    make_store = [redis = *redis, options](SessionAgentFactory make_agent) {
      return std::make_unique<RedisSessionStore>(redis, absl::GetFlag(FLAGS_session_key_prefix),
                                                 options.max_sessions, options.idle_timeout,
                                                 std::move(make_agent));
    };
  }
  const bool shared_store = static_cast<bool>(make_store);
  auto service = std::make_unique<PlanningService>(options, std::move(make_store));
  Log("sessions", store_name);

  GrpcServerOptions grpc_options;
  grpc_options.address = absl::GetFlag(FLAGS_listen);
  grpc_options.reflection = absl::GetFlag(FLAGS_reflection);
  grpc_options.max_message_bytes = absl::GetFlag(FLAGS_max_message_mb) << 20;
  grpc_options.tls = {absl::GetFlag(FLAGS_tls_cert_file), absl::GetFlag(FLAGS_tls_key_file),
                      absl::GetFlag(FLAGS_tls_client_ca_file)};
  absl::StatusOr<RunningServer> running = StartGrpcServer(grpc_options, service.get());
  if (!running.ok()) return running.status();
  const char* transport = grpc_options.tls.cert.empty()        ? "plaintext"
                          : grpc_options.tls.client_ca.empty() ? "TLS"
                                                               : "mTLS";
  Log("listening", absl::StrCat(HostOf(grpc_options.address), ":", running->port, " ", transport));
  if (!absl::GetFlag(FLAGS_port_file).empty()) {
    const std::string path = absl::GetFlag(FLAGS_port_file);
    std::ofstream(path + ".tmp") << running->port << "\n";
    std::rename((path + ".tmp").c_str(), path.c_str());  // readers never see a partial file
  }

  std::unique_ptr<MetricsHttpServer> metrics_http;
  if (const std::string address = absl::GetFlag(FLAGS_metrics_address); !address.empty()) {
    const size_t colon = address.rfind(':');
    int port = 0;
    if (colon == std::string::npos || !absl::SimpleAtoi(address.substr(colon + 1), &port) ||
        port < 0 || port > 65535) {
      return absl::InvalidArgumentError(
          absl::StrCat("--metrics_address: '", address, "' is not host:port with a port 0..65535 (0: any free one)"));
    }
    absl::StatusOr<std::unique_ptr<MetricsHttpServer>> started =
        MetricsHttpServer::Start(HostOf(address), port, service->metrics().registry());
    if (!started.ok()) return started.status();
    metrics_http = std::move(*started);
    Log("metrics", absl::StrCat(HostOf(address), ":", metrics_http->port(), " version ",
                                vts::server::BuildVersion()));
  }

  const auto load_start = std::chrono::steady_clock::now();
  if (absl::Status st = service->LoadModels(ListModelSources(models_dir, *policy)); !st.ok()) {
    running->server->Shutdown();
    return absl::Status(st.code(), absl::StrCat("--models '", models_dir, "': ", st.message()));
  }
  // Hot reload: new versions are loaded and warmed on this task's thread while every model goes
  // on serving; SIGHUP runs it at once.
  PeriodicTask model_reload;
  model_reload.Start(FlagMs(absl::GetFlag(FLAGS_model_poll_s)), [&] {
    service->ReloadModels(ListModelSources(models_dir, *policy));
  });
  // Health follows the session store: NOT_SERVING while it cannot be reached, SERVING again by
  // itself when it is back.
  std::atomic<bool> stopping{false};
  std::thread store_watch([&] {
    bool serving = false, first = true;  // the first check is logged either way, so that a
                                         // store never reached (a wrong password) says why
    while (!stopping.load()) {
      const absl::Status healthy = service->sessions().Healthy();
      if (healthy.ok() != serving || first) {
        first = false;
        serving = healthy.ok();
        if (!stopping.load()) running->SetServing(serving);
        LogLine(serving ? LogLevel::kInfo : LogLevel::kError,
                {{"event", serving ? "store_ok" : "store_unavailable"},
                 {"detail", serving ? store_name : std::string(healthy.message())}});
      }
      for (int i = 0; i < 10 && !stopping.load(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
  });
  Log("serving",
      absl::StrCat(
          "models warmed in ",
          std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count(),
          " s"));

  sigset_t wait_signals = stop_signals;
  sigaddset(&wait_signals, SIGHUP);
  int signal_number = 0;
  while (sigwait(&wait_signals, &signal_number) == 0 && signal_number == SIGHUP) {
    model_reload.RunNow();
    if (tokens == nullptr) continue;
    if (absl::Status st = tokens->Reload(); !st.ok()) {
      LogLine(LogLevel::kError,
              {{"event", "auth"},
               {"detail", absl::StrCat("reload failed, previous tokens stay: ", st.message())}});
    } else {
      Log("auth", absl::StrCat("reloaded: ", tokens->size(), " tokens"));
    }
  }
  Log("draining", absl::StrCat("signal ", signal_number));
  model_reload.Stop();
  stopping = true;
  store_watch.join();
  running->SetServing(false);
  service->StartDraining();
  LameDuck(stop_signals);
  // Sessions in a shared store outlive this replica: the others go on serving them.
  if (!shared_store) WaitForSessionsToEnd(*service, stop_signals);
  // Further stop signals must not end the process half-way through its drain (a thread that
  // gRPC's or the metrics server's libraries started could receive them).
  signal(SIGTERM, SIG_IGN);
  signal(SIGINT, SIG_IGN);
  const auto drain = FlagMs(absl::GetFlag(FLAGS_drain_timeout_s));
  running->server->Shutdown(std::chrono::system_clock::now() + drain);
  service->Shutdown();
  running->server->Wait();
  Log("stopped", "drained");
  return absl::OkStatus();
}

}  // namespace

int main(int argc, char** argv) {
  // Block the stop signals before any thread exists (gRPC's included): they inherit the mask, and
  // only the sigwait in Run() receives SIGTERM.
  sigset_t blocked = StopSignals();
  sigaddset(&blocked, SIGHUP);  // token reloads, also taken by Run()'s sigwait
  pthread_sigmask(SIG_BLOCK, &blocked, nullptr);
  vts::ParseCommandLine(
      argc, argv,
      "Hosts VTS planning sessions over gRPC. --flagfile=FILE reads flags from FILE (one "
      "--name=value a line); flags on the command line override it wherever --flagfile stands.");
  if (absl::Status st = Run(); !st.ok()) {
    vts::server::LogLine(vts::server::LogLevel::kError,
                         {{"event", "exit"}, {"detail", st.ToString()}});
    return 1;
  }
  return 0;
}
