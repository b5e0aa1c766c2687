#pragma once
// Happens-before edges that ThreadSanitizer cannot see on its own, for scripts/sanitize.sh
// thread. Without TSan everything here is an empty inline function.
//
// oneTBB hands tasks to its worker threads, and tells the caller they are done, inside
// libtbb. Debian's libtbb is not instrumented, so TSan sees neither edge and reports every
// write of the caller read by a task (the trial list, the options, the scene) and every write
// of a task read by the caller afterwards as a race. ParallelHandOff states the two edges
// oneTBB guarantees, and no more: the caller's writes before the algorithm happen before each
// task body, and each task body happens before the caller goes on past the algorithm. It adds
// no edge between two task bodies, so a race between tasks is still reported.
// tests/sanitizers/README.md says why this and not a suppressions file.

#if defined(__SANITIZE_THREAD__)
#define CRAWLBENCH_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CRAWLBENCH_TSAN 1
#endif
#endif

#ifdef CRAWLBENCH_TSAN
#include <sanitizer/tsan_interface.h>
#endif

namespace crawlbench::core {

// Declare one right before handing work to a parallel algorithm and destroy it right after the
// algorithm returned; open a task() at the top of every task body:
//   {
//     const core::ParallelHandOff hand_off;
//     tbb::parallel_for(range, [&](auto& r) { const auto task = hand_off.task(); ... });
//   }
class ParallelHandOff {
 public:
  ParallelHandOff() noexcept { release(&to_tasks_); }
  ~ParallelHandOff() { acquire(&to_caller_); }
  ParallelHandOff(const ParallelHandOff&) = delete;
  ParallelHandOff& operator=(const ParallelHandOff&) = delete;

  class Task {
   public:
    explicit Task(const ParallelHandOff& hand_off) noexcept : hand_off_(hand_off) {
      acquire(&hand_off_.to_tasks_);
    }
    ~Task() { release(&hand_off_.to_caller_); }
    Task(const Task&) = delete;
    Task& operator=(const Task&) = delete;

   private:
    const ParallelHandOff& hand_off_;
  };
  [[nodiscard]] Task task() const noexcept { return Task(*this); }

 private:
#ifdef CRAWLBENCH_TSAN
  static void release(const void* address) noexcept { __tsan_release(const_cast<void*>(address)); }
  static void acquire(const void* address) noexcept { __tsan_acquire(const_cast<void*>(address)); }
#else
  static void release(const void*) noexcept {}
  static void acquire(const void*) noexcept {}
#endif
  // Only their addresses matter: TSan keys its synchronisation objects by address.
  char to_tasks_ = 0;
  char to_caller_ = 0;
};

}  // namespace crawlbench::core
