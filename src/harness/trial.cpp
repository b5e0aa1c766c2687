#include "harness/trial.hpp"

namespace crawlbench::harness {

TrialResult result_from_observer(const MetricsObserver& observer, bool record_trajectory) {
  TrialResult r;
  r.outcome = observer.outcome().value_or(Outcome::kError);
  r.message = observer.outcome() ? observer.message() : "the trial ended without an outcome";
  r.flags = observer.flags();
  r.metrics = observer.metrics();
  if (record_trajectory) r.trajectory = observer.trajectory();
  return r;
}

}  // namespace crawlbench::harness
