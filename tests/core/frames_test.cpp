#include "core/frames.hpp"

#include <gtest/gtest.h>

namespace crawlbench::core {
namespace {

TEST(Frames, RpyRoundTrip) {
  for (double roll : {-0.4, 0.0, 0.3}) {
    for (double pitch : {-1.0, 0.0, 0.7}) {
      for (double yaw : {-2.5, 0.0, 1.2}) {
        const RollPitchYaw rpy = rpy_from_rotation(rotation_from_rpy(roll, pitch, yaw));
        EXPECT_NEAR(rpy.roll, roll, 1e-12);
        EXPECT_NEAR(rpy.pitch, pitch, 1e-12);
        EXPECT_NEAR(rpy.yaw, yaw, 1e-12);
      }
    }
  }
}

TEST(Frames, PositivePitchIsNoseDown) {
  // REP 103: x forward; a positive rotation about y turns +x towards -z.
  const Vec3 nose_W = rotation_from_rpy(0.0, 0.3, 0.0) * Vec3::UnitX();
  EXPECT_LT(nose_W.z(), 0.0);
}

TEST(Frames, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(0.25), 0.25, 1e-12);
}

}  // namespace
}  // namespace crawlbench::core
