// File: metrics_http_test.cc
// The scrape endpoint's answers to request heads: /metrics (with or without a query) by GET or
// HEAD, and 400/404/405 for anything else.
#include "server/metrics_http.h"

#include <gtest/gtest.h>

namespace vts::server {
namespace {

TEST(MetricsHttpTest, AnswersMetricsWithAQueryAndRefusesOtherPaths) {
  const prometheus::Registry registry;
  EXPECT_EQ(AnswerMetricsRequest("GET /metrics HTTP/1.1\r\n", registry).code, 200);
  EXPECT_EQ(AnswerMetricsRequest("GET /metrics?name[]=vts_requests_total HTTP/1.1\r\n", registry).code,
            200);
  const HttpAnswer head = AnswerMetricsRequest("HEAD /metrics HTTP/1.0\r\n", registry);
  EXPECT_EQ(head.code, 200);
  EXPECT_TRUE(head.head_only);
  // The path compared to /metrics was a view of a destroyed substring (clang's -Wdangling-gsl in
  // the fuzz build; heap-use-after-free under scripts/sanitize.sh address for a path this long).
  EXPECT_EQ(AnswerMetricsRequest("GET /metrics-and-then-a-much-longer-path?x=1 HTTP/1.1\r\n",
                                 registry).code,
            404);
  EXPECT_EQ(AnswerMetricsRequest("POST /metrics HTTP/1.1\r\n", registry).code, 405);
  EXPECT_EQ(AnswerMetricsRequest("GET /metrics\r\n", registry).code, 400);
  EXPECT_EQ(AnswerMetricsRequest("no line end", registry).code, 400);
}

TEST(MetricsHttpTest, ResponseBytesCarryTheBodysLengthAndNoBodyForHead) {
  EXPECT_EQ(HttpResponseBytes({404, "not found\n", false}),
            "HTTP/1.1 404 Not Found\r\nContent-Type: text/plain\r\nContent-Length: 10\r\n"
            "Connection: close\r\n\r\nnot found\n");
  EXPECT_EQ(HttpResponseBytes({200, "vts 1\n", true}),
            "HTTP/1.1 200 OK\r\nContent-Type: text/plain; version=0.0.4\r\nContent-Length: 6\r\n"
            "Connection: close\r\n\r\n");
}

}  // namespace
}  // namespace vts::server
