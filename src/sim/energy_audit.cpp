#include "sim/energy_audit.hpp"

#include <algorithm>

namespace crawlbench::sim {

EnergyAudit::EnergyAudit(EnergyAuditParams params) : params_(params) {}

void EnergyAudit::add(double time_s, const std::vector<BodyEnergy>& bodies,
                      double actuator_work_J) {
  energy_J_ = 0.0;
  for (const BodyEnergy& b : bodies) energy_J_ += b.total();
  work_J_ = actuator_work_J;
  const double residual = energy_J_ - work_J_;
  // Sliding-window minimum of the residual: drop samples that left the window, then samples
  // that can never again be the minimum (not lower than the new one). Their body vectors go
  // back to the pool, so a long trial does not allocate per step.
  const auto recycle = [this](Sample& sample) { pool_.push_back(std::move(sample.bodies)); };
  while (!window_.empty() && window_.front().time_s < time_s - params_.window_s - 1e-12) {
    recycle(window_.front());
    window_.pop_front();
  }
  while (!window_.empty() && window_.back().residual_J >= residual) {
    recycle(window_.back());
    window_.pop_back();
  }
  const Sample* minimum = window_.empty() ? nullptr : &window_.front();
  const double injection = minimum ? residual - minimum->residual_J : 0.0;
  if (injection > largest_J_) {
    largest_J_ = injection;
    largest_time_s_ = time_s;
  }
  if (injection > params_.tolerance_J) {
    if (!open_) {
      injections_.emplace_back();
      injections_.back().start_s = time_s;
      open_ = true;
    }
    EnergyInjection& episode = injections_.back();
    if (injection > episode.injection_J) {
      episode.injection_J = injection;
      episode.peak_s = time_s;
      episode.reference_s = minimum->time_s;
      const auto gain = [&](size_t i) {
        return i < minimum->bodies.size() ? bodies[i].total() - minimum->bodies[i].total() : 0.0;
      };
      episode.bodies.clear();
      for (size_t i = 0; i < bodies.size(); ++i) {
        if (gain(i) > 0) episode.bodies.push_back(static_cast<int>(i));
      }
      std::stable_sort(episode.bodies.begin(), episode.bodies.end(),
                       [&](int a, int b) { return gain(a) > gain(b); });
    }
  } else {
    open_ = false;
  }
  Sample sample{time_s, residual, {}};
  if (!pool_.empty()) {
    sample.bodies = std::move(pool_.back());
    pool_.pop_back();
  }
  sample.bodies.assign(bodies.begin(), bodies.end());
  window_.push_back(std::move(sample));
}

}  // namespace crawlbench::sim
