// The Bullet world of one crawler trial. Belt model: before every solve, each robot contact
// point on a belt gets its friction directions and a target tangential velocity (the belt
// speed along the belt), which btSequentialImpulseConstraintSolver honours with
// SOLVER_ENABLE_FRICTION_DIRECTION_CACHING (DESIGN.md, "Belts in Bullet").
#include "sim/world.hpp"

#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "sim/belt_contact.hpp"
#include "sim/belt_drive.hpp"
#include "sim/belt_seams.hpp"
#include "sim/bullet_convert.hpp"
#include "sim/energy_audit.hpp"
#include "sim/friction_solver.hpp"
#include "sim/joint_servo.hpp"
#include "sim/robot_bodies.hpp"
#include "sim/terrain_collision.hpp"

namespace crawlbench::sim {

namespace {

// Energy of one rigid body: translational and rotational kinetic, and gravity's potential
// (zero at z = 0 of W).
BodyEnergy body_energy(const btRigidBody& rb, double gravity) {
  BodyEnergy e;
  if (rb.getInvMass() <= 0) return e;
  const double m = 1.0 / rb.getInvMass();
  const btVector3 w_local = rb.getWorldTransform().getBasis().transpose() * rb.getAngularVelocity();
  const btVector3 I = rb.getLocalInertia();
  e.kinetic_J = 0.5 * m * rb.getLinearVelocity().length2() +
                0.5 * (I.x() * w_local.x() * w_local.x() + I.y() * w_local.y() * w_local.y() +
                       I.z() * w_local.z() * w_local.z());
  e.potential_J = m * gravity * rb.getCenterOfMassPosition().z();
  return e;
}

// A compliant contact: Bullet's implicit spring and damper along the normal.
void make_compliant(btManifoldPoint& cp, const PhysicsConfig& config) {
  cp.m_contactPointFlags |= BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING;
  cp.m_combinedContactStiffness1 = config.contact_stiffness_N_per_m;
  cp.m_combinedContactDamping1 = config.contact_damping_N_s_per_m;
}

// A contact of a belt piece near one of its seams takes the belt surface's normal there
// (sim/belt_seams.hpp): the terrain's point stays, the penetration is measured along the new
// normal and the robot's point moved to match, as TerrainCollision::fix_internal_edge does on
// the terrain's side. X_WP: the robot body's frame (its compound's).
void fix_belt_seam(btManifoldPoint& cp, bool robot_is_a, const btTransform& X_WP,
                   const BeltPieceSeams& seams) {
  constexpr double kSeamReach_m = 0.01;
  // normalWorldOnB points from B to A; the robot's outward normal points into the other body.
  const btVector3 n_out_W = robot_is_a ? -cp.m_normalWorldOnB : cp.m_normalWorldOnB;
  const btVector3 p_robot_W = robot_is_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
  const std::optional<core::Vec3> n_P =
      belt_seam_normal(seams, to_eigen(X_WP.invXform(p_robot_W)),
                       to_eigen(X_WP.getBasis().transpose() * n_out_W), kSeamReach_m);
  if (!n_P) return;
  const btVector3 n_new_W = X_WP.getBasis() * to_bt(*n_P);
  const btVector3 normal_on_b = robot_is_a ? -n_new_W : n_new_W;
  const double distance = (cp.getPositionWorldOnA() - cp.getPositionWorldOnB()).dot(normal_on_b);
  cp.m_normalWorldOnB = normal_on_b;
  cp.m_distance1 = distance;
  // Bullet's point on A is the one on B moved by the distance along the normal.
  if (robot_is_a) {
    cp.m_positionWorldOnA = cp.getPositionWorldOnB() + normal_on_b * distance;
    cp.m_localPointA = X_WP.invXform(cp.m_positionWorldOnA);
  } else {
    cp.m_positionWorldOnB = cp.getPositionWorldOnA() - normal_on_b * distance;
    cp.m_localPointB = X_WP.invXform(cp.m_positionWorldOnB);
  }
}

}  // namespace

/// Simulation islands joined by touching contacts only. Bullet's own manager joins every pair
/// whose broadphase boxes overlap, and the broadphase pads them by 5 cm: on a rubble field the
/// loose pieces then chain into one island with the robot, which never sleeps, so no piece
/// could sleep either (light rubble ran at 0.44x real time, 9x slower than with static pieces).
/// A piece that only lies near another, or near the robot, is not moved by it. This needs the
/// dispatcher's m_deterministicOverlappingPairs (set in World::Impl::build), so that islands
/// take no manifold without contact points: one would join two islands Bullet assumes apart.
class ContactIslandManager final : public btSimulationIslandManager {
 public:
  void updateActivationState(btCollisionWorld* world, btDispatcher* dispatcher) override {
    // Tags as Bullet's manager sets them (STATIC_SIMULATION_ISLAND_OPTIMIZATION): one per
    // dynamic object, in the order of the collision object array.
    int index = 0;
    btCollisionObjectArray& objects = world->getCollisionObjectArray();
    for (int i = 0; i < objects.size(); ++i) {
      btCollisionObject* object = objects[i];
      if (!object->isStaticOrKinematicObject()) object->setIslandTag(index++);
      object->setCompanionId(-1);
      object->setHitFraction(btScalar(1.0));
    }
    initUnionFind(index);
    for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
      const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
      if (manifold->getNumContacts() == 0) continue;
      const btCollisionObject* a = manifold->getBody0();
      const btCollisionObject* b = manifold->getBody1();
      if (a->mergesSimulationIslands() && b->mergesSimulationIslands()) {
        getUnionFind().unite(a->getIslandTag(), b->getIslandTag());
      }
    }
  }
};

struct World::Impl {
  class DynamicsWorld final : public btDiscreteDynamicsWorld {
   public:
    DynamicsWorld(btDispatcher* d, btBroadphaseInterface* b, btConstraintSolver* s,
                  btCollisionConfiguration* c, Impl* owner)
        : btDiscreteDynamicsWorld(d, b, s, c), owner_(owner) {
      // The base class allocates its manager so and frees it so in its destructor.
      m_islandManager->~btSimulationIslandManager();
      btAlignedFree(m_islandManager);
      m_islandManager =
          new (btAlignedAlloc(sizeof(ContactIslandManager), 16)) ContactIslandManager();
    }
    void solveConstraints(btContactSolverInfo& info) override {
      if (owner_->config.belt_model) owner_->prepare_contacts();
      btDiscreteDynamicsWorld::solveConstraints(info);
    }
    Impl* owner_;
  };

  robot::RobotModel model;
  PhysicsConfig config;

  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<CompliantFrictionSolver> solver;
  std::unique_ptr<DynamicsWorld> world;

  std::array<double, 4> flipper_targets = {0, 0, 0, 0};

  // The terrain's and the robot's bodies; after `world`, so that they leave it before it goes.
  std::unique_ptr<TerrainCollision> terrain_collision;
  std::unique_ptr<RobotBodies> robot;

  // The energy audit: belt points of this step, the actuators' work so far, the audit itself.
  std::vector<BeltPoint> belt_points;
  std::vector<BodyEnergy> body_energies;  // robot bodies, then loose pieces (reused per step)
  double actuator_work = 0.0;
  EnergyAudit audit;
  BeltContactParams belt_params;
  // CompliantFrictionSolver's slip per impulse at a belt point (m/s per N s: slip = force /
  // belt_slip_damping_N_s_per_m), 0 with rigid contacts.
  double belt_slip_per_impulse = 0.0;

  std::array<double, 2> belt_speed = {0, 0};          // actual, m/s
  std::array<double, 2> belt_speed_command = {0, 0};  // commanded, m/s
  double time = 0;
  int64_t steps = 0;
  int pd_period_steps = 1;
  std::vector<Contact> contacts;
  bool diverged = false;
  std::string divergence_reason;

  void build(const terrain::TerrainMesh& terrain, const core::Pose& X_WR,
             const std::array<double, 4>& q0);
  void prepare_contacts();
  void collect_contacts();
  /// What a contact touches on the terrain body tagged `tag`: at `triangle` of the mesh, at
  /// `p_terrain_W`.
  core::TerrainFeature terrain_feature(int tag, int triangle, const btVector3& p_terrain_W) const;
  void check_divergence();
  void update_energy();
  std::string body_name(int index) const;
  void apply_joint_control();
  JointState joint_state(const HingeInfo& h) const;
};

void World::Impl::build(const terrain::TerrainMesh& terrain, const core::Pose& X_WR,
                        const std::array<double, 4>& q0) {
  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<CompliantFrictionSolver>();
  world = std::make_unique<DynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                          collision_config.get(), this);
  world->setGravity(btVector3(0, 0, -config.gravity_mps2));
  // Island building leaves out manifolds without contact points (Bullet does so under this
  // flag, which also sorts the pairs by their objects' ids). ContactIslandManager joins only
  // touching bodies, and Bullet's solver takes every body of an island's manifolds into the
  // island's batch: an empty manifold between two islands solved in separate batches put a body
  // into both, and each batch applied gravity to it again (a free-falling cube beside others
  // fell at 1.9 g; a pile of loose rubble gained 15 J in 0.2 s).
  world->getDispatchInfo().m_deterministicOverlappingPairs = true;
  btContactSolverInfo& info = world->getSolverInfo();
  info.m_numIterations = config.solver_iterations;
  info.m_erp = config.erp;
  const bool compliant = config.contact_model == ContactModel::kCompliant;
  info.m_splitImpulse = config.split_impulse && !compliant ? 1 : 0;
  // Bullet compares the signed distance (negative inside) with this threshold.
  info.m_splitImpulsePenetrationThreshold = -config.split_impulse_threshold_m;
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD | SOLVER_USE_2_FRICTION_DIRECTIONS |
                      SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
  if (config.solver_row_order == SolverRowOrder::kInterleaved) {
    info.m_solverMode |= SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS;
  }
  audit = EnergyAudit({config.energy_window_s, config.energy_tolerance_J});
  belt_params = {config.slip_threshold_mps, config.cross_slip_friction_scale};
  belt_slip_per_impulse =
      compliant ? 1.0 / (config.belt_slip_damping_N_s_per_m * config.dt_s) : 0.0;
  terrain_collision =
      std::make_unique<TerrainCollision>(terrain, config.collision_margin_m, *world);
  pd_period_steps = joint_pd_period_steps(model.config.joint_pd.rate_hz, config.dt_s);
  robot = std::make_unique<RobotBodies>(model, X_WR, q0, config.collision_margin_m,
                                        pd_period_steps * config.dt_s, *world);
  for (int f = 0; f < 4; ++f) {
    if (const HingeInfo* h = robot->flipper(f)) {
      flipper_targets[f] = h->limited ? std::clamp(q0[f], h->lower, h->upper) : q0[f];
    }
  }
  update_energy();  // the start: the audit measures every gain from here
}

void World::Impl::prepare_contacts() {
  const bool compliant = config.contact_model == ContactModel::kCompliant;
  const int n = dispatcher->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* o0 = manifold->getBody0();
    const btCollisionObject* o1 = manifold->getBody1();
    const bool robot0 = o0->getUserIndex2() == kTagRobot;
    const bool robot1 = o1->getUserIndex2() == kTagRobot;
    const bool terrain0 = o0->getUserIndex2() == kTagTerrain;
    const bool terrain1 = o1->getUserIndex2() == kTagTerrain;
    if (terrain0 || terrain1) {
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        terrain_collision->fix_internal_edge(manifold->getContactPoint(p), terrain0);
      }
    }
    if (robot0 == robot1) {
      // Terrain-debris (or robot-robot) contacts: ordinary friction.
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        btManifoldPoint& cp = manifold->getContactPoint(p);
        cp.m_contactPointFlags &= ~BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
        cp.m_frictionCFM = 0.0;
        cp.m_combinedFriction = config.loose_piece_friction;
        cp.m_combinedRestitution = 0.0;
        if (compliant) make_compliant(cp, config);
      }
      continue;
    }
    const btCollisionObject* robot_object = robot0 ? o0 : o1;
    const btCollisionObject* other_object = robot0 ? o1 : o0;
    const BodyInfo& body = robot->bodies[robot_object->getUserIndex()];
    const btRigidBody* rb = body.body.get();
    const btRigidBody* other = btRigidBody::upcast(other_object);
    const double sign = robot0 ? 1.0 : -1.0;  // Bullet's motion is (v_A - v_B) along a row
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      btManifoldPoint& cp = manifold->getContactPoint(p);
      cp.m_combinedRestitution = config.restitution;
      if (compliant) make_compliant(cp, config);
      const int child = robot0 ? cp.m_index0 : cp.m_index1;
      const ChildInfo* info = child >= 0 && child < static_cast<int>(body.children.size())
                                  ? &body.children[child]
                                  : nullptr;
      if (info != nullptr && !info->seams.seams.empty()) {
        fix_belt_seam(cp, robot0, rb->getWorldTransform(), info->seams);
      }
      // Outward normal of the robot at the contact (pointing into the terrain).
      const btVector3 n_out = robot0 ? -cp.m_normalWorldOnB : cp.m_normalWorldOnB;
      BeltContactInput contact;
      bool belt = false;
      if (info != nullptr && info->belt) {
        contact.axis_W = to_eigen(rb->getWorldTransform().getBasis() * info->axis_P);
        contact.n_out_W = to_eigen(n_out);
        belt = on_belt_surface(contact.axis_W, contact.n_out_W);
      }
      if (!belt) {
        cp.m_contactPointFlags &= ~BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
        cp.m_frictionCFM = 0.0;  // a belt point's, should it have been one
        cp.m_contactMotion1 = 0;
        cp.m_contactMotion2 = 0;
        cp.m_combinedFriction = config.hull_friction;
        continue;
      }
      const btVector3 p_robot = robot0 ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
      btVector3 v_rel = rb->getVelocityInLocalPoint(p_robot - rb->getCenterOfMassPosition());
      if (other != nullptr && !other->isStaticObject()) {
        v_rel -= other->getVelocityInLocalPoint(p_robot - other->getCenterOfMassPosition());
      }
      contact.v_rel_W = to_eigen(v_rel);
      contact.belt_speed_mps = belt_speed[info->side];
      contact.had_rows =
          (cp.m_contactPointFlags & BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED) != 0;
      // The previous mode is remembered in the length of row 2 (scaled while sliding).
      contact.was_sliding =
          config.cross_slip_friction_scale < 0.99 && cp.m_lateralFrictionDir2.length2() < 0.98;
      const BeltRows rows = belt_rows(contact, belt_params);
      const btVector3 d1 = to_bt(rows.row1_W);
      const btVector3 d2 = to_bt(rows.row2_W);
      // Bullet 3.24 starts every friction row from 0. Warm-starting the belt rows changes nothing
      // at 50 iterations; it matters below (src/sim/README.md, "Fewer iterations").
      cp.m_lateralFrictionDir1 = d1;
      cp.m_lateralFrictionDir2 = d2;
      cp.m_frictionCFM = belt_slip_per_impulse;
      const btVector3 u = to_bt(rows.target_velocity_W);
      cp.m_contactMotion1 = sign * u.dot(d1);
      cp.m_contactMotion2 = sign * u.dot(d2);
      cp.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
      cp.m_combinedFriction = config.belt_friction;
      belt_points.push_back({&cp, rows, contact.belt_speed_mps, sign, info->side});
    }
  }
  limit_belt_drive_force(belt_points, model.config.belt_force_limit_N * config.dt_s,
                         config.belt_friction);
}

void World::Impl::update_energy() {
  // Work of this step: the belt drive at every belt point (from the friction impulses the
  // solver applied), and each joint's torque times its mean rate over the step.
  add_belt_drive_work(belt_points, actuator_work);
  belt_points.clear();
  for (HingeInfo& h : robot->hinges) {
    const JointState s = joint_state(h);
    actuator_work += s.torque_Nm * 0.5 * (h.last_rate + s.velocity_radps) * config.dt_s;
    h.last_rate = s.velocity_radps;
  }
  body_energies.clear();
  for (const BodyInfo& b : robot->bodies)
    body_energies.push_back(body_energy(*b.body, config.gravity_mps2));
  for (const auto& b : terrain_collision->loose_bodies())
    body_energies.push_back(body_energy(*b, config.gravity_mps2));
  audit.add(time, body_energies, actuator_work);
}

std::string World::Impl::body_name(int index) const {
  if (index < static_cast<int>(robot->bodies.size()))
    return model.links[robot->bodies[index].root_link].name;
  return "loose piece " + std::to_string(index - static_cast<int>(robot->bodies.size()));
}

core::TerrainFeature World::Impl::terrain_feature(int tag, int triangle,
                                                  const btVector3& p_terrain_W) const {
  if (tag == kTagLoose) return core::TerrainFeature::kLoosePiece;
  if (tag == kTagSolid) return core::TerrainFeature::kPiece;
  if (tag == kTagTerrain && triangle >= 0 &&
      terrain_collision->near_crease(static_cast<size_t>(triangle), p_terrain_W,
                                     core::kEdgeReach_m)) {
    return core::TerrainFeature::kEdge;
  }
  return core::TerrainFeature::kFace;
}

void World::Impl::collect_contacts() {
  contacts.clear();
  const int n = dispatcher->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* o0 = manifold->getBody0();
    const btCollisionObject* o1 = manifold->getBody1();
    const bool robot0 = o0->getUserIndex2() == kTagRobot;
    const bool robot1 = o1->getUserIndex2() == kTagRobot;
    if (robot0 == robot1) continue;
    const btCollisionObject* robot_object = robot0 ? o0 : o1;
    const btCollisionObject* other_object = robot0 ? o1 : o0;
    const BodyInfo& body = robot->bodies[robot_object->getUserIndex()];
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& cp = manifold->getContactPoint(p);
      if (cp.getDistance() > 1e-3 && cp.getAppliedImpulse() <= 0) continue;
      const int child = robot0 ? cp.m_index0 : cp.m_index1;
      Contact c;
      const btVector3 n_out = robot0 ? -cp.m_normalWorldOnB : cp.m_normalWorldOnB;
      if (child >= 0 && child < static_cast<int>(body.children.size())) {
        const ChildInfo& info = body.children[child];
        c.link = info.link;
        c.flipper = info.flipper.value_or(-1);
        const btVector3 axis_W = body.body->getWorldTransform().getBasis() * info.axis_P;
        c.part = contact_part(info, to_eigen(axis_W), to_eigen(n_out));
      }
      c.p_W = to_eigen(robot0 ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA());
      c.n_W = to_eigen(-n_out);
      c.normal_impulse_Ns = cp.getAppliedImpulse();
      c.depth_m = -cp.getDistance();
      c.with_loose_piece = other_object->getUserIndex2() == kTagLoose;
      c.feature = terrain_feature(other_object->getUserIndex2(), robot0 ? cp.m_index1 : cp.m_index0,
                                  robot0 ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA());
      contacts.push_back(c);
    }
  }
}

void World::Impl::check_divergence() {
  std::string reason;
  for (size_t g = 0; g < robot->bodies.size() && reason.empty(); ++g) {
    const btRigidBody* rb = robot->bodies[g].body.get();
    const btTransform& T = rb->getWorldTransform();
    const std::string name = model.links[robot->bodies[g].root_link].name;
    if (!finite(T.getOrigin()) || !finite(rb->getLinearVelocity()) ||
        !finite(rb->getAngularVelocity()) || !finite(T.getBasis()[0]) || !finite(T.getBasis()[1]) ||
        !finite(T.getBasis()[2])) {
      reason = "non-finite state of body '" + name + "'";
    } else if (rb->getLinearVelocity().length() > config.max_linear_speed_mps) {
      reason = "runaway linear velocity of body '" + name + "' (" +
               std::to_string(rb->getLinearVelocity().length()) + " m/s)";
    } else if (rb->getAngularVelocity().length() > config.max_angular_speed_radps) {
      reason = "runaway angular velocity of body '" + name + "' (" +
               std::to_string(rb->getAngularVelocity().length()) + " rad/s)";
    } else if (T.getOrigin().z() < terrain_collision->min_z() - config.below_terrain_m) {
      reason = "body '" + name + "' fell below the terrain";
    }
  }
  const auto& loose = terrain_collision->loose_bodies();
  for (size_t k = 0; k < loose.size() && reason.empty(); ++k) {
    if (!finite(loose[k]->getWorldTransform().getOrigin()) ||
        !finite(loose[k]->getLinearVelocity())) {
      reason = "non-finite state of loose piece " + std::to_string(k);
    }
  }
  if (!reason.empty()) {
    diverged = true;
    divergence_reason = "physics diverged at t = " + std::to_string(time) + " s: " + reason;
    throw DivergenceError(divergence_reason);
  }
}

JointState World::Impl::joint_state(const HingeInfo& h) const {
  JointState s;
  s.angle_rad = robot->hinge_angle(h);
  const btRigidBody& a = *robot->bodies[h.body_a].body;
  const btRigidBody& b = *robot->bodies[h.body_b].body;
  const btVector3 axis_W =
      a.getWorldTransform().getBasis() * h.hinge->getAFrame().getBasis().getColumn(2);
  s.velocity_radps = axis_W.dot(b.getAngularVelocity() - a.getAngularVelocity());
  // Joint feedback is the torque about B's centre of mass; remove the moment of the pivot force
  // to get the torque transmitted about the joint axis.
  const btVector3 pivot = b.getWorldTransform() * h.hinge->getBFrame().getOrigin();
  const btVector3 r = pivot - b.getCenterOfMassPosition();
  s.torque_Nm =
      axis_W.dot(h.feedback.m_appliedTorqueBodyB - r.cross(h.feedback.m_appliedForceBodyB));
  return s;
}

void World::Impl::apply_joint_control() {
  const bool sample = steps % pd_period_steps == 0;
  for (int f = 0; f < 4; ++f) {
    HingeInfo* flipper = robot->flipper(f);
    if (flipper == nullptr) continue;
    HingeInfo& h = *flipper;
    if (sample) {
      const btRigidBody& a = *robot->bodies[h.body_a].body;
      const btRigidBody& b = *robot->bodies[h.body_b].body;
      const btVector3 axis_W =
          a.getWorldTransform().getBasis() * h.hinge->getAFrame().getBasis().getColumn(2);
      const double qd = axis_W.dot(b.getAngularVelocity() - a.getAngularVelocity());
      h.servo.sample(flipper_targets[f], robot->hinge_angle(h), qd);
    }
    const JointServo::MotorCommand motor = h.servo.motor(config.dt_s);
    if (!motor.enabled) {
      h.hinge->enableAngularMotor(false, 0.0, 0.0);
    } else {
      h.hinge->enableAngularMotor(true, RobotBodies::kHingeSign * motor.velocity_radps,
                                  motor.max_impulse_Nms);
    }
  }
}

World::World(const robot::RobotModel& model, const terrain::TerrainMesh& terrain,
             const PhysicsConfig& config, const core::Pose& X_WR_start,
             const std::array<double, 4>& flipper_angles_rad)
    : impl_(std::make_unique<Impl>()) {
  if (!model.has_robot_config) {
    throw core::InputError("sim::World: the robot model has no robot.yaml (belts, flippers)");
  }
  if (model.links.empty()) throw core::InputError("sim::World: the robot has no links");
  impl_->model = model;
  impl_->config = config;
  impl_->build(terrain, X_WR_start, flipper_angles_rad);
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::set_velocity_command(double v_mps, double omega_radps) {
  const double half = impl_->model.config.tread_m / 2;
  set_belt_speeds(v_mps - omega_radps * half, v_mps + omega_radps * half);
}

void World::set_belt_speeds(double left_mps, double right_mps) {
  const double limit = impl_->model.config.belt_speed_limit_mps;
  impl_->belt_speed_command = {std::clamp(left_mps, -limit, limit),
                               std::clamp(right_mps, -limit, limit)};
}

void World::set_flipper_targets(const std::array<double, 4>& angles_rad) {
  for (int f = 0; f < 4; ++f) {
    const HingeInfo* hinge = impl_->robot->flipper(f);
    if (hinge == nullptr) continue;
    impl_->flipper_targets[f] =
        hinge->limited ? std::clamp(angles_rad[f], hinge->lower, hinge->upper) : angles_rad[f];
  }
}

void World::step() {
  Impl& w = *impl_;
  if (w.diverged) throw DivergenceError(w.divergence_reason);
  w.apply_joint_control();
  const double max_change = w.model.config.belt_acceleration_limit_mps2 * w.config.dt_s;
  for (int side = 0; side < 2; ++side) {
    w.belt_speed[side] +=
        std::clamp(w.belt_speed_command[side] - w.belt_speed[side], -max_change, max_change);
  }
  w.world->stepSimulation(w.config.dt_s, 0, w.config.dt_s);
  ++w.steps;
  w.time = static_cast<double>(w.steps) * w.config.dt_s;
  w.check_divergence();
  w.update_energy();
  w.collect_contacts();
}

void World::advance(double duration_s) {
  const double dt = impl_->config.dt_s;
  if (!std::isfinite(duration_s) || duration_s < 0.0) {
    throw std::invalid_argument(
        "sim::World::advance: the duration must be finite and >= 0 s (got " +
        std::to_string(duration_s) + ")");
  }
  const auto n = static_cast<int64_t>(std::llround(duration_s / dt));
  if (n == 0 && duration_s > 0.0) {
    throw std::invalid_argument("sim::World::advance: " + std::to_string(duration_s) +
                                " s is shorter than half a physics step (" + std::to_string(dt) +
                                " s) and would run no step");
  }
  for (int64_t i = 0; i < n; ++i) step();
}

double World::time_s() const { return impl_->time; }
int64_t World::step_count() const { return impl_->steps; }
double World::dt_s() const { return impl_->config.dt_s; }

core::Pose World::X_WR() const {
  const auto& b = impl_->robot->bodies[0];
  return to_pose(b.body->getWorldTransform()) * impl_->robot->X_PL[b.root_link];
}

Twist World::twist() const {
  const btRigidBody& rb = *impl_->robot->bodies[0].body;
  Twist t;
  t.w_W = to_eigen(rb.getAngularVelocity());
  const core::Vec3 p_R = X_WR().translation();
  t.v_W = to_eigen(rb.getVelocityInLocalPoint(to_bt(p_R) - rb.getCenterOfMassPosition()));
  return t;
}

std::array<JointState, 4> World::flipper_states() const {
  std::array<JointState, 4> s{};
  for (int f = 0; f < 4; ++f) {
    if (const HingeInfo* h = impl_->robot->flipper(f)) s[f] = impl_->joint_state(*h);
  }
  return s;
}

std::vector<JointState> World::joint_states() const {
  std::vector<JointState> s(impl_->model.joints.size());
  for (size_t j = 0; j < s.size(); ++j) {
    if (const auto h = impl_->robot->hinge_of_joint[j]) {
      s[j] = impl_->joint_state(impl_->robot->hinges[*h]);
    }
  }
  return s;
}

std::vector<core::Pose> World::link_poses_W() const {
  std::vector<core::Pose> X;
  link_poses_W(X);
  return X;
}

void World::link_poses_W(std::vector<core::Pose>& X) const {
  X.resize(impl_->model.links.size());
  for (size_t i = 0; i < X.size(); ++i) {
    X[i] = to_pose(impl_->robot->bodies[impl_->robot->body_of_link[i]].body->getWorldTransform()) *
           impl_->robot->X_PL[i];
  }
}

std::vector<core::Pose> World::loose_piece_poses_W() const {
  std::vector<core::Pose> X_WP;
  loose_piece_poses_W(X_WP);
  return X_WP;
}

void World::loose_piece_poses_W(std::vector<core::Pose>& X_WP) const {
  const TerrainCollision& terrain = *impl_->terrain_collision;
  X_WP.resize(terrain.loose_bodies().size());
  for (size_t k = 0; k < X_WP.size(); ++k) X_WP[k] = terrain.X_WP(k);
}

const std::vector<Contact>& World::contacts() const { return impl_->contacts; }
std::array<double, 2> World::belt_speeds() const { return impl_->belt_speed; }
double World::robot_mass_kg() const { return impl_->robot->mass_kg; }
const EnergyAudit& World::energy_audit() const { return impl_->audit; }

std::string World::describe(const EnergyInjection& injection) const {
  char head[160];
  std::snprintf(head, sizeof(head),
                "t = %.3f s: %.1f J of energy beyond the actuators' work within %.3f s",
                injection.peak_s, injection.injection_J, injection.peak_s - injection.reference_s);
  std::string text = head;
  const size_t shown = std::min<size_t>(injection.bodies.size(), 3);
  for (size_t i = 0; i < shown; ++i)
    text += (i == 0 ? " (gained most: " : ", ") + impl_->body_name(injection.bodies[i]);
  if (shown > 0) text += ")";
  return text;
}

bool World::diverged() const { return impl_->diverged; }
const std::string& World::divergence_reason() const { return impl_->divergence_reason; }

}  // namespace crawlbench::sim
