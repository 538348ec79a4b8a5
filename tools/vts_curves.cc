// vts-curves: draws anytime curves (scripts/anytime_curves.sh) as one PNG. The input is a
// tab-separated table with a header row naming at least `domain`, `threads`, the x column
// (--x, e.g. budget_ms or queries) and, for each plotted measure, `<name>` and `<name>_se`:
// success (%), reward and steps. One row of panels per domain, one panel per measure, one line per
// thread count, ±1 standard error as whiskers; x on a log scale.
//
//   vts-curves --table docs/anytime-budget.tsv --x budget_ms --out docs/images/anytime-budget.png
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/util/command_line.h"

ABSL_FLAG(std::string, table, "", "tab-separated table with a header row");
ABSL_FLAG(std::string, x, "budget_ms", "column on the x axis (log scale)");
ABSL_FLAG(std::string, x_label, "time budget per decision, ms", "x axis label");
ABSL_FLAG(std::string, out, "", "PNG to write");
ABSL_FLAG(std::string, title, "", "title line above the panels");

namespace {

constexpr int kPanelW = 330, kPanelH = 230, kLeft = 60, kRight = 15, kTop = 34, kBottom = 42;
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225);
const cv::Scalar kLineColours[] = {{180, 110, 40}, {40, 40, 200}, {60, 150, 60}, {150, 60, 150}};
const char* const kMeasures[] = {"success", "reward", "steps"};
const char* const kMeasureNames[] = {"success %", "reward", "steps"};

struct Point {
  double x, y, se;
};
// domain -> threads -> points of one measure
using Series = std::map<std::string, std::map<int, std::vector<Point>>>;

void Text(cv::Mat& image, const std::string& text, cv::Point at, double scale = 0.42,
          cv::Scalar colour = kInk) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

void DrawPanel(cv::Mat& image, cv::Point origin, const std::string& title,
               const std::map<int, std::vector<Point>>& lines) {
  const cv::Rect plot(origin.x + kLeft, origin.y + kTop, kPanelW - kLeft - kRight,
                      kPanelH - kTop - kBottom);
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const auto& [threads, points] : lines) {
    for (const Point& p : points) {
      x_lo = std::min(x_lo, p.x);
      x_hi = std::max(x_hi, p.x);
      y_lo = std::min(y_lo, p.y - p.se);
      y_hi = std::max(y_hi, p.y + p.se);
    }
  }
  if (!std::isfinite(x_lo) || x_lo <= 0) return;
  if (x_hi <= x_lo) x_hi = x_lo * 10;
  // A flat series (every episode succeeded) still gets a readable axis around its value.
  const double pad = std::max(0.08 * (y_hi - y_lo), 0.05 * std::max(1.0, std::abs(y_hi)));
  y_lo -= pad;
  y_hi += pad;
  const double lx_lo = std::log10(x_lo), lx_hi = std::log10(x_hi);
  auto at = [&](double x, double y) {
    return cv::Point(plot.x + static_cast<int>((std::log10(x) - lx_lo) / (lx_hi - lx_lo) *
                                               plot.width),
                     plot.y + plot.height -
                         static_cast<int>((y - y_lo) / (y_hi - y_lo) * plot.height));
  };
  // Grid at the measured x values and at five y levels.
  for (const Point& p : lines.begin()->second) {
    const cv::Point q = at(p.x, y_lo);
    cv::line(image, {q.x, plot.y}, {q.x, plot.y + plot.height}, kGrid, 1);
    Text(image, absl::StrFormat("%g", p.x), {q.x - 8, plot.y + plot.height + 15}, 0.36);
  }
  for (int i = 0; i <= 4; ++i) {
    const double y = y_lo + (y_hi - y_lo) * i / 4;
    const cv::Point q = at(x_lo, y);
    cv::line(image, {plot.x, q.y}, {plot.x + plot.width, q.y}, kGrid, 1);
    Text(image, absl::StrFormat("%.4g", y), {origin.x + 4, q.y + 4}, 0.36);
  }
  cv::rectangle(image, plot, kInk, 1);
  int colour = 0;
  for (const auto& [threads, points] : lines) {
    const cv::Scalar c = kLineColours[colour++ % 4];
    for (size_t i = 0; i < points.size(); ++i) {
      const Point& p = points[i];
      cv::line(image, at(p.x, p.y - p.se), at(p.x, p.y + p.se), c, 1, cv::LINE_AA);
      cv::circle(image, at(p.x, p.y), 3, c, cv::FILLED, cv::LINE_AA);
      if (i > 0) cv::line(image, at(points[i - 1].x, points[i - 1].y), at(p.x, p.y), c, 2, cv::LINE_AA);
    }
  }
  Text(image, title, {plot.x, origin.y + 22}, 0.5);
}

absl::Status Run() {
  const std::string path = absl::GetFlag(FLAGS_table), out = absl::GetFlag(FLAGS_out);
  if (path.empty() || out.empty()) return absl::InvalidArgumentError("--table and --out are required");
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read ", path));
  std::string line;
  if (!std::getline(in, line)) return absl::InvalidArgumentError(absl::StrCat(path, ": empty"));
  const std::vector<std::string> header = absl::StrSplit(line, '\t');
  auto column = [&](const std::string& name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int domain_col = column("domain"), threads_col = column("threads");
  const int x_col = column(absl::GetFlag(FLAGS_x));
  if (domain_col < 0 || threads_col < 0 || x_col < 0) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": needs columns domain, threads and ",
                                                   absl::GetFlag(FLAGS_x)));
  }
  std::vector<Series> series(3);
  std::vector<std::string> domains;  // in order of first appearance
  std::vector<int> thread_counts;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = absl::StrSplit(line, '\t');
    if (cells.size() != header.size()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", row, ": ", cells.size(),
                                                     " cells, the header has ", header.size()));
    }
    const std::string& domain = cells[domain_col];
    int threads = 0;
    double x = 0;
    if (!absl::SimpleAtoi(cells[threads_col], &threads) || !absl::SimpleAtod(cells[x_col], &x)) {
      return absl::InvalidArgumentError(absl::StrCat(path, ":", row, ": threads or x unreadable"));
    }
    if (std::find(domains.begin(), domains.end(), domain) == domains.end()) domains.push_back(domain);
    if (std::find(thread_counts.begin(), thread_counts.end(), threads) == thread_counts.end()) {
      thread_counts.push_back(threads);
    }
    for (int m = 0; m < 3; ++m) {
      const int v = column(kMeasures[m]), se = column(absl::StrCat(kMeasures[m], "_se"));
      Point p{x, 0, 0};
      if (v < 0 || !absl::SimpleAtod(cells[v], &p.y)) continue;
      if (se >= 0) absl::SimpleAtod(cells[se], &p.se);
      series[m][domain][threads].push_back(p);
    }
  }
  if (domains.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no rows"));
  std::sort(thread_counts.begin(), thread_counts.end());
  const int header_h = 54;
  cv::Mat image(header_h + kPanelH * static_cast<int>(domains.size()), 3 * kPanelW, CV_8UC3,
                cv::Scalar(255, 255, 255));
  Text(image, absl::GetFlag(FLAGS_title), {12, 20}, 0.55);
  int legend_x = 12;
  for (size_t i = 0; i < thread_counts.size(); ++i) {
    const cv::Scalar c = kLineColours[i % 4];
    cv::line(image, {legend_x, 38}, {legend_x + 24, 38}, c, 2, cv::LINE_AA);
    const std::string name = absl::StrCat(thread_counts[i], thread_counts[i] == 1 ? " thread" : " threads");
    Text(image, name, {legend_x + 30, 42}, 0.45);
    legend_x += 130;
  }
  Text(image, absl::StrCat("x: ", absl::GetFlag(FLAGS_x_label), " (log scale); whiskers: 1 s.e."),
       {legend_x + 20, 42}, 0.45);
  for (size_t d = 0; d < domains.size(); ++d) {
    for (int m = 0; m < 3; ++m) {
      const auto& lines = series[m][domains[d]];
      if (lines.empty()) continue;
      for (auto& [threads, points] : series[m][domains[d]]) {
        std::sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
      }
      DrawPanel(image, {m * kPanelW, header_h + static_cast<int>(d) * kPanelH},
                absl::StrCat(domains[d], ": ", kMeasureNames[m]), lines);
    }
  }
  if (!cv::imwrite(out, image)) return absl::InternalError(absl::StrCat("cannot write ", out));
  return absl::OkStatus();
}

}  // namespace

int main(int argc, char** argv) {
  return vts::RunMain("vts-curves", argc, argv,
                      "Draws anytime curves from a tab-separated table into a PNG.", Run);
}
