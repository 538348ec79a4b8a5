#include "core/util/thread_team.h"

namespace vts {

ThreadTeam::ThreadTeam(int size) {
  helpers_.reserve(size > 1 ? size - 1 : 0);
  for (int i = 1; i < size; ++i) helpers_.emplace_back([this, i] { Serve(i); });
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void ThreadTeam::Run(int members, absl::FunctionRef<void(int)> job) {
  if (members > size()) members = size();
  if (members > 1) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &job;
      members_ = members;
      pending_ = members - 1;
      ++generation_;
    }
    start_.notify_all();
  }
  job(0);
  if (members <= 1) return;
  std::unique_lock<std::mutex> lock(mutex_);
  finished_.wait(lock, [this] { return pending_ == 0; });
  job_ = nullptr;
}

void ThreadTeam::Serve(int index) {
  uint64_t seen = 0;
  while (true) {
    const absl::FunctionRef<void(int)>* job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      if (index >= members_) continue;  // this job needs fewer helpers
      job = job_;
    }
    (*job)(index);
    std::lock_guard<std::mutex> lock(mutex_);
    if (--pending_ == 0) finished_.notify_one();
  }
}

}  // namespace vts
