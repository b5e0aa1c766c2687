#include "batch/trial.hpp"

namespace crawlbench::batch {

std::unique_ptr<core::ConfigDocument> load_trial_document(const Trial& trial) {
  auto document = core::ConfigDocument::load_string(trial.resolved_yaml, "trial " + trial.id);
  if (trial.key_locations) {
    document->set_key_origins([locations = trial.key_locations](
                                  const std::string& key_path) -> std::optional<core::KeyOrigin> {
      // The key itself, else the nearest enclosing key the user wrote (an unknown key inside
      // a block written elsewhere, a list element).
      for (std::string path = key_path; !path.empty();) {
        auto it = locations->find(path);
        if (it != locations->end()) return it->second;
        const size_t cut = path.find_last_of(".[");
        if (cut == std::string::npos) break;
        path.resize(cut);
      }
      return std::nullopt;
    });
  }
  return document;
}

TrialResult result_from_observer(const MetricsObserver& observer, bool record_trajectory) {
  TrialResult r;
  r.outcome = observer.outcome().value_or(Outcome::kError);
  r.message = observer.outcome() ? observer.message() : "the trial ended without an outcome";
  r.flags = observer.flags();
  r.metrics = observer.metrics();
  if (record_trajectory) r.trajectory = observer.trajectory();
  return r;
}

}  // namespace crawlbench::batch
