#include "sim/robot_bodies.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "sim/belt_contact.hpp"
#include "sim/bullet_convert.hpp"
#include "sim/hull_shape.hpp"

namespace crawlbench::sim {

RobotPart contact_part(const ChildInfo& child, const core::Vec3& axis_W,
                       const core::Vec3& n_out_W) {
  if (child.belt) {
    const bool rim = !on_belt_surface(axis_W, n_out_W);
    if (child.main_belt) return rim ? RobotPart::kHull : RobotPart::kMainBelt;
    return rim ? RobotPart::kFlipperSide : RobotPart::kFlipperBelt;
  }
  if (child.sensor) return RobotPart::kSensor;
  if (child.flipper) return RobotPart::kFlipperSide;
  return RobotPart::kHull;
}

RobotBodies::RobotBodies(const robot::RobotModel& model, const core::Pose& X_WR,
                         const std::array<double, 4>& q0, double collision_margin_m,
                         double servo_period_s, btDynamicsWorld& world)
    : world_(world) {
  const size_t n_links = model.links.size();
  // Group links joined by fixed joints into bodies; parents precede children in `links`.
  std::vector<int> group(n_links, -1);
  std::vector<core::Pose> X_GL(n_links, core::Pose::Identity());
  std::vector<int> group_root;
  for (size_t i = 0; i < n_links; ++i) {
    int j = model.links[i].parent_joint;
    if (j >= 0 && model.joints[j].type == robot::JointType::kFixed) {
      int parent = model.joints[j].parent_link;
      group[i] = group[parent];
      X_GL[i] = X_GL[parent] * model.joints[j].X_PJ;
    } else {
      if (j >= 0 && model.joints[j].type == robot::JointType::kPrismatic) {
        throw core::InputError("sim::World: joint '" + model.joints[j].name +
                               "': prismatic joints are not simulated");
      }
      group[i] = static_cast<int>(group_root.size());
      group_root.push_back(static_cast<int>(i));
    }
  }
  // Which flipper (if any) owns each group.
  std::vector<int> flipper_of_group(group_root.size(), -1);
  for (int f = 0; f < 4; ++f) {
    int j = model.flipper_joints[f];
    if (j >= 0) flipper_of_group[group[model.joints[j].child_link]] = f;
  }
  std::vector<double> q(model.joints.size(), 0.0);
  for (int f = 0; f < 4; ++f) {
    if (model.flipper_joints[f] >= 0) q[model.flipper_joints[f]] = q0[f];
  }
  const std::vector<core::Pose> X_RL = model.link_poses_root(q);

  body_of_link = group;
  X_PL.assign(n_links, core::Pose::Identity());
  bodies.resize(group_root.size());
  for (size_t g = 0; g < group_root.size(); ++g) {
    BodyInfo& b = bodies[g];
    b.root_link = group_root[g];
    double m = 0;
    core::Vec3 com = core::Vec3::Zero();
    for (size_t i = 0; i < n_links; ++i) {
      if (group[i] != static_cast<int>(g)) continue;
      m += model.links[i].mass_kg;
      com += model.links[i].mass_kg * (X_GL[i] * model.links[i].com_L);
    }
    core::Mat3 I = core::Mat3::Zero();
    if (m > 0) {
      com /= m;
      for (size_t i = 0; i < n_links; ++i) {
        if (group[i] != static_cast<int>(g)) continue;
        const auto& link = model.links[i];
        const core::Mat3 R = X_GL[i].linear();
        const core::Vec3 d = X_GL[i] * link.com_L - com;
        I += R * link.inertia_L * R.transpose() +
             link.mass_kg * (d.squaredNorm() * core::Mat3::Identity() - d * d.transpose());
      }
    } else if (g == 0) {
      throw core::InputError("sim::World: the robot's root body has no mass");
    } else {
      m = kMasslessLinkMass_kg;
      I = kMasslessLinkInertia_kgm2 * core::Mat3::Identity();
    }
    Eigen::SelfAdjointEigenSolver<core::Mat3> eig(I);
    core::Mat3 V = eig.eigenvectors();
    if (V.determinant() < 0) V.col(2) = -V.col(2);
    core::Vec3 principal = eig.eigenvalues().cwiseMax(kMinPrincipalInertia_kgm2);
    b.X_GP.linear() = V;
    b.X_GP.translation() = com;
    const core::Pose X_PG = b.X_GP.inverse();

    b.compound = std::make_unique<btCompoundShape>(false);
    // Per belt of this body, its convex pieces' points in P (for their seams) and their children.
    std::vector<std::vector<std::vector<core::Vec3>>> belt_piece_points(model.belts.size());
    std::vector<std::vector<size_t>> belt_piece_children(model.belts.size());
    for (size_t i = 0; i < n_links; ++i) {
      if (group[i] != static_cast<int>(g)) continue;
      X_PL[i] = X_PG * X_GL[i];
      bool is_sensor = std::find(model.sensor_links.begin(), model.sensor_links.end(),
                                 static_cast<int>(i)) != model.sensor_links.end();
      const auto& link = model.links[i];
      for (size_t c = 0; c < link.collisions.size(); ++c) {
        const auto& s = link.collisions[c];
        std::unique_ptr<btCollisionShape> shape;
        switch (s.kind) {
          case robot::ShapeKind::kBox: {
            auto box = std::make_unique<btBoxShape>(to_bt(s.box_size_m / 2));
            box->initializePolyhedralFeatures();
            box->setMargin(collision_margin_m);
            shape = std::move(box);
            break;
          }
          case robot::ShapeKind::kCylinder: {
            auto cyl = std::make_unique<btCylinderShapeZ>(
                btVector3(s.radius_m, s.radius_m, s.length_m / 2));
            cyl->setMargin(collision_margin_m);
            shape = std::move(cyl);
            break;
          }
          case robot::ShapeKind::kSphere:
            shape = std::make_unique<btSphereShape>(s.radius_m);
            break;
          case robot::ShapeKind::kConvexMesh:
            shape = std::make_unique<ClimbingHullShape>(s.hull_points_S, collision_margin_m);
            break;
        }
        b.compound->addChildShape(to_bt(X_PL[i] * s.X_LS), shape.get());
        ChildInfo info;
        info.link = static_cast<int>(i);
        if (flipper_of_group[g] >= 0) info.flipper = flipper_of_group[g];
        info.sensor = is_sensor;
        for (size_t k = 0; k < model.belts.size(); ++k) {
          const auto& belt = model.belts[k];
          if (belt.link != static_cast<int>(i)) continue;
          if (std::find(belt.collisions.begin(), belt.collisions.end(), static_cast<int>(c)) ==
              belt.collisions.end()) {
            continue;
          }
          info.belt = k;
          info.main_belt = belt.config.kind == robot::BeltKind::kMain;
          info.side = belt.config.side == robot::Side::kLeft ? 0 : 1;
          info.axis_P = to_bt(X_PL[i].linear() * belt.config.axis_L);
          if (s.kind == robot::ShapeKind::kConvexMesh) {
            std::vector<core::Vec3> points_P;
            for (const core::Vec3& p_S : s.hull_points_S)
              points_P.push_back(X_PL[i] * s.X_LS * p_S);
            belt_piece_points[k].push_back(std::move(points_P));
            belt_piece_children[k].push_back(b.children.size());
          }
        }
        b.children.push_back(info);
        shapes.push_back(std::move(shape));
      }
    }
    for (size_t k = 0; k < model.belts.size(); ++k) {
      if (belt_piece_points[k].size() < 2) continue;
      std::vector<BeltPieceSeams> seams = belt_seams(belt_piece_points[k]);
      for (size_t piece = 0; piece < seams.size(); ++piece) {
        b.children[belt_piece_children[k][piece]].seams = std::move(seams[piece]);
      }
    }
    if (b.compound->getNumChildShapes() == 0) {
      // A body without collision geometry still needs a shape for Bullet; it never touches.
      auto empty = std::make_unique<btEmptyShape>();
      b.compound->addChildShape(btTransform::getIdentity(), empty.get());
      b.children.push_back(ChildInfo{});
      shapes.push_back(std::move(empty));
    }
    btRigidBody::btRigidBodyConstructionInfo ci(m, nullptr, b.compound.get(), to_bt(principal));
    b.body = std::make_unique<btRigidBody>(ci);
    b.body->setWorldTransform(to_bt(X_WR * X_RL[b.root_link] * b.X_GP));
    b.body->setUserIndex(static_cast<int>(g));
    b.body->setUserIndex2(kTagRobot);
    b.body->setFriction(1.0);
    b.body->setActivationState(DISABLE_DEACTIVATION);
    world_.addRigidBody(b.body.get());
    mass_kg += m;
  }

  hinge_of_joint.assign(model.joints.size(), std::nullopt);
  for (size_t j = 0; j < model.joints.size(); ++j) {
    const auto& joint = model.joints[j];
    if (joint.type == robot::JointType::kFixed) continue;
    HingeInfo h;
    h.joint = static_cast<int>(j);
    h.body_a = group[joint.parent_link];
    h.body_b = group[joint.child_link];
    core::Pose R_align = core::Pose::Identity();
    R_align.linear() =
        Eigen::Quaterniond::FromTwoVectors(core::Vec3::UnitZ(), joint.axis_J).toRotationMatrix();
    const core::Pose frame_a =
        bodies[h.body_a].X_GP.inverse() * X_GL[joint.parent_link] * joint.X_PJ * R_align;
    const core::Pose frame_b = X_PL[joint.child_link] * R_align;
    h.hinge = std::make_unique<btHingeConstraint>(*bodies[h.body_a].body, *bodies[h.body_b].body,
                                                  to_bt(frame_a), to_bt(frame_b), false);
    h.limited = joint.type == robot::JointType::kRevolute;
    h.lower = joint.lower;
    h.upper = joint.upper;
    h.servo =
        JointServo(model.config.joint_pd, joint.effort > 0 ? joint.effort : kUnlimitedEffort_Nm,
                   joint.velocity > 0 ? joint.velocity : kUnlimitedVelocity_radps, servo_period_s);
    if (h.limited) h.stop = std::make_unique<JointStop>(*h.hinge, kHingeSign, h.lower, h.upper);
    h.hinge->setJointFeedback(&h.feedback);
    hinges.push_back(std::move(h));
    hinge_of_joint[j] = hinges.size() - 1;
  }
  for (auto& h : hinges) {
    h.hinge->setJointFeedback(&h.feedback);  // addresses are stable now
    world_.addConstraint(h.hinge.get(), true);
    if (h.stop) world_.addConstraint(h.stop.get(), true);
  }
  for (int f = 0; f < 4; ++f) {
    if (model.flipper_joints[f] >= 0) flipper_hinge[f] = hinge_of_joint[model.flipper_joints[f]];
  }
}

RobotBodies::~RobotBodies() {
  for (auto& h : hinges) {
    if (h.stop) world_.removeConstraint(h.stop.get());
    world_.removeConstraint(h.hinge.get());
  }
  for (auto& b : bodies) world_.removeRigidBody(b.body.get());
}

}  // namespace crawlbench::sim
