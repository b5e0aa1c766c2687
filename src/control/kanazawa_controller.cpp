#include "control/kanazawa_controller.hpp"

#include <algorithm>
#include <cmath>

#include "control/kanazawa_equations.hpp"
#include "perception/terrain_map.hpp"

namespace crawlbench::control {

using perception::Layer;

KanazawaController::KanazawaController(KanazawaParams params, Variant variant)
    : params_(std::move(params)), variant_(variant), map_builder_(params_.grid_map) {}

std::string_view KanazawaController::name() const {
  return variant_ == Variant::kFull ? "kanazawa2025" : "synchronized_2d";
}

void KanazawaController::reset() {
  started_ = false;
  pitch_prev_ = roll_prev_ = 0.0;
  mode_ = Mode::kDriving;
  mode_since_s_ = 0.0;
  last_output_.reset();
}

Mode KanazawaController::select_mode(const perception::GridMap& map, const ReferencePoints& r,
                                     double time_s) {
  const PoseControlParams& p = params_.pose_control;
  // Eq. 15: the traversal mask at the predicted centre (nearest cell; no data: driving).
  const double x = r.center_B.x(), y = r.center_B.y();
  Mode wanted =
      map.at(Layer::kTraversalMask, x, y).value_or(0.0) > 0.5 ? Mode::kTraversing : Mode::kDriving;
  // Optional hysteresis (deviation): once traversing, stay while h_d_ref > d_th_trav − margin.
  if (mode_ == Mode::kTraversing && wanted == Mode::kDriving && p.mode_hysteresis_m > 0.0) {
    const double d = map.at(Layer::kReferenceDiff, x, y).value_or(0.0);
    if (d > params_.grid_map.traverse_threshold_m - p.mode_hysteresis_m) {
      wanted = Mode::kTraversing;
    }
  }
  // Optional dwell (deviation): keep a mode at least mode_min_dwell_s after switching to it.
  if (wanted != mode_ && started_ && time_s - mode_since_s_ < p.mode_min_dwell_s) wanted = mode_;
  if (wanted != mode_) {
    mode_ = wanted;
    mode_since_s_ = time_s;
  }
  return mode_;
}

ControlOutput KanazawaController::tick(const ControlInput& in) {
  const Kinematics& k = in.kinematics ? *in.kinematics : params_.kinematics;
  const PoseControlParams& p = params_.pose_control;
  if (in.cloud == nullptr) {
    // No map this tick: hold the previous targets (or the measured joints at the start).
    if (last_output_) return *last_output_;
    ControlOutput hold;
    hold.joint_targets_rad = in.joint_angles_rad;
    return hold;
  }
  if (!started_) {
    // The smoothing memory starts at the measured attitude, so the first targets do not pull
    // a tilted robot towards 0.
    pitch_prev_ = in.pitch_rad;
    roll_prev_ = in.roll_rad;
    mode_since_s_ = in.time_s;
  }
  const bool planar = variant_ == Variant::kSynchronized2d;

  // §4.2: the map in B (at the joint centre O).
  const perception::DilationShape shape{k.pulley_radius_m, k.flipper_width_m};
  auto map = std::make_shared<perception::GridMap>(
      map_builder_.build(*in.cloud, in.roll_rad, in.pitch_rad, k.joint_centre_R, shape));
  if (planar) {
    // The centre-line profile, extruded across the map.
    perception::LayerData& elev = map->layer(Layer::kElevation);
    const int c_y = (map->geometry().size_y() - 1) / 2;
    for (int j = 0; j < elev.cols(); ++j) elev.col(j) = elev.col(c_y);
    perception::compute_reference_layers(*map, params_.grid_map);
  }

  // §4.3.1.
  const double dt = p.lookahead_s;
  const ReferencePoints ref = reference_points(*map, in.command, dt, in.roll_rad, in.pitch_rad, k);
  const Mode mode = select_mode(*map, ref, in.time_s);

  // §4.3.2.
  BodyPoseTarget target;
  target.p_B = ref.center_B;
  if (mode == Mode::kTraversing) {
    target.raw_pitch_rad = traversing_pitch(ref.h_ref_front, ref.h_ref_back, k.body_length_m);
    target.raw_roll_rad = planar ? 0.0 : p.traverse_roll_gain * in.roll_rad;
    target.p_B.z() += traversing_height_offset(target.raw_pitch_rad, target.raw_roll_rad, k, p);
  } else {
    const DrivingAngles a = driving_angles(*map, ref, k, p);
    target.raw_pitch_rad = a.pitch_rad;
    target.raw_roll_rad = planar ? 0.0 : a.roll_rad;
  }
  // Eqs. 22-23 (in traversing mode too unless configured as printed).
  if (mode == Mode::kDriving || p.smooth_in_traversing) {
    target.pitch_rad = smooth(target.raw_pitch_rad, pitch_prev_, p.alpha_pitch);
    target.roll_rad = smooth(target.raw_roll_rad, roll_prev_, p.alpha_roll);
  } else {
    target.pitch_rad = target.raw_pitch_rad;
    target.roll_rad = target.raw_roll_rad;
  }
  pitch_prev_ = target.pitch_rad;
  roll_prev_ = target.roll_rad;
  // The heading change over the look-ahead: Algorithm 1's T_{R→B} turns with the robot.
  target.yaw_rad = planar ? 0.0 : in.command.omega_radps * dt;

  // §4.4, Algorithm 1.
  FlipperPoseInB pose;
  if (p.flipper_pose == FlipperPose::kTarget) {
    pose.p_B = target.p_B;
    pose.R_BR =
        core::rotation_from_rpy(planar ? 0.0 : target.roll_rad, target.pitch_rad, target.yaw_rad);
    pose.pitch_rad = target.pitch_rad;
  } else {
    pose.p_B = core::Vec3::Zero();
    pose.R_BR = core::rot_y(in.pitch_rad) * core::rot_x(planar ? 0.0 : in.roll_rad);
    pose.pitch_rad = in.pitch_rad;
  }
  ControlOutput out;
  for (Flipper f : kFlippers) {
    const int i = static_cast<int>(f);
    if (planar && !is_left(f)) continue;
    out.introspection.flippers[i] = search_flipper(*map, pose, f, k, p);
  }
  if (planar) {
    out.introspection.flippers[static_cast<int>(Flipper::kRF)] =
        out.introspection.flippers[static_cast<int>(Flipper::kLF)];
    out.introspection.flippers[static_cast<int>(Flipper::kRB)] =
        out.introspection.flippers[static_cast<int>(Flipper::kLB)];
  }
  for (int i = 0; i < 4; ++i) {
    // Deviation (the paper assumes a dense cloud): a search that touched nothing but crossed
    // cells without data does not know the terrain is out of reach, so the flipper holds its
    // previous target (the measured angle on the first tick) instead of going to the lowest
    // angle. Measured with lidar_accumulated: a LiDAR on the body sees no ground within
    // about 0.8-1 m, every flipper went to -70 deg at the start, the robot stood on its
    // flipper tips (origin 0.085 -> 0.35 m), the LiDAR rose and saw no ground within the
    // 2 m crop at all, and the map stayed empty.
    const double chosen =
        out.introspection.flippers[i].unknown
            ? (last_output_ ? last_output_->joint_targets_rad[i] : in.joint_angles_rad[i])
            : out.introspection.flippers[i].joint_angle_rad;
    out.joint_targets_rad[i] = std::clamp(chosen, -p.joint_limit_rad, p.joint_limit_rad);
  }
  out.mode = mode;
  out.introspection.target = target;
  out.introspection.reference = ref;
  out.introspection.map = std::move(map);
  started_ = true;
  last_output_ = out;
  return out;
}

}  // namespace crawlbench::control
