#pragma once
/// What a worker keeps from one trial to its next, owned by the scheduler.
///
/// A trial that needs something expensive to set up and safe to reuse (an external
/// controller's child process) keeps it here instead of in a thread_local: the scheduler makes
/// one WorkerResources per worker, hands it to each trial the worker runs
/// (TrialContext::worker), and destroys it when the batch ends. Only one trial at a time
/// uses a worker's resources, so they need no locking. What is reused must not change a
/// trial's record: a reused resource is reset by the trial that takes it (an external child
/// gets `reset`), and a run with one worker and a run with eight give the same records.

#include <memory>
#include <typeindex>
#include <vector>

namespace crawlbench::batch {

class WorkerResources {
 public:
  WorkerResources() = default;
  /// Destroys the resources in the reverse order of their creation.
  ~WorkerResources() {
    while (!items_.empty()) items_.pop_back();
  }
  WorkerResources(const WorkerResources&) = delete;
  WorkerResources& operator=(const WorkerResources&) = delete;

  /// This worker's T, default-constructed by the first trial that asks for it.
  template <class T>
  T& get() {
    for (const Item& item : items_) {
      if (item.type == std::type_index(typeid(T))) return *static_cast<T*>(item.object.get());
    }
    // shared_ptr<void> keeps T's deleter, so that the list can hold resources of any type.
    items_.push_back({std::type_index(typeid(T)), std::make_shared<T>()});
    return *static_cast<T*>(items_.back().object.get());
  }

  /// How many resources this worker holds (for tests).
  size_t size() const { return items_.size(); }

 private:
  struct Item {
    std::type_index type;
    std::shared_ptr<void> object;
  };
  std::vector<Item> items_;
};

}  // namespace crawlbench::batch
