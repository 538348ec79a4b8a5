// File: metrics_http.h
// MetricsHttpServer: the Prometheus scrape endpoint on --metrics_port. It replaces
// prometheus-cpp's embedded civetweb server, whose error page (any path but /metrics, a malformed
// request) crashed the whole process. It answers one connection at a time on its own thread:
// GET or HEAD /metrics → 200 with the text exposition format; any other path → 404; another
// method → 405; an unparsable or oversized request → 400. A connection gets a bounded time to send
// its request and read the answer, so a stalled client delays the next scrape by at most that.
#pragma once

#include <prometheus/registry.h>

#include <memory>
#include <string>
#include <thread>

#include "absl/status/statusor.h"

namespace vts::server {

class MetricsHttpServer {
 public:
  // Listens on host:port (port 0: any free one) and starts serving at once.
  static absl::StatusOr<std::unique_ptr<MetricsHttpServer>> Start(
      const std::string& host, int port, std::shared_ptr<prometheus::Registry> registry);
  ~MetricsHttpServer();  // stops and joins the serving thread

  MetricsHttpServer(const MetricsHttpServer&) = delete;
  MetricsHttpServer& operator=(const MetricsHttpServer&) = delete;

  int port() const { return port_; }

 private:
  MetricsHttpServer(int listen_fd, int port, int wake_read, int wake_write,
                    std::shared_ptr<prometheus::Registry> registry);
  void Serve();
  void Answer(int fd);

  const int listen_fd_;
  const int port_;
  const int wake_read_, wake_write_;  // a pipe that wakes the serving thread to stop
  std::shared_ptr<prometheus::Registry> registry_;
  std::thread thread_;
};

// The status line and body for one raw HTTP request head (exposed for tests and fuzz_metrics).
struct HttpAnswer {
  int code = 200;
  std::string body;
  bool head_only = false;
};
HttpAnswer AnswerMetricsRequest(const std::string& request_head,
                                const prometheus::Registry& registry);
// The bytes sent back for `answer`: status line, headers (Content-Length is the body's size) and,
// unless head_only, the body.
std::string HttpResponseBytes(const HttpAnswer& answer);

}  // namespace vts::server
