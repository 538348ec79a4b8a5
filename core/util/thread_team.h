// File: thread_team.h
// ThreadTeam: a fixed set of helper threads that join the thread owning the team in one fork-join
// job at a time (the root-parallel tree search, core/planner/pft_dpw.h). The owner takes part as
// member 0, so a team of size n starts n − 1 threads once; between jobs they sleep on a condition
// variable, so a decision pays a wake-up per helper rather than a thread start.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/functional/function_ref.h"

namespace vts {

class ThreadTeam {
 public:
  explicit ThreadTeam(int size);  // size ≥ 1; 1 starts no thread
  ~ThreadTeam();                  // joins the helpers
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return static_cast<int>(helpers_.size()) + 1; }

  // Runs job(i) for every i in [0, members), member 0 on the calling thread and the others on
  // helpers, and returns once all have returned. 1 ≤ members ≤ size(). One caller at a time.
  void Run(int members, absl::FunctionRef<void(int)> job);

 private:
  void Serve(int index);

  std::mutex mutex_;
  std::condition_variable start_, finished_;
  uint64_t generation_ = 0;  // bumped by every Run
  int members_ = 0;
  int pending_ = 0;          // helpers of the current job still running
  const absl::FunctionRef<void(int)>* job_ = nullptr;
  bool stopping_ = false;
  std::vector<std::thread> helpers_;
};

}  // namespace vts
