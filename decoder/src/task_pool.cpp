#include "task_pool.h"

namespace stereocast::detail {

TaskPool::TaskPool(int threads) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

TaskPool::~TaskPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void TaskPool::run_batch(const Batch& batch) {
  if (batch.count <= 0) return;
  {
    std::unique_lock lock(mutex_);
    finished_.wait(lock, [&] { return active_ == 0; });
    batch_ = batch;
    done_ = 0;
    next_.store(0, std::memory_order_relaxed);
    ++generation_;
  }
  wake_.notify_all();
  const int finished = drain(batch, 0);
  std::unique_lock lock(mutex_);
  done_ += finished;
  finished_.wait(lock, [&] { return done_ == batch.count; });
}

// Claims and runs tasks of `batch` until none is left; returns how many it ran.
int TaskPool::drain(const Batch& batch, int thread) {
  int finished = 0;
  for (int i; (i = next_.fetch_add(1, std::memory_order_relaxed)) < batch.count; ++finished)
    batch.call(batch.task, i, thread);
  return finished;
}

void TaskPool::work(int thread) {
  long seen = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    const Batch batch = batch_;
    ++active_;
    lock.unlock();
    const int finished = drain(batch, thread);
    lock.lock();
    done_ += finished;
    --active_;
    finished_.notify_all();
  }
}

}  // namespace stereocast::detail
