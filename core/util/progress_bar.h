// File: progress_bar.h
// ProgressBar: a one-line progress display for long work (training, evaluations), written to
// stderr with a carriage return: done/total, rate, ETA and a caller-supplied status text. Silent
// when stderr is not a terminal unless forced, so logs and CI output stay readable.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace vts {

class ProgressBar {
 public:
  ProgressBar(std::string label, int64_t total, bool force = false);
  ~ProgressBar();

  // Records `done` units finished; redraws at most ~10 times a second.
  void Update(int64_t done, const std::string& status = "");
  void Finish(const std::string& status = "");

 private:
  void Draw(int64_t done, const std::string& status);

  std::string label_;
  int64_t total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace vts
