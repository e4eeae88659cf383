// A fixed set of worker threads that run a batch of independent tasks and wait for all of
// them. Which thread runs which task is not fixed, so a task must not depend on it for its
// result (only for which scratch storage it borrows): the output is the same for any number
// of threads.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace stereocast::detail {

class TaskPool {
 public:
  // `threads` >= 1 counts the calling thread: threads − 1 workers are started.
  explicit TaskPool(int threads);
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls task(index, thread) for every index in [0, count) and returns when all are done;
  // `thread` in [0, threads()) names the running thread (0: the caller). Not reentrant.
  template <typename Task>
  void run(int count, Task&& task) {
    run_batch({&task,
               [](void* t, int index, int thread) { (*static_cast<Task*>(t))(index, thread); },
               count});
  }

 private:
  using Trampoline = void (*)(void* task, int index, int thread);
  struct Batch {
    void* task = nullptr;
    Trampoline call = nullptr;
    int count = 0;
  };
  void run_batch(const Batch& batch);
  void work(int thread);
  int drain(const Batch& batch, int thread);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  // Under mutex_: the current batch, its generation (changes when a new batch starts), the
  // tasks finished in it and the workers still inside it. A new batch starts only when no
  // worker is inside the previous one, so nobody claims its indices with stale parameters.
  Batch batch_;
  long generation_ = 0;
  int done_ = 0;
  int active_ = 0;
  bool stopping_ = false;
  std::atomic<int> next_{0};  // the next unclaimed index of the current batch
};

}  // namespace stereocast::detail
