#include "robot/tessellate.hpp"

#include <cmath>

namespace crawlbench::robot {

namespace {

void add_quad(std::vector<std::array<uint32_t, 3>>& t, uint32_t a, uint32_t b, uint32_t c,
              uint32_t d) {
  t.push_back({a, b, c});
  t.push_back({a, c, d});
}

}  // namespace

void tessellate(CollisionShape& shape) {
  std::vector<core::Vec3> v;
  std::vector<std::array<uint32_t, 3>> t;
  switch (shape.kind) {
    case ShapeKind::kBox: {
      core::Vec3 h = shape.box_size_m / 2;
      for (int i = 0; i < 8; ++i) {
        v.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                       (i & 4) ? h.z() : -h.z());
      }
      add_quad(t, 0, 2, 3, 1);  // -z
      add_quad(t, 4, 5, 7, 6);  // +z
      add_quad(t, 0, 1, 5, 4);  // -y
      add_quad(t, 2, 6, 7, 3);  // +y
      add_quad(t, 0, 4, 6, 2);  // -x
      add_quad(t, 1, 3, 7, 5);  // +x
      break;
    }
    case ShapeKind::kCylinder: {
      const int n = 32;
      const double r = shape.radius_m;
      const double hz = shape.length_m / 2;
      for (int i = 0; i < n; ++i) {
        double a = 2 * M_PI * i / n;
        v.emplace_back(r * std::cos(a), r * std::sin(a), -hz);
        v.emplace_back(r * std::cos(a), r * std::sin(a), hz);
      }
      const uint32_t bottom = static_cast<uint32_t>(v.size());
      v.emplace_back(0, 0, -hz);
      v.emplace_back(0, 0, hz);
      for (int i = 0; i < n; ++i) {
        uint32_t a0 = 2 * i, a1 = 2 * i + 1, b0 = 2 * ((i + 1) % n), b1 = b0 + 1;
        add_quad(t, a0, b0, b1, a1);
        t.push_back({bottom, b0, a0});
        t.push_back({bottom + 1, a1, b1});
      }
      break;
    }
    case ShapeKind::kSphere: {
      const int n_lon = 16;
      const int n_lat = 8;
      const double r = shape.radius_m;
      v.emplace_back(0, 0, -r);
      for (int j = 1; j < n_lat; ++j) {
        double phi = -M_PI / 2 + M_PI * j / n_lat;
        for (int i = 0; i < n_lon; ++i) {
          double a = 2 * M_PI * i / n_lon;
          v.emplace_back(r * std::cos(phi) * std::cos(a), r * std::cos(phi) * std::sin(a),
                         r * std::sin(phi));
        }
      }
      v.emplace_back(0, 0, r);
      const uint32_t top = static_cast<uint32_t>(v.size() - 1);
      auto ring = [&](int j, int i) { return uint32_t(1 + (j - 1) * n_lon + (i % n_lon)); };
      for (int i = 0; i < n_lon; ++i) {
        t.push_back({0, ring(1, i + 1), ring(1, i)});
        t.push_back({top, ring(n_lat - 1, i), ring(n_lat - 1, i + 1)});
        for (int j = 1; j < n_lat - 1; ++j) {
          add_quad(t, ring(j, i), ring(j, i + 1), ring(j + 1, i + 1), ring(j + 1, i));
        }
      }
      break;
    }
    case ShapeKind::kConvexMesh:
      return;  // the mesh's own triangles are used
  }
  shape.vertices_L.clear();
  for (const auto& p : v) shape.vertices_L.push_back(shape.X_LS * p);
  shape.triangles = std::move(t);
}

}  // namespace crawlbench::robot
