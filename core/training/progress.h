// File: progress.h
// Progress: a one-line progress bar on stderr ("[#####     ] 1200/4000  31.2 steps/s  ETA 1m30s
// <message>"), redrawn at most four times a second so that it costs nothing in a training loop.
// Disabled instances print nothing, which keeps tests and CI logs quiet.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace vts::training {

class Progress {
 public:
  Progress(int total, bool enabled, int first = 0)
      : total_(total), enabled_(enabled), start_(Clock::now()), first_(first) {}

  void Update(int done, const std::string& message) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const double rate = seconds > 0 ? (done - first_) / seconds : 0.0;
    const int eta = rate > 0 ? static_cast<int>((total_ - done) / rate) : 0;
    constexpr int kWidth = 24;
    const int filled = total_ > 0 ? kWidth * done / total_ : kWidth;
    std::fprintf(stderr, "\r[%s%s] %d/%d %6.1f steps/s ETA %dm%02ds  %s   ",
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(), done,
                 total_, rate, eta / 60, eta % 60, message.c_str());
  }
  void Finish() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  using Clock = std::chrono::steady_clock;
  int total_;
  bool enabled_;
  Clock::time_point start_, last_{};
  int first_;
};

}  // namespace vts::training
