// File: metrics_fuzzer.cc
// fuzz_metrics: the scrape endpoint's request parser (server/metrics_http.h) on any bytes a port
// scanner or a broken client sends. Input: the request head as MetricsHttpServer reads it off the
// socket (everything up to the blank line, cut past 8 KiB). The registry is the service's own
// (ServiceMetrics, with a request, a latency and a session count in it), built once.
// Invariants: the answer is 200, 400, 404 or 405; 200 only for a request line that is GET or HEAD
// of /metrics (a query allowed) in HTTP/1.x, whose body is the registry's exposition, and HEAD
// alone sends no body; any other answer is a short fixed text that quotes nothing of the request;
// the response bytes are one status line and headers whose Content-Length is the body's size.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include <prometheus/text_serializer.h>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "fuzz/fuzz_env.h"
#include "server/metrics.h"
#include "server/metrics_http.h"

namespace vts::fuzz {
namespace {

// The most MetricsHttpServer's reader hands on: it stops reading at 8192 bytes, after a last
// read of up to 1024.
constexpr size_t kMaxHead = 8192 + 1023;

server::ServiceMetrics& Metrics() {
  static server::ServiceMetrics* metrics = [] {
    auto* m = new server::ServiceMetrics();
    m->CountRequest("Plan", "floor/oracle", "alpha", grpc::StatusCode::OK, 0.012);
    m->SetActiveSessions(3);
    m->ObserveTreeSearch(0.004);
    return m;
  }();
  return *metrics;
}

const std::string& Exposition() {
  static const std::string* text =
      new std::string(prometheus::TextSerializer().Serialize(Metrics().registry()->Collect()));
  return *text;
}

// What the request line must be for a 200: "GET /metrics HTTP/1.x" or HEAD, "?..." after the path
// allowed, the line ending in "\n" or "\r\n".
bool IsScrape(const std::string& head, bool* head_only) {
  const size_t end = head.find('\n');
  if (end == std::string::npos) return false;
  std::string line = head.substr(0, end);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  for (const char* method : {"GET ", "HEAD "}) {
    if (!absl::StartsWith(line, method)) continue;
    *head_only = method[0] == 'H';
    std::string rest = line.substr(std::string(method).size());
    if (!absl::StartsWith(rest, "/metrics")) return false;
    rest = rest.substr(8);
    const size_t space = rest.find(' ');
    if (space == std::string::npos) return false;
    const std::string query = rest.substr(0, space), version = rest.substr(space + 1);
    if (!query.empty() && query[0] != '?') return false;
    return absl::StartsWith(version, "HTTP/1.") && version.find(' ') == std::string::npos;
  }
  return false;
}

void CheckResponse(const server::HttpAnswer& answer) {
  const std::string bytes = server::HttpResponseBytes(answer);
  if (!absl::StartsWith(bytes, absl::StrCat("HTTP/1.1 ", answer.code, " "))) Fail("status line");
  const size_t end = bytes.find("\r\n\r\n");
  if (end == std::string::npos) Fail("response without the end of its headers");
  const std::string headers = bytes.substr(0, end + 2);
  const size_t at = headers.find("\r\nContent-Length: ");
  if (at == std::string::npos) Fail("response without Content-Length");
  const size_t value = at + 18;
  size_t length = 0;
  if (!absl::SimpleAtoi(headers.substr(value, headers.find("\r\n", value) - value), &length) ||
      length != answer.body.size()) {
    Fail("Content-Length is not the body's size");
  }
  if (bytes.size() != end + 4 + (answer.head_only ? 0 : answer.body.size())) {
    Fail("response bytes past the headers are not the body");
  }
}

void CheckRequest(const uint8_t* data, size_t size) {
  const std::string head(reinterpret_cast<const char*>(data), std::min(size, kMaxHead));
  const server::HttpAnswer answer = server::AnswerMetricsRequest(head, *Metrics().registry());
  static const std::set<int> kCodes = {200, 400, 404, 405};
  if (kCodes.count(answer.code) == 0) Fail(absl::StrCat("answer ", answer.code));
  bool head_only = false;
  const bool scrape = IsScrape(head, &head_only);
  if ((answer.code == 200) != scrape) {
    Fail(absl::StrCat("answer ", answer.code, " to a request line that is ",
                      scrape ? "" : "not ", "a scrape of /metrics"));
  }
  if (answer.code == 200) {
    if (answer.head_only != head_only) Fail("HEAD and GET confused");
    if (answer.body != Exposition()) Fail("a scrape's body is not the registry's exposition");
  } else {
    static const std::set<std::string> kErrors = {
        "malformed request\n", "malformed request line\n", "only GET and HEAD\n",
        "not found; metrics are at /metrics\n"};
    if (answer.head_only || kErrors.count(answer.body) == 0) {
      Fail("an error answer other than the fixed texts");
    }
  }
  CheckResponse(answer);
}

}  // namespace
}  // namespace vts::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  vts::fuzz::Exposition();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vts::fuzz::CheckRequest(data, size);
  return 0;
}
