// File: metrics_http.cc
// Plain POSIX sockets: a scrape endpoint needs one request line, and owning the parser keeps every
// input (any bytes a port scanner sends) on a path we test.
#include "server/metrics_http.h"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <prometheus/text_serializer.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace vts::server {
namespace {

constexpr size_t kMaxRequestHead = 8192;
constexpr auto kConnectionTime = std::chrono::seconds(2);

const char* Reason(int code) {
  switch (code) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    default:
      return "Error";
  }
}

int MillisLeft(std::chrono::steady_clock::time_point until) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      until - std::chrono::steady_clock::now());
  return left.count() > 0 ? static_cast<int>(left.count()) : 0;
}

// Reads until the end of the request head, kMaxRequestHead bytes, EOF or the deadline.
std::string ReadHead(int fd, std::chrono::steady_clock::time_point until) {
  std::string head;
  char buffer[1024];
  while (head.size() < kMaxRequestHead && head.find("\r\n\r\n") == std::string::npos &&
         head.find("\n\n") == std::string::npos) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, MillisLeft(until)) <= 0) break;
    const ssize_t n = recv(fd, buffer, sizeof(buffer), 0);
    if (n <= 0) break;
    head.append(buffer, static_cast<size_t>(n));
  }
  return head;
}

void WriteAll(int fd, const std::string& data, std::chrono::steady_clock::time_point until) {
  size_t sent = 0;
  while (sent < data.size()) {
    pollfd p{fd, POLLOUT, 0};
    if (poll(&p, 1, MillisLeft(until)) <= 0) return;
    const ssize_t n = send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;
    sent += static_cast<size_t>(n);
  }
}

}  // namespace

HttpAnswer AnswerMetricsRequest(const std::string& request_head,
                                const prometheus::Registry& registry) {
  HttpAnswer answer;
  const size_t line_end = request_head.find('\n');
  if (line_end == std::string::npos) return {400, "malformed request\n"};
  const std::string line(absl::StripSuffix(request_head.substr(0, line_end), "\r"));
  const std::vector<std::string> parts = absl::StrSplit(line, ' ');
  if (parts.size() != 3 || !absl::StartsWith(parts[2], "HTTP/1.") || parts[1].empty() ||
      parts[1][0] != '/') {
    return {400, "malformed request line\n"};
  }
  if (parts[0] != "GET" && parts[0] != "HEAD") return {405, "only GET and HEAD\n"};
  const std::string path = parts[1].substr(0, parts[1].find('?'));  // owned: substr is a temporary
  if (path != "/metrics") return {404, "not found; metrics are at /metrics\n"};
  answer.head_only = parts[0] == "HEAD";
  answer.body = prometheus::TextSerializer().Serialize(registry.Collect());
  return answer;
}

std::string HttpResponseBytes(const HttpAnswer& answer) {
  std::string response =
      absl::StrCat("HTTP/1.1 ", answer.code, " ", Reason(answer.code), "\r\n",
                   answer.code == 200 ? "Content-Type: text/plain; version=0.0.4\r\n"
                                      : "Content-Type: text/plain\r\n",
                   "Content-Length: ", answer.body.size(), "\r\nConnection: close\r\n\r\n");
  if (!answer.head_only) response += answer.body;
  return response;
}

absl::StatusOr<std::unique_ptr<MetricsHttpServer>> MetricsHttpServer::Start(
    const std::string& host, int port, std::shared_ptr<prometheus::Registry> registry) {
  std::string bind_host(absl::StripSuffix(absl::StripPrefix(host, "["), "]"));
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (int rc = getaddrinfo(bind_host.c_str(), service.c_str(), &hints, &found); rc != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("metrics: cannot resolve '", bind_host, "': ", gai_strerror(rc)));
  }
  int fd = -1;
  std::string error = "no address";
  for (addrinfo* a = found; a != nullptr && fd < 0; a = a->ai_next) {
    fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    const int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    if (bind(fd, a->ai_addr, a->ai_addrlen) != 0 || listen(fd, 16) != 0) {
      error = std::strerror(errno);
      close(fd);
      fd = -1;
    }
  }
  freeaddrinfo(found);
  if (fd < 0) {
    return absl::UnavailableError(
        absl::StrCat("metrics: cannot listen on ", bind_host, ":", port, ": ", error));
  }
  sockaddr_storage bound{};
  socklen_t length = sizeof(bound);
  getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length);
  const int bound_port =
      ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                        : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  int wake[2];
  if (pipe2(wake, O_CLOEXEC) != 0) {
    close(fd);
    return absl::InternalError(absl::StrCat("metrics: pipe: ", std::strerror(errno)));
  }
  return std::unique_ptr<MetricsHttpServer>(
      new MetricsHttpServer(fd, bound_port, wake[0], wake[1], std::move(registry)));
}

MetricsHttpServer::MetricsHttpServer(int listen_fd, int port, int wake_read, int wake_write,
                                     std::shared_ptr<prometheus::Registry> registry)
    : listen_fd_(listen_fd),
      port_(port),
      wake_read_(wake_read),
      wake_write_(wake_write),
      registry_(std::move(registry)),
      thread_([this] { Serve(); }) {}

MetricsHttpServer::~MetricsHttpServer() {
  const char stop = 0;
  (void)!write(wake_write_, &stop, 1);
  thread_.join();
  close(listen_fd_);
  close(wake_read_);
  close(wake_write_);
}

void MetricsHttpServer::Serve() {
  while (true) {
    pollfd fds[2] = {{listen_fd_, POLLIN, 0}, {wake_read_, POLLIN, 0}};
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      return;
    }
    if (fds[1].revents != 0) return;
    if ((fds[0].revents & POLLIN) == 0) continue;
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    Answer(fd);
    close(fd);
  }
}

void MetricsHttpServer::Answer(int fd) {
  const auto until = std::chrono::steady_clock::now() + kConnectionTime;
  const std::string head = ReadHead(fd, until);
  if (head.empty()) return;  // a probe that only connects
  WriteAll(fd, HttpResponseBytes(AnswerMetricsRequest(head, *registry_)), until);
}

}  // namespace vts::server
