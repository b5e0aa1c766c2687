#include <gtest/gtest.h>

#include "climb_script.hpp"
namespace crawlbench::sim {
TEST(Explore, Steps) {
  PhysicsConfig c;
  for (double h : {0.20, 0.24, 0.26, 0.28, 0.30, 0.34}) {
    for (auto s : {testing::Script::kFlat, testing::Script::kFrontRaisedThenLowered}) {
      auto r = testing::climb_step(h, s, c);
      std::printf("h %.2f %s: climbed %d div %d x %.3f z %.3f pitch %.1f deg t %.1f\n", h,
                  s == testing::Script::kFlat ? "flat  " : "script", r.climbed, r.diverged,
                  r.final_x, r.final_z, core::rad_to_deg(r.max_pitch), r.time_s);
    }
  }
}
}  // namespace crawlbench::sim
