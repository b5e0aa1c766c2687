#include "sim/terrain_collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "core/error.hpp"
#include "sim/bullet_convert.hpp"
#include "sim/hull_shape.hpp"

namespace crawlbench::sim {
namespace {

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

}  // namespace

TerrainCollision::TerrainCollision(const terrain::TerrainMesh& terrain, double collision_margin_m,
                                   btDynamicsWorld& world)
    : world_(world) {
  if (terrain.triangles.empty() || terrain.vertices_W.size() < 3) {
    throw core::InputError("sim::World: the terrain mesh has no triangles");
  }
  vertices_.reserve(terrain.vertices_W.size() * 3);
  min_z_ = std::numeric_limits<double>::infinity();
  for (const auto& v : terrain.vertices_W) {
    vertices_.push_back(v.x());
    vertices_.push_back(v.y());
    vertices_.push_back(v.z());
    min_z_ = std::min(min_z_, v.z());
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
    for (int c = 0; c < 3; ++c) indices_.push_back(static_cast<int>(t[c]));
  }
  if (indices_.empty()) {
    throw core::InputError("sim::World: the terrain has no triangles outside its convex solids");
  }
  // Every check before the first body goes into the world: a constructor that throws has no
  // destructor to take them out again.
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
  }
  array_ = std::make_unique<btTriangleIndexVertexArray>(
      static_cast<int>(indices_.size() / 3), indices_.data(), 3 * sizeof(int),
      static_cast<int>(n_vertices), vertices_.data(), 3 * sizeof(btScalar));
  build_edge_info();
  mesh_shape_ = std::make_unique<btBvhTriangleMeshShape>(array_.get(), true);
  mesh_shape_->setMargin(0.0);
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, mesh_shape_.get());
  mesh_body_ = std::make_unique<btRigidBody>(ci);
  mesh_body_->setUserIndex2(kTagTerrain);
  mesh_body_->setFriction(1.0);
  world_.addRigidBody(mesh_body_.get());

  for (size_t k = 0; k < terrain.convex_solids.size(); ++k) {
    const terrain::ConvexSolid& solid = terrain.convex_solids[k];
    std::vector<core::Vec3> points;
    for (uint32_t t = solid.first_triangle; t < solid.first_triangle + solid.triangle_count; ++t) {
      for (uint32_t v : terrain.triangles[t]) points.push_back(terrain.vertices_W[v]);
    }
    core::Vec3 centroid = core::Vec3::Zero();
    for (const auto& p : points) centroid += p;
    centroid /= static_cast<double>(points.size());
    for (auto& p : points) p -= centroid;
    auto hull = std::make_unique<ClimbingHullShape>(points, collision_margin_m);
    btRigidBody::btRigidBodyConstructionInfo sci(0.0, nullptr, hull.get());
    auto body = std::make_unique<btRigidBody>(sci);
    body->setWorldTransform(btTransform(btMatrix3x3::getIdentity(), to_bt(centroid)));
    body->setUserIndex(static_cast<int>(k));
    body->setUserIndex2(kTagSolid);
    body->setFriction(1.0);
    world_.addRigidBody(body.get());
    solid_bodies_.push_back(std::move(body));
    shapes_.push_back(std::move(hull));
  }

  for (size_t k = 0; k < terrain.loose_pieces.size(); ++k) {
    const auto& piece = terrain.loose_pieces[k];
    const core::Vec3 centroid = centre_of_mass(piece.vertices_P, piece.triangles);
    std::vector<core::Vec3> points_Body;
    points_Body.reserve(piece.vertices_P.size());
    for (const auto& v : piece.vertices_P) points_Body.push_back(v - centroid);
    auto hull = std::make_unique<ClimbingHullShape>(points_Body, collision_margin_m);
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
    world_.addRigidBody(body.get());
    X_BodyP_.push_back(X_PBody.inverse());
    loose_bodies_.push_back(std::move(body));
    shapes_.push_back(std::move(hull));
  }
}

TerrainCollision::~TerrainCollision() {
  for (auto& b : loose_bodies_) world_.removeRigidBody(b.get());
  for (auto& b : solid_bodies_) world_.removeRigidBody(b.get());
  if (mesh_body_) world_.removeRigidBody(mesh_body_.get());
}

core::Pose TerrainCollision::X_WP(size_t k) const {
  return to_pose(loose_bodies_[k]->getWorldTransform()) * X_BodyP_[k];
}

btVector3 TerrainCollision::vertex(int i) const {
  return btVector3(vertices_[3 * i], vertices_[3 * i + 1], vertices_[3 * i + 2]);
}

void TerrainCollision::build_edge_info() {
  // Weld vertices by position (generators may duplicate them per face) and find each edge's
  // neighbour triangle.
  const size_t n_tri = indices_.size() / 3;
  std::map<std::array<int64_t, 3>, int> weld;
  std::vector<int> id(vertices_.size() / 3);
  for (size_t i = 0; i < id.size(); ++i) {
    const btVector3 v = vertex(static_cast<int>(i));
    const std::array<int64_t, 3> key = {std::llround(v.x() * 1e6), std::llround(v.y() * 1e6),
                                        std::llround(v.z() * 1e6)};
    id[i] = weld.emplace(key, static_cast<int>(weld.size())).first->second;
  }
  triangle_normal_.resize(n_tri);
  smooth_edge_.assign(n_tri, {false, false, false});
  crease_edge_.assign(n_tri, {false, false, false});
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> edges;  // -> (triangle, edge)
  for (size_t t = 0; t < n_tri; ++t) {
    const int* tri = &indices_[3 * t];
    btVector3 n = (vertex(tri[1]) - vertex(tri[0])).cross(vertex(tri[2]) - vertex(tri[0]));
    triangle_normal_[t] = n.length2() > 0 ? n.normalized() : btVector3(0, 0, 1);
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
      const btVector3& n_t = triangle_normal_[t];
      const btVector3& n_u = triangle_normal_[u];
      bool smooth = n_t.dot(n_u) > kFlatCos;
      if (!smooth) {
        // Concave when the neighbour's far vertex lies above this triangle's plane.
        const int* tu = &indices_[3 * u];
        const btVector3 far = vertex(tu[(f + 2) % 3]);
        smooth = (far - vertex(indices_[3 * t])).dot(n_t) > 1e-9;
      }
      smooth_edge_[t][e] = smooth;
      crease_edge_[t][e] = !smooth;
    }
  }
}

double TerrainCollision::edge_distance(size_t t, int e, const btVector3& p) const {
  const int* tri = &indices_[3 * t];
  const btVector3 va = vertex(tri[e]);
  const btVector3 ab = vertex(tri[(e + 1) % 3]) - va;
  const double s = std::clamp((p - va).dot(ab) / ab.length2(), 0.0, 1.0);
  return (p - (va + s * ab)).length();
}

bool TerrainCollision::near_crease(size_t t, const btVector3& p_W, double reach_m) const {
  if (t >= crease_edge_.size()) return false;
  for (int e = 0; e < 3; ++e) {
    if (crease_edge_[t][e] && edge_distance(t, e, p_W) < reach_m) return true;
  }
  return false;
}

void TerrainCollision::fix_internal_edge(btManifoldPoint& cp, bool terrain_is_a) const {
  const int t = terrain_is_a ? cp.m_index0 : cp.m_index1;
  if (t < 0 || t >= static_cast<int>(triangle_normal_.size())) return;
  const int* tri = &indices_[3 * t];
  const btVector3 p_terrain = terrain_is_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
  const btVector3& n_face = triangle_normal_[t];
  if (std::abs(n_face.dot(cp.m_normalWorldOnB)) > 0.9999) return;
  constexpr double kEdgeDistance = 0.01;
  bool near_smooth = false;
  for (int e = 0; e < 3 && !near_smooth; ++e) {
    near_smooth = smooth_edge_[t][e] && edge_distance(t, e, p_terrain) < kEdgeDistance;
  }
  // On a convex crease too (a ridge's crest, a nosing, where a diagonal of a thin triangle
  // ends) the contact touches the crease, and any normal between its faces' is physical: a
  // belt lying across the crest takes its own face's, which GJK gives. The face normal there
  // pushed a track on a 45° ridge's crest with its flank's normal.
  if (!near_smooth || near_crease(static_cast<size_t>(t), p_terrain, kEdgeDistance)) return;
  // normalWorldOnB points from B to A.
  const btVector3 n_new = n_face.dot(cp.m_normalWorldOnB) >= 0 ? n_face : -n_face;
  const btVector3 v0 = vertex(tri[0]);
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

}  // namespace crawlbench::sim
