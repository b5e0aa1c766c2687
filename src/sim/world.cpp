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
#include "sim/energy_audit.hpp"
#include "sim/joint_stop.hpp"

namespace crawlbench::sim {

namespace {

btVector3 to_bt(const core::Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
core::Vec3 to_eigen(const btVector3& v) { return core::Vec3(v.x(), v.y(), v.z()); }

btTransform to_bt(const core::Pose& X) {
  const core::Mat3 R = X.linear();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                    R(2, 2));
  return btTransform(basis, to_bt(X.translation()));
}

core::Pose to_pose(const btTransform& T) {
  core::Pose X = core::Pose::Identity();
  const btMatrix3x3& b = T.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = b[r][c];
  }
  X.translation() = to_eigen(T.getOrigin());
  return X;
}

bool finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Tags in btCollisionObject::getUserIndex2().
constexpr int kTagRobot = 1;
constexpr int kTagTerrain = 2;  // the terrain's triangle mesh
constexpr int kTagLoose = 3;
constexpr int kTagSolid = 4;  // a static convex solid of the terrain (a rubble piece)

// Bullet's hinge angle reads opposite to the URDF joint angle for our frame choice: with
// useReferenceFrameA = false, getHingeAngle() = atan2(yB . xA, yB . yA) = -q when B is turned
// by +q about A's z, and a positive motor velocity increases getHingeAngle() (DESIGN.md warns
// of this; tests/sim/world_test.cpp pins it through link poses).
constexpr double kHingeSign = -1.0;

// Centre of mass of a uniform closed solid (signed tetrahedra from the origin); the vertex mean
// for an open or flat mesh.
core::Vec3 centre_of_mass(const std::vector<core::Vec3>& vertices,
                          const std::vector<std::array<uint32_t, 3>>& triangles) {
  double volume = 0.0;
  core::Vec3 moment = core::Vec3::Zero();
  for (const auto& t : triangles) {
    const core::Vec3& a = vertices[t[0]];
    const core::Vec3& b = vertices[t[1]];
    const core::Vec3& c = vertices[t[2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    moment += v * (a + b + c) / 4.0;
  }
  if (std::abs(volume) > 1e-12) return moment / volume;
  core::Vec3 mean = core::Vec3::Zero();
  for (const auto& p : vertices) mean += p;
  return mean / static_cast<double>(std::max<size_t>(vertices.size(), 1));
}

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

/// Physics steps per joint PD sample. The PD samples every k-th step, so its rate must be the
/// physics rate over a whole k: another would run at a rate the robot file does not say.
int joint_pd_period_steps(double rate_hz, double dt_s) {
  const double steps = 1.0 / (rate_hz * dt_s);
  const double whole = std::round(steps);
  if (whole >= 1.0 && std::abs(steps - whole) <= 1e-6 * steps) return static_cast<int>(whole);
  const double physics_hz = 1.0 / dt_s;
  std::ostringstream message;
  message << "robot.yaml joint_pd.rate_hz " << rate_hz << " Hz is not the physics rate ("
          << physics_hz << " Hz, 1 / dt_s) over a whole number of steps";
  if (steps >= 1.0) {
    message << "; it would run at " << physics_hz / std::max(1.0, whole)
            << " Hz; nearest: " << physics_hz / std::floor(steps) << " or "
            << physics_hz / std::ceil(steps) << " Hz";
  } else {
    message << "; it is faster than the physics, at most " << physics_hz << " Hz";
  }
  throw core::InputError(message.str());
}

}  // namespace

/// One child shape of a robot body's compound: where it came from and what it is.
struct ChildInfo {
  int link = -1;
  int flipper = -1;  // 0..3 if the link belongs to a flipper body
  int belt = -1;     // index into RobotModel::belts, or -1
  bool main_belt = false;
  bool sensor = false;
  btVector3 axis_P{0, 1, 0};  // belt circulation axis in the body frame P
  int side = 0;               // 0 left, 1 right
};

/// One rigid body of the robot: a set of links joined by fixed joints.
struct BodyInfo {
  int root_link = -1;
  core::Pose X_GP = core::Pose::Identity();  // principal (Bullet body) frame P in group frame G
  std::vector<ChildInfo> children;
  std::unique_ptr<btCompoundShape> compound;
  std::unique_ptr<btRigidBody> body;
};

struct HingeInfo {
  int joint = -1;
  int body_a = -1;
  int body_b = -1;
  std::unique_ptr<btHingeConstraint> hinge;
  std::unique_ptr<JointStop> stop;  // the end stops of a revolute joint (after `hinge`)
  btJointFeedback feedback;
  double lower = 0, upper = 0, effort = 0, velocity = 0;
  bool limited = false;
  double held_torque = 0.0;      // PD output held between PD samples
  double integral_torque = 0.0;  // ki * sum(e dt)
  double last_rate = 0.0;        // joint rate after the last step, rad/s (for its work)
};

/// A belt contact point of the current step, kept to sum the belt drive's work after the solve.
struct BeltPoint {
  btManifoldPoint* point = nullptr;
  BeltRows rows;
  double speed_mps = 0.0;
  double sign = 1.0;  // +1: the robot is the manifold's body 0
  int side = 0;       // the belt side (0 left, 1 right) whose drive moves it
};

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
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<DynamicsWorld> world;

  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // children of compounds, hulls
  std::vector<BodyInfo> bodies;                           // robot bodies; 0 holds the root
  std::vector<int> body_of_link;
  std::vector<core::Pose> X_PL;  // link frame in its body's P frame
  std::vector<HingeInfo> hinges;
  std::vector<int> hinge_of_joint;  // -1 for fixed joints
  std::array<int, 4> flipper_hinge = {-1, -1, -1, -1};
  std::array<double, 4> flipper_targets = {0, 0, 0, 0};

  // Terrain.
  std::vector<btScalar> terrain_vertices;
  std::vector<int> terrain_indices;
  std::unique_ptr<btTriangleIndexVertexArray> terrain_array;
  std::unique_ptr<btBvhTriangleMeshShape> terrain_shape;
  std::unique_ptr<btRigidBody> terrain_body;
  double terrain_min_z = 0;
  // Per terrain triangle: unit normal and, per edge (v0v1, v1v2, v2v0), whether a contact there
  // must take the face normal (the edge is flat or concave between its two triangles).
  std::vector<btVector3> triangle_normal;
  std::vector<std::array<bool, 3>> smooth_edge;
  std::vector<std::unique_ptr<btRigidBody>> loose_bodies;
  std::vector<core::Pose> loose_X_BodyP;                   // piece frame P in its Bullet body frame
  std::vector<std::unique_ptr<btRigidBody>> solid_bodies;  // static convex solids (rubble)

  // The energy audit: belt points of this step, the actuators' work so far, the audit itself.
  std::vector<BeltPoint> belt_points;
  std::vector<BodyEnergy> body_energies;  // robot bodies, then loose pieces (reused per step)
  double actuator_work = 0.0;
  EnergyAudit audit;
  BeltContactParams belt_params;

  std::array<double, 2> belt_speed = {0, 0};          // actual, m/s
  std::array<double, 2> belt_speed_command = {0, 0};  // commanded, m/s
  double time = 0;
  int64_t steps = 0;
  int pd_period_steps = 1;
  double mass = 0;
  std::vector<Contact> contacts;
  bool diverged = false;
  std::string divergence_reason;

  ~Impl() {
    if (world) {
      for (auto& h : hinges) {
        if (h.stop) world->removeConstraint(h.stop.get());
        world->removeConstraint(h.hinge.get());
      }
      for (auto& b : bodies) world->removeRigidBody(b.body.get());
      for (auto& b : loose_bodies) world->removeRigidBody(b.get());
      for (auto& b : solid_bodies) world->removeRigidBody(b.get());
      if (terrain_body) world->removeRigidBody(terrain_body.get());
    }
  }

  void build(const terrain::TerrainMesh& terrain, const core::Pose& X_WR,
             const std::array<double, 4>& q0);
  void build_robot(const core::Pose& X_WR, const std::array<double, 4>& q0);
  void build_terrain(const terrain::TerrainMesh& terrain);
  void prepare_contacts();
  void limit_belt_drive_force();
  void build_edge_info();
  void fix_internal_edge(btManifoldPoint& cp, bool terrain_is_a) const;
  void collect_contacts();
  void check_divergence();
  void update_energy();
  std::string body_name(int index) const;
  void apply_joint_control();
  JointState joint_state(const HingeInfo& h) const;
  double hinge_angle(const HingeInfo& h) const { return kHingeSign * h.hinge->getHingeAngle(); }
};

void World::Impl::build(const terrain::TerrainMesh& terrain, const core::Pose& X_WR,
                        const std::array<double, 4>& q0) {
  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btSequentialImpulseConstraintSolver>();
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
  info.m_splitImpulse = config.split_impulse ? 1 : 0;
  // Bullet compares the signed distance (negative inside) with this threshold.
  info.m_splitImpulsePenetrationThreshold = -config.split_impulse_threshold_m;
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD | SOLVER_USE_2_FRICTION_DIRECTIONS |
                      SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
  audit = EnergyAudit({config.energy_window_s, config.energy_tolerance_J});
  belt_params = {config.slip_threshold_mps, config.cross_slip_friction_scale};
  build_terrain(terrain);
  build_robot(X_WR, q0);
  update_energy();  // the start: the audit measures every gain from here
  pd_period_steps = joint_pd_period_steps(model.config.joint_pd.rate_hz, config.dt_s);
}

void World::Impl::build_terrain(const terrain::TerrainMesh& terrain) {
  if (terrain.triangles.empty() || terrain.vertices_W.size() < 3) {
    throw core::InputError("sim::World: the terrain mesh has no triangles");
  }
  terrain_vertices.reserve(terrain.vertices_W.size() * 3);
  terrain_min_z = std::numeric_limits<double>::infinity();
  for (const auto& v : terrain.vertices_W) {
    terrain_vertices.push_back(v.x());
    terrain_vertices.push_back(v.y());
    terrain_vertices.push_back(v.z());
    terrain_min_z = std::min(terrain_min_z, v.z());
  }
  const auto n_vertices = terrain.vertices_W.size();
  // Triangles of convex solids become convex shapes below, the rest the triangle mesh.
  std::vector<bool> in_solid(terrain.triangles.size(), false);
  for (const terrain::ConvexSolid& solid : terrain.convex_solids) {
    if (static_cast<size_t>(solid.first_triangle) + solid.triangle_count >
        terrain.triangles.size()) {
      throw core::InputError("sim::World: a convex solid's triangles are out of range");
    }
    std::fill_n(in_solid.begin() + solid.first_triangle, solid.triangle_count, true);
  }
  for (size_t k = 0; k < terrain.triangles.size(); ++k) {
    const auto& t = terrain.triangles[k];
    for (int c = 0; c < 3; ++c) {
      if (t[c] >= n_vertices) {
        throw core::InputError("sim::World: terrain triangle index out of range");
      }
    }
    if (in_solid[k]) continue;
    for (int c = 0; c < 3; ++c) terrain_indices.push_back(static_cast<int>(t[c]));
  }
  if (terrain_indices.empty()) {
    throw core::InputError("sim::World: the terrain has no triangles outside its convex solids");
  }
  terrain_array = std::make_unique<btTriangleIndexVertexArray>(
      static_cast<int>(terrain_indices.size() / 3), terrain_indices.data(), 3 * sizeof(int),
      static_cast<int>(n_vertices), terrain_vertices.data(), 3 * sizeof(btScalar));
  build_edge_info();
  terrain_shape = std::make_unique<btBvhTriangleMeshShape>(terrain_array.get(), true);
  terrain_shape->setMargin(0.0);
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, terrain_shape.get());
  terrain_body = std::make_unique<btRigidBody>(ci);
  terrain_body->setUserIndex2(kTagTerrain);
  terrain_body->setFriction(1.0);
  world->addRigidBody(terrain_body.get());

  for (size_t k = 0; k < terrain.convex_solids.size(); ++k) {
    const terrain::ConvexSolid& solid = terrain.convex_solids[k];
    std::vector<core::Vec3> points;
    for (uint32_t t = solid.first_triangle; t < solid.first_triangle + solid.triangle_count; ++t) {
      for (uint32_t v : terrain.triangles[t]) points.push_back(terrain.vertices_W[v]);
    }
    core::Vec3 centroid = core::Vec3::Zero();
    for (const auto& p : points) centroid += p;
    centroid /= static_cast<double>(points.size());
    auto hull = std::make_unique<btConvexHullShape>();
    for (const auto& p : points) hull->addPoint(to_bt(p - centroid), false);
    hull->recalcLocalAabb();
    hull->optimizeConvexHull();
    hull->initializePolyhedralFeatures();
    hull->setMargin(config.collision_margin_m);
    btRigidBody::btRigidBodyConstructionInfo sci(0.0, nullptr, hull.get());
    auto body = std::make_unique<btRigidBody>(sci);
    body->setWorldTransform(btTransform(btMatrix3x3::getIdentity(), to_bt(centroid)));
    body->setUserIndex(static_cast<int>(k));
    body->setUserIndex2(kTagSolid);
    body->setFriction(1.0);
    world->addRigidBody(body.get());
    solid_bodies.push_back(std::move(body));
    shapes.push_back(std::move(hull));
  }

  for (size_t k = 0; k < terrain.loose_pieces.size(); ++k) {
    const auto& piece = terrain.loose_pieces[k];
    if (piece.vertices_P.size() < 4 || !(piece.mass_kg > 0)) {
      throw core::InputError("sim::World: loose piece " + std::to_string(k) +
                             " needs >= 4 vertices and a mass > 0");
    }
    for (const auto& t : piece.triangles) {
      if (*std::max_element(t.begin(), t.end()) >= piece.vertices_P.size()) {
        throw core::InputError("sim::World: loose piece " + std::to_string(k) +
                               ": triangle index out of range");
      }
    }
    const core::Vec3 centroid = centre_of_mass(piece.vertices_P, piece.triangles);
    auto hull = std::make_unique<btConvexHullShape>();
    for (const auto& v : piece.vertices_P) hull->addPoint(to_bt(v - centroid), false);
    hull->recalcLocalAabb();
    hull->optimizeConvexHull();
    hull->initializePolyhedralFeatures();
    hull->setMargin(config.collision_margin_m);
    btVector3 inertia;
    hull->calculateLocalInertia(piece.mass_kg, inertia);
    btRigidBody::btRigidBodyConstructionInfo pci(piece.mass_kg, nullptr, hull.get(), inertia);
    auto body = std::make_unique<btRigidBody>(pci);
    core::Pose X_PBody = core::Pose::Identity();
    X_PBody.translation() = centroid;
    body->setWorldTransform(to_bt(piece.X_WP * X_PBody));
    body->setUserIndex(static_cast<int>(k));
    body->setUserIndex2(kTagLoose);
    body->setFriction(1.0);
    world->addRigidBody(body.get());
    loose_X_BodyP.push_back(X_PBody.inverse());
    loose_bodies.push_back(std::move(body));
    shapes.push_back(std::move(hull));
  }
}

void World::Impl::build_robot(const core::Pose& X_WR, const std::array<double, 4>& q0) {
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
      m = 1e-3;  // a massless moving link would make the solver singular
      I = 1e-7 * core::Mat3::Identity();
    }
    Eigen::SelfAdjointEigenSolver<core::Mat3> eig(I);
    core::Mat3 V = eig.eigenvectors();
    if (V.determinant() < 0) V.col(2) = -V.col(2);
    core::Vec3 principal = eig.eigenvalues().cwiseMax(1e-9);
    b.X_GP.linear() = V;
    b.X_GP.translation() = com;
    const core::Pose X_PG = b.X_GP.inverse();

    b.compound = std::make_unique<btCompoundShape>(false);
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
            box->setMargin(config.collision_margin_m);
            shape = std::move(box);
            break;
          }
          case robot::ShapeKind::kCylinder: {
            auto cyl = std::make_unique<btCylinderShapeZ>(
                btVector3(s.radius_m, s.radius_m, s.length_m / 2));
            cyl->setMargin(config.collision_margin_m);
            shape = std::move(cyl);
            break;
          }
          case robot::ShapeKind::kSphere:
            shape = std::make_unique<btSphereShape>(s.radius_m);
            break;
          case robot::ShapeKind::kConvexMesh: {
            auto hull = std::make_unique<btConvexHullShape>();
            for (const auto& p : s.hull_points_S) hull->addPoint(to_bt(p), false);
            hull->recalcLocalAabb();
            hull->optimizeConvexHull();
            hull->initializePolyhedralFeatures();
            hull->setMargin(config.collision_margin_m);
            shape = std::move(hull);
            break;
          }
        }
        b.compound->addChildShape(to_bt(X_PL[i] * s.X_LS), shape.get());
        ChildInfo info;
        info.link = static_cast<int>(i);
        info.flipper = flipper_of_group[g];
        info.sensor = is_sensor;
        for (size_t k = 0; k < model.belts.size(); ++k) {
          const auto& belt = model.belts[k];
          if (belt.link != static_cast<int>(i)) continue;
          if (std::find(belt.collisions.begin(), belt.collisions.end(), static_cast<int>(c)) ==
              belt.collisions.end()) {
            continue;
          }
          info.belt = static_cast<int>(k);
          info.main_belt = belt.config.kind == robot::BeltKind::kMain;
          info.side = belt.config.side == robot::Side::kLeft ? 0 : 1;
          info.axis_P = to_bt(X_PL[i].linear() * belt.config.axis_L);
        }
        b.children.push_back(info);
        shapes.push_back(std::move(shape));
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
    world->addRigidBody(b.body.get());
    mass += m;
  }

  hinge_of_joint.assign(model.joints.size(), -1);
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
    h.effort = joint.effort > 0 ? joint.effort : 1e6;
    h.velocity = joint.velocity > 0 ? joint.velocity : 100.0;
    if (h.limited) h.stop = std::make_unique<JointStop>(*h.hinge, kHingeSign, h.lower, h.upper);
    h.hinge->setJointFeedback(&h.feedback);
    hinges.push_back(std::move(h));
    hinge_of_joint[j] = static_cast<int>(hinges.size() - 1);
  }
  for (auto& h : hinges) {
    h.hinge->setJointFeedback(&h.feedback);  // addresses are stable now
    world->addConstraint(h.hinge.get(), true);
    if (h.stop) world->addConstraint(h.stop.get(), true);
  }
  for (int f = 0; f < 4; ++f) {
    if (model.flipper_joints[f] >= 0) {
      flipper_hinge[f] = hinge_of_joint[model.flipper_joints[f]];
      const auto& h = hinges[flipper_hinge[f]];
      flipper_targets[f] = h.limited ? std::clamp(q0[f], h.lower, h.upper) : q0[f];
    }
  }
}

void World::Impl::build_edge_info() {
  // Weld vertices by position (generators may duplicate them per face) and find each edge's
  // neighbour triangle.
  const size_t n_tri = terrain_indices.size() / 3;
  auto vertex = [&](int i) {
    return btVector3(terrain_vertices[3 * i], terrain_vertices[3 * i + 1],
                     terrain_vertices[3 * i + 2]);
  };
  std::map<std::array<int64_t, 3>, int> weld;
  std::vector<int> id(terrain_vertices.size() / 3);
  for (size_t i = 0; i < id.size(); ++i) {
    const btVector3 v = vertex(static_cast<int>(i));
    const std::array<int64_t, 3> key = {std::llround(v.x() * 1e6), std::llround(v.y() * 1e6),
                                        std::llround(v.z() * 1e6)};
    id[i] = weld.emplace(key, static_cast<int>(weld.size())).first->second;
  }
  triangle_normal.resize(n_tri);
  smooth_edge.assign(n_tri, {false, false, false});
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> edges;  // -> (triangle, edge)
  for (size_t t = 0; t < n_tri; ++t) {
    const int* tri = &terrain_indices[3 * t];
    btVector3 n = (vertex(tri[1]) - vertex(tri[0])).cross(vertex(tri[2]) - vertex(tri[0]));
    triangle_normal[t] = n.length2() > 0 ? n.normalized() : btVector3(0, 0, 1);
    for (int e = 0; e < 3; ++e) {
      int a = id[tri[e]], b = id[tri[(e + 1) % 3]];
      edges[{std::min(a, b), std::max(a, b)}].emplace_back(static_cast<int>(t), e);
    }
  }
  const double kFlatCos = std::cos(core::deg_to_rad(1.0));
  for (const auto& [key, users] : edges) {
    if (users.size() != 2) continue;  // a border or non-manifold edge: leave it alone
    for (int k = 0; k < 2; ++k) {
      const auto [t, e] = users[k];
      const auto [u, f] = users[1 - k];
      const btVector3& n_t = triangle_normal[t];
      const btVector3& n_u = triangle_normal[u];
      bool smooth = n_t.dot(n_u) > kFlatCos;
      if (!smooth) {
        // Concave when the neighbour's far vertex lies above this triangle's plane.
        const int* tu = &terrain_indices[3 * u];
        const btVector3 far = vertex(tu[(f + 2) % 3]);
        smooth = (far - vertex(terrain_indices[3 * t])).dot(n_t) > 1e-9;
      }
      smooth_edge[t][e] = smooth;
    }
  }
}

void World::Impl::fix_internal_edge(btManifoldPoint& cp, bool terrain_is_a) const {
  // A convex shape sliding over a triangle mesh gets normals from triangle edges it touches
  // even where the surface is flat (the "internal edge" problem): a track crossing the seam of
  // two coplanar triangles is kicked sideways or backwards. Near a flat or concave edge the
  // only physical normal is the face normal, so set it and re-measure the penetration along it.
  const int t = terrain_is_a ? cp.m_index0 : cp.m_index1;
  if (t < 0 || t >= static_cast<int>(triangle_normal.size())) return;
  const int* tri = &terrain_indices[3 * t];
  const btVector3 p_terrain = terrain_is_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
  const btVector3& n_face = triangle_normal[t];
  if (std::abs(n_face.dot(cp.m_normalWorldOnB)) > 0.9999) return;
  constexpr double kEdgeDistance = 0.01;
  bool near_smooth = false;
  for (int e = 0; e < 3 && !near_smooth; ++e) {
    if (!smooth_edge[t][e]) continue;
    const int a = tri[e], b = tri[(e + 1) % 3];
    const btVector3 va(terrain_vertices[3 * a], terrain_vertices[3 * a + 1],
                       terrain_vertices[3 * a + 2]);
    const btVector3 vb(terrain_vertices[3 * b], terrain_vertices[3 * b + 1],
                       terrain_vertices[3 * b + 2]);
    const btVector3 ab = vb - va;
    const double s = std::clamp((p_terrain - va).dot(ab) / ab.length2(), 0.0, 1.0);
    near_smooth = (p_terrain - (va + s * ab)).length() < kEdgeDistance;
  }
  if (!near_smooth) return;
  // normalWorldOnB points from B to A.
  const btVector3 n_new = n_face.dot(cp.m_normalWorldOnB) >= 0 ? n_face : -n_face;
  const btVector3 v0(terrain_vertices[3 * tri[0]], terrain_vertices[3 * tri[0] + 1],
                     terrain_vertices[3 * tri[0] + 2]);
  cp.m_normalWorldOnB = n_new;
  if (terrain_is_a) {
    const btVector3 p_b = cp.getPositionWorldOnB();  // on the other body
    const double d = (v0 - p_b).dot(n_new);
    cp.m_positionWorldOnA = p_b + n_new * d;
    cp.m_localPointA = cp.m_positionWorldOnA;  // the terrain's frame is the identity
    cp.m_distance1 = d;
  } else {
    const btVector3 p_a = cp.getPositionWorldOnA();
    const double d = (p_a - v0).dot(n_new);
    cp.m_positionWorldOnB = p_a - n_new * d;
    cp.m_localPointB = cp.m_positionWorldOnB;
    cp.m_distance1 = d;
  }
}

void World::Impl::prepare_contacts() {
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
        fix_internal_edge(manifold->getContactPoint(p), terrain0);
      }
    }
    if (robot0 == robot1) {
      // Terrain-debris (or robot-robot) contacts: ordinary friction.
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        btManifoldPoint& cp = manifold->getContactPoint(p);
        cp.m_contactPointFlags &= ~BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
        cp.m_combinedFriction = config.loose_piece_friction;
        cp.m_combinedRestitution = 0.0;
      }
      continue;
    }
    const btCollisionObject* robot_object = robot0 ? o0 : o1;
    const btCollisionObject* other_object = robot0 ? o1 : o0;
    const BodyInfo& body = bodies[robot_object->getUserIndex()];
    const btRigidBody* rb = body.body.get();
    const btRigidBody* other = btRigidBody::upcast(other_object);
    const double sign = robot0 ? 1.0 : -1.0;  // Bullet's motion is (v_A - v_B) along a row
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      btManifoldPoint& cp = manifold->getContactPoint(p);
      cp.m_combinedRestitution = config.restitution;
      const int child = robot0 ? cp.m_index0 : cp.m_index1;
      const ChildInfo* info = child >= 0 && child < static_cast<int>(body.children.size())
                                  ? &body.children[child]
                                  : nullptr;
      // Outward normal of the robot at the contact (pointing into the terrain).
      const btVector3 n_out = robot0 ? -cp.m_normalWorldOnB : cp.m_normalWorldOnB;
      BeltContactInput contact;
      bool belt = false;
      if (info != nullptr && info->belt >= 0) {
        contact.axis_W = to_eigen(rb->getWorldTransform().getBasis() * info->axis_P);
        contact.n_out_W = to_eigen(n_out);
        belt = on_belt_surface(contact.axis_W, contact.n_out_W);
      }
      if (!belt) {
        cp.m_contactPointFlags &= ~BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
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
      if (contact.had_rows) {
        // Warm start: carry the friction impulse of the last step over to the new directions
        // (a row with direction D and impulse L applies L * D).
        const btVector3 impulse = cp.m_appliedImpulseLateral1 * cp.m_lateralFrictionDir1 +
                                  cp.m_appliedImpulseLateral2 * cp.m_lateralFrictionDir2;
        cp.m_appliedImpulseLateral1 = impulse.dot(d1) / d1.length2();
        cp.m_appliedImpulseLateral2 = d2.length2() > 1e-12 ? impulse.dot(d2) / d2.length2() : 0;
      } else {
        cp.m_appliedImpulseLateral1 = 0;
        cp.m_appliedImpulseLateral2 = 0;
      }
      cp.m_lateralFrictionDir1 = d1;
      cp.m_lateralFrictionDir2 = d2;
      const btVector3 u = to_bt(rows.target_velocity_W);
      cp.m_contactMotion1 = sign * u.dot(d1);
      cp.m_contactMotion2 = sign * u.dot(d2);
      cp.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
      cp.m_combinedFriction = config.belt_friction;
      belt_points.push_back({&cp, rows, contact.belt_speed_mps, sign, info->side});
    }
  }
  limit_belt_drive_force();
}

// A side's drive pushes its belts with at most RobotConfig::belt_force_limit_N. The solver bounds
// each belt row by mu N of its own point only, so a belt squeezed between two pieces (a squeeze
// rigid contacts leave undetermined, and warm starting keeps) could drive with any force. The
// rows along the belt of a side whose friction capacity, from last step's normal impulses,
// exceeds the limit are shortened by limit / capacity: a row of length s applies s times its
// impulse, so the side's drive force stays within the limit (the cross rows are passive friction
// and keep mu N).
void World::Impl::limit_belt_drive_force() {
  std::array<double, 2> normal_impulse = {0, 0};
  for (const BeltPoint& b : belt_points) normal_impulse[b.side] += b.point->m_appliedImpulse;
  std::array<double, 2> scale = {1, 1};
  const double limit_Ns = model.config.belt_force_limit_N * config.dt_s;
  for (int side = 0; side < 2; ++side) {
    const double capacity_Ns = config.belt_friction * normal_impulse[side];
    if (capacity_Ns > limit_Ns) scale[side] = limit_Ns / capacity_Ns;
  }
  for (const BeltPoint& b : belt_points) {
    const double s = scale[b.side];
    if (s >= 1.0) continue;
    btManifoldPoint& cp = *b.point;
    cp.m_lateralFrictionDir1 *= s;
    cp.m_contactMotion1 *= s;
    cp.m_appliedImpulseLateral1 /= s;
  }
}

void World::Impl::update_energy() {
  // Work of this step: the belt drive at every belt point (from the friction impulses the
  // solver applied), and each joint's torque times its mean rate over the step.
  for (const BeltPoint& b : belt_points) {
    const btManifoldPoint& cp = *b.point;
    const btVector3 impulse_on_robot =
        b.sign * (cp.m_appliedImpulseLateral1 * cp.m_lateralFrictionDir1 +
                  cp.m_appliedImpulseLateral2 * cp.m_lateralFrictionDir2);
    actuator_work += belt_drive_power(b.rows, b.speed_mps, to_eigen(impulse_on_robot));
  }
  belt_points.clear();
  for (HingeInfo& h : hinges) {
    const JointState s = joint_state(h);
    actuator_work += s.torque_Nm * 0.5 * (h.last_rate + s.velocity_radps) * config.dt_s;
    h.last_rate = s.velocity_radps;
  }
  body_energies.clear();
  for (const BodyInfo& b : bodies)
    body_energies.push_back(body_energy(*b.body, config.gravity_mps2));
  for (const auto& b : loose_bodies) body_energies.push_back(body_energy(*b, config.gravity_mps2));
  audit.add(time, body_energies, actuator_work);
}

std::string World::Impl::body_name(int index) const {
  if (index < static_cast<int>(bodies.size())) return model.links[bodies[index].root_link].name;
  return "loose piece " + std::to_string(index - static_cast<int>(bodies.size()));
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
    const BodyInfo& body = bodies[robot_object->getUserIndex()];
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& cp = manifold->getContactPoint(p);
      if (cp.getDistance() > 1e-3 && cp.getAppliedImpulse() <= 0) continue;
      const int child = robot0 ? cp.m_index0 : cp.m_index1;
      Contact c;
      const btVector3 n_out = robot0 ? -cp.m_normalWorldOnB : cp.m_normalWorldOnB;
      if (child >= 0 && child < static_cast<int>(body.children.size())) {
        const ChildInfo& info = body.children[child];
        c.link = info.link;
        c.flipper = info.flipper;
        if (info.belt >= 0) {
          btVector3 axis_W = body.body->getWorldTransform().getBasis() * info.axis_P;
          const bool side = !on_belt_surface(to_eigen(axis_W), to_eigen(n_out));
          if (info.main_belt) {
            c.part = side ? RobotPart::kHull : RobotPart::kMainBelt;
          } else {
            c.part = side ? RobotPart::kFlipperSide : RobotPart::kFlipperBelt;
          }
        } else if (info.sensor) {
          c.part = RobotPart::kSensor;
        } else if (info.flipper >= 0) {
          c.part = RobotPart::kFlipperSide;
        } else {
          c.part = RobotPart::kHull;
        }
      }
      c.p_W = to_eigen(robot0 ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA());
      c.n_W = to_eigen(-n_out);
      c.normal_impulse_Ns = cp.getAppliedImpulse();
      c.depth_m = -cp.getDistance();
      c.with_loose_piece = other_object->getUserIndex2() == kTagLoose;
      contacts.push_back(c);
    }
  }
}

void World::Impl::check_divergence() {
  std::string reason;
  for (size_t g = 0; g < bodies.size() && reason.empty(); ++g) {
    const btRigidBody* rb = bodies[g].body.get();
    const btTransform& T = rb->getWorldTransform();
    const std::string name = model.links[bodies[g].root_link].name;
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
    } else if (T.getOrigin().z() < terrain_min_z - config.below_terrain_m) {
      reason = "body '" + name + "' fell below the terrain";
    }
  }
  for (size_t k = 0; k < loose_bodies.size() && reason.empty(); ++k) {
    if (!finite(loose_bodies[k]->getWorldTransform().getOrigin()) ||
        !finite(loose_bodies[k]->getLinearVelocity())) {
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
  s.angle_rad = hinge_angle(h);
  const btRigidBody& a = *bodies[h.body_a].body;
  const btRigidBody& b = *bodies[h.body_b].body;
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
  const auto& pd = model.config.joint_pd;
  const bool sample = steps % pd_period_steps == 0;
  for (int f = 0; f < 4; ++f) {
    if (flipper_hinge[f] < 0) continue;
    HingeInfo& h = hinges[flipper_hinge[f]];
    if (sample) {
      const double q = hinge_angle(h);
      const btRigidBody& a = *bodies[h.body_a].body;
      const btRigidBody& b = *bodies[h.body_b].body;
      const btVector3 axis_W =
          a.getWorldTransform().getBasis() * h.hinge->getAFrame().getBasis().getColumn(2);
      const double qd = axis_W.dot(b.getAngularVelocity() - a.getAngularVelocity());
      const double e = flipper_targets[f] - q;
      const double period = pd_period_steps * config.dt_s;
      const double pd_tau = pd.kp_Nm_per_rad * e - pd.kd_Nms_per_rad * qd;
      // Integrate near the target, or when the joint stalls short of it under load; never
      // while saturated or while moving toward a far target (that would overshoot).
      if ((std::abs(e) < pd.integral_band_rad || std::abs(qd) < 0.1) &&
          std::abs(pd_tau + h.integral_torque) < h.effort) {
        h.integral_torque += pd.ki_Nm_per_rad_s * e * period;
        h.integral_torque = std::clamp(h.integral_torque, -h.effort, h.effort);
      }
      h.held_torque = std::clamp(pd_tau + h.integral_torque, -h.effort, h.effort);
    }
    // The motor pushes toward the speed limit with at most the PD torque: below the limit it
    // applies exactly the PD torque, at the limit only what holds the speed (a gear motor's
    // no-load speed), solved implicitly so stiff gains stay stable.
    const double tau = h.held_torque;
    if (std::abs(tau) < 1e-9) {
      h.hinge->enableAngularMotor(false, 0.0, 0.0);
    } else {
      h.hinge->enableAngularMotor(true, kHingeSign * (tau > 0 ? h.velocity : -h.velocity),
                                  std::abs(tau) * config.dt_s);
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
    int h = impl_->flipper_hinge[f];
    if (h < 0) continue;
    const auto& hinge = impl_->hinges[h];
    impl_->flipper_targets[f] =
        hinge.limited ? std::clamp(angles_rad[f], hinge.lower, hinge.upper) : angles_rad[f];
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
  const auto& b = impl_->bodies[0];
  return to_pose(b.body->getWorldTransform()) * impl_->X_PL[b.root_link];
}

Twist World::twist() const {
  const btRigidBody& rb = *impl_->bodies[0].body;
  Twist t;
  t.w_W = to_eigen(rb.getAngularVelocity());
  const core::Vec3 p_R = X_WR().translation();
  t.v_W = to_eigen(rb.getVelocityInLocalPoint(to_bt(p_R) - rb.getCenterOfMassPosition()));
  return t;
}

std::array<JointState, 4> World::flipper_states() const {
  std::array<JointState, 4> s{};
  for (int f = 0; f < 4; ++f) {
    if (impl_->flipper_hinge[f] >= 0)
      s[f] = impl_->joint_state(impl_->hinges[impl_->flipper_hinge[f]]);
  }
  return s;
}

std::vector<JointState> World::joint_states() const {
  std::vector<JointState> s(impl_->model.joints.size());
  for (size_t j = 0; j < s.size(); ++j) {
    if (impl_->hinge_of_joint[j] >= 0)
      s[j] = impl_->joint_state(impl_->hinges[impl_->hinge_of_joint[j]]);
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
    X[i] =
        to_pose(impl_->bodies[impl_->body_of_link[i]].body->getWorldTransform()) * impl_->X_PL[i];
  }
}

std::vector<core::Pose> World::loose_piece_poses_W() const {
  std::vector<core::Pose> X_WP;
  loose_piece_poses_W(X_WP);
  return X_WP;
}

void World::loose_piece_poses_W(std::vector<core::Pose>& X_WP) const {
  X_WP.resize(impl_->loose_bodies.size());
  for (size_t k = 0; k < X_WP.size(); ++k) {
    X_WP[k] = to_pose(impl_->loose_bodies[k]->getWorldTransform()) * impl_->loose_X_BodyP[k];
  }
}

const std::vector<Contact>& World::contacts() const { return impl_->contacts; }
std::array<double, 2> World::belt_speeds() const { return impl_->belt_speed; }
double World::robot_mass_kg() const { return impl_->mass; }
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
