// File: latency_histogram.cc
#include "client/latency_histogram.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/util/percentile.h"

namespace vts::client {
namespace {

constexpr int kWidth = 900;
constexpr int kPanelHeight = 260;
constexpr int kLeft = 70, kRight = 20, kTop = 40, kBottom = 40;
constexpr int kBins = 48;
const cv::Scalar kInk(40, 40, 40), kBar(180, 120, 60), kMark(40, 40, 200), kGrid(225, 225, 225);

void Text(cv::Mat& image, const std::string& text, cv::Point at, double scale = 0.45,
          cv::Scalar color = kInk) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

void DrawPanel(cv::Mat& panel, const std::string& rpc, const std::vector<double>& ms) {
  const int plot_w = kWidth - kLeft - kRight, plot_h = kPanelHeight - kTop - kBottom;
  const cv::Rect plot(kLeft, kTop, plot_w, plot_h);
  if (ms.empty()) {
    Text(panel, absl::StrCat(rpc, ": no successful calls"), {kLeft, kTop - 12}, 0.55);
    return;
  }
  // Whole decades around the data: the axis reads 0.1, 1, 10, 100 ms.
  const auto [lo_it, hi_it] = std::minmax_element(ms.begin(), ms.end());
  const double lo = std::floor(std::log10(std::max(*lo_it, 1e-3)));
  double hi = std::ceil(std::log10(std::max(*hi_it, 1e-3)));
  if (hi <= lo) hi = lo + 1;
  std::vector<int> counts(kBins, 0);
  for (double v : ms) {
    const double f = (std::log10(std::max(v, 1e-3)) - lo) / (hi - lo);
    counts[std::clamp(static_cast<int>(f * kBins), 0, kBins - 1)]++;
  }
  const int peak = *std::max_element(counts.begin(), counts.end());
  auto x_of = [&](double value_ms) {
    const double f = (std::log10(std::max(value_ms, 1e-3)) - lo) / (hi - lo);
    return kLeft + static_cast<int>(std::clamp(f, 0.0, 1.0) * plot_w);
  };
  for (double d = lo; d <= hi; d += 1) {
    const int x = x_of(std::pow(10.0, d));
    cv::line(panel, {x, kTop}, {x, kTop + plot_h}, kGrid, 1);
    Text(panel, absl::StrFormat("%g", std::pow(10.0, d)), {x - 10, kTop + plot_h + 18});
  }
  for (int b = 0; b < kBins; ++b) {
    if (counts[b] == 0) continue;
    const int x0 = kLeft + b * plot_w / kBins, x1 = kLeft + (b + 1) * plot_w / kBins - 1;
    const int h = static_cast<int>(static_cast<double>(counts[b]) / peak * plot_h);
    cv::rectangle(panel, {x0, kTop + plot_h - h}, {x1, kTop + plot_h}, kBar, cv::FILLED);
  }
  cv::rectangle(panel, plot, kInk, 1);
  Text(panel, absl::StrCat(peak), {8, kTop + 10});
  Text(panel, "0", {8, kTop + plot_h});
  Text(panel, "calls", {8, kTop + plot_h / 2});
  Text(panel, "latency ms (log scale)", {kLeft + plot_w / 2 - 80, kPanelHeight - 4});
  for (double q : {50.0, 90.0, 99.0}) {
    const int x = x_of(Percentile(ms, q));
    cv::line(panel, {x, kTop}, {x, kTop + plot_h}, kMark, 1);
    Text(panel, absl::StrFormat("p%g", q), {x + 3, kTop + 14}, 0.4, kMark);
  }
  Text(panel,
       absl::StrFormat("%s: %zu ok calls, p50 %.2f ms, p90 %.2f ms, p99 %.2f ms", rpc, ms.size(),
                       Percentile(ms, 50), Percentile(ms, 90), Percentile(ms, 99)),
       {kLeft, kTop - 12}, 0.55);
}

}  // namespace

absl::Status WriteLatencyHistogram(const std::string& path, const std::string& title,
                                   const std::map<std::string, std::vector<double>>& ms_by_rpc) {
  const int panels = std::max<int>(1, ms_by_rpc.size());
  cv::Mat image(30 + panels * kPanelHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(image, title, {10, 20}, 0.55);
  int row = 0;
  for (const auto& [rpc, ms] : ms_by_rpc) {
    cv::Mat panel = image(cv::Rect(0, 30 + row++ * kPanelHeight, kWidth, kPanelHeight));
    DrawPanel(panel, rpc, ms);
  }
  bool written = false;
  try {
    written = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    return absl::UnavailableError(absl::StrCat("cannot write the histogram '", path, "': ", e.what()));
  }
  if (!written) return absl::UnavailableError(absl::StrCat("cannot write the histogram '", path, "'"));
  return absl::OkStatus();
}

}  // namespace vts::client
