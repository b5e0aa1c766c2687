// URDF (urdfdom) + meshes (assimp) + robot.yaml -> RobotModel.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/mesh_import.hpp"
#include "core/robot_part.hpp"
#include "robot/robot_model.hpp"
#include "robot/tessellate.hpp"

namespace crawlbench::robot {

namespace fs = std::filesystem;

namespace {

core::Pose to_pose(const urdf::Pose& p) {
  core::Pose X = core::Pose::Identity();
  X.translation() = core::Vec3(p.position.x, p.position.y, p.position.z);
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  if (q.norm() < 1e-12) q = Eigen::Quaterniond::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

/// Resolves a URDF mesh reference: package://<pkg>/<rest>, file://<abs>, or a path relative to
/// the URDF folder. For package:// the URDF folder (or its parent) is taken as the package root.
fs::path resolve_mesh(const std::string& filename, const fs::path& base, const std::string& where) {
  const std::string kPackage = "package://";
  const std::string kFile = "file://";
  std::vector<fs::path> candidates;
  if (filename.rfind(kPackage, 0) == 0) {
    std::string rest = filename.substr(kPackage.size());
    auto slash = rest.find('/');
    std::string package = slash == std::string::npos ? rest : rest.substr(0, slash);
    std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    candidates.push_back(base / inside);
    candidates.push_back(base.parent_path() / inside);
    candidates.push_back(base.parent_path() / package / inside);
  } else if (filename.rfind(kFile, 0) == 0) {
    candidates.push_back(fs::path(filename.substr(kFile.size())));
  } else {
    fs::path p(filename);
    candidates.push_back(p.is_absolute() ? p : base / p);
  }
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.lexically_normal();
  }
  std::string tried;
  for (const auto& c : candidates) {
    tried += ' ';
    tried += c.lexically_normal().string();
  }
  throw core::FileError(where + ": mesh file '" + filename + "' not found (tried:" + tried + ")");
}

/// Reads every triangle of a mesh file, in the file's frame, scaled.
void read_mesh(const fs::path& file, const core::Vec3& scale, const std::string& where,
               std::vector<core::Vec3>& vertices, std::vector<std::array<uint32_t, 3>>& triangles) {
  std::unique_ptr<core::MeshImport> mesh_file;
  try {
    mesh_file = std::make_unique<core::MeshImport>(
        file,
        core::MeshImport::Options{aiProcess_Triangulate | aiProcess_JoinIdenticalVertices, false});
  } catch (const core::FileError& e) {
    throw core::FileError(where + ": " + e.what());
  }
  const aiScene* scene = &mesh_file->scene();
  std::function<void(const aiNode*, const aiMatrix4x4&)> walk = [&](const aiNode* node,
                                                                    const aiMatrix4x4& parent) {
    aiMatrix4x4 T = parent * node->mTransformation;
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
      auto offset = static_cast<uint32_t>(vertices.size());
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        aiVector3D p = T * mesh->mVertices[v];
        vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
      }
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines carry no surface
        triangles.push_back(
            {offset + face.mIndices[0], offset + face.mIndices[1], offset + face.mIndices[2]});
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], T);
  };
  walk(scene->mRootNode, aiMatrix4x4());
  if (vertices.size() < 4) {
    throw core::FileError(where + ": mesh '" + file.string() + "' has fewer than 4 vertices");
  }
}

CollisionShape make_shape(const urdf::Collision& collision, const fs::path& base,
                          const std::string& where) {
  CollisionShape shape;
  shape.name = collision.name;
  shape.X_LS = to_pose(collision.origin);
  if (!collision.geometry) throw core::InputError(where + ": collision without geometry");
  switch (collision.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = dynamic_cast<const urdf::Box&>(*collision.geometry);
      shape.kind = ShapeKind::kBox;
      shape.box_size_m = core::Vec3(box.dim.x, box.dim.y, box.dim.z);
      if (shape.box_size_m.minCoeff() <= 0)
        throw core::InputError(where + ": box size must be > 0");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = dynamic_cast<const urdf::Cylinder&>(*collision.geometry);
      shape.kind = ShapeKind::kCylinder;
      shape.radius_m = cyl.radius;
      shape.length_m = cyl.length;
      if (cyl.radius <= 0 || cyl.length <= 0) {
        throw core::InputError(where + ": cylinder radius and length must be > 0");
      }
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = dynamic_cast<const urdf::Sphere&>(*collision.geometry);
      shape.kind = ShapeKind::kSphere;
      shape.radius_m = sphere.radius;
      if (sphere.radius <= 0) throw core::InputError(where + ": sphere radius must be > 0");
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = dynamic_cast<const urdf::Mesh&>(*collision.geometry);
      shape.kind = ShapeKind::kConvexMesh;
      fs::path file = resolve_mesh(mesh.filename, base, where);
      shape.source = file.string();
      std::vector<core::Vec3> vertices;
      std::vector<std::array<uint32_t, 3>> triangles;
      read_mesh(file, core::Vec3(mesh.scale.x, mesh.scale.y, mesh.scale.z), where, vertices,
                triangles);
      shape.hull_points_S = vertices;
      shape.vertices_L.reserve(vertices.size());
      for (const auto& v : vertices) shape.vertices_L.push_back(shape.X_LS * v);
      shape.triangles = std::move(triangles);
      return shape;
    }
  }
  tessellate(shape);
  return shape;
}

RobotModel build_model(const urdf::ModelInterface& urdf_model, const fs::path& base) {
  RobotModel model;
  model.name = urdf_model.getName();
  auto root = urdf_model.getRoot();
  if (!root) throw core::InputError("URDF '" + model.name + "' has no root link");
  // Depth-first from the root: parents come before children.
  std::map<std::string, int> link_index;
  std::function<void(const urdf::LinkConstSharedPtr&)> add_link =
      [&](const urdf::LinkConstSharedPtr& ulink) {
        int index = static_cast<int>(model.links.size());
        link_index[ulink->name] = index;
        Link link;
        link.name = ulink->name;
        const std::string where = "link '" + ulink->name + "'";
        if (ulink->inertial) {
          const auto& in = *ulink->inertial;
          if (in.mass < 0) throw core::InputError(where + ": negative mass");
          link.mass_kg = in.mass;
          core::Pose X_LI = to_pose(in.origin);
          link.com_L = X_LI.translation();
          core::Mat3 I;
          I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
          link.inertia_L = X_LI.linear() * I * X_LI.linear().transpose();
        }
        for (const auto& c : ulink->collision_array) {
          if (c) link.collisions.push_back(make_shape(*c, base, where));
        }
        model.links.push_back(std::move(link));
        for (const auto& child : ulink->child_links) add_link(child);
      };
  add_link(root);
  model.root_link = 0;
  // Joints, in link order (each non-root link has exactly one parent joint).
  for (size_t i = 1; i < model.links.size(); ++i) {
    auto ulink = urdf_model.getLink(model.links[i].name);
    auto ujoint = ulink->parent_joint;
    if (!ujoint) throw core::InputError("link '" + ulink->name + "' has no parent joint");
    const std::string where = "joint '" + ujoint->name + "'";
    Joint joint;
    joint.name = ujoint->name;
    joint.parent_link = link_index.at(ujoint->parent_link_name);
    joint.child_link = static_cast<int>(i);
    joint.X_PJ = to_pose(ujoint->parent_to_joint_origin_transform);
    core::Vec3 axis(ujoint->axis.x, ujoint->axis.y, ujoint->axis.z);
    switch (ujoint->type) {
      case urdf::Joint::FIXED:
        joint.type = JointType::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FLOATING:
        throw core::InputError(where +
                               ": floating joints are not supported (the robot's root "
                               "is free already; other free links would need a joint)");
      case urdf::Joint::PLANAR:
        throw core::InputError(where + ": planar joints are not supported");
      default:
        throw core::InputError(where + ": unknown joint type");
    }
    if (joint.type != JointType::kFixed) {
      if (axis.norm() < 1e-9) throw core::InputError(where + ": zero axis");
      joint.axis_J = axis.normalized();
    }
    if (ujoint->limits) {
      joint.lower = ujoint->limits->lower;
      joint.upper = ujoint->limits->upper;
      joint.effort = ujoint->limits->effort;
      joint.velocity = ujoint->limits->velocity;
      if ((joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) &&
          joint.lower > joint.upper) {
        throw core::InputError(where + ": lower limit above upper limit");
      }
    } else if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
      throw core::InputError(where + ": revolute and prismatic joints need <limit>");
    }
    if (ujoint->mimic) model.warnings.push_back(where + ": <mimic> is not supported; ignored");
    if (ujoint->safety) {
      model.warnings.push_back(where + ": <safety_controller> is not supported; ignored");
    }
    if (ujoint->calibration) model.warnings.push_back(where + ": <calibration> ignored");
    if (ujoint->dynamics && (ujoint->dynamics->damping != 0 || ujoint->dynamics->friction != 0)) {
      model.warnings.push_back(where + ": <dynamics> damping/friction are not simulated; ignored");
    }
    model.links[i].parent_joint = static_cast<int>(model.joints.size());
    model.links[joint.parent_link].child_joints.push_back(static_cast<int>(model.joints.size()));
    model.joints.push_back(std::move(joint));
  }
  return model;
}

}  // namespace

std::optional<int> RobotModel::find_link(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return std::nullopt;
}

std::optional<int> RobotModel::find_joint(const std::string& joint_name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  return std::nullopt;
}

double RobotModel::total_mass_kg() const {
  double m = 0;
  for (const auto& l : links) m += l.mass_kg;
  return m;
}

std::vector<core::Pose> RobotModel::link_poses_root(const std::vector<double>& q) const {
  std::vector<core::Pose> X(links.size(), core::Pose::Identity());
  for (size_t i = 0; i < links.size(); ++i) {
    int j = links[i].parent_joint;
    if (j < 0) continue;
    const Joint& joint = joints[j];
    core::Pose X_JC = core::Pose::Identity();
    double qj = j < static_cast<int>(q.size()) ? q[j] : 0.0;
    if (joint.type == JointType::kRevolute || joint.type == JointType::kContinuous) {
      X_JC.linear() = Eigen::AngleAxisd(qj, joint.axis_J).toRotationMatrix();
    } else if (joint.type == JointType::kPrismatic) {
      X_JC.translation() = qj * joint.axis_J;
    }
    X[i] = X[joint.parent_link] * joint.X_PJ * X_JC;  // parents precede children
  }
  return X;
}

RobotModel load_urdf_string(const std::string& text, const fs::path& base,
                            const std::string& name) {
  urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(text);
  if (!urdf_model) {
    throw core::FileError("cannot parse URDF " + name +
                          " (urdfdom rejected it; its message is on stderr)");
  }
  try {
    return build_model(*urdf_model, base);
  } catch (const core::FileError& e) {
    throw core::FileError(name + ": " + e.what());
  } catch (const core::InputError& e) {
    throw core::InputError(name + ": " + e.what());
  }
}

RobotModel load_urdf(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw core::FileError("cannot open URDF '" + file.string() + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string name = "'";
  name += file.string();
  name += '\'';
  return load_urdf_string(buffer.str(), file.parent_path(), name);
}

void attach_robot_config(RobotModel& model, const RobotConfig& config, const std::string& source) {
  std::vector<std::string> problems;
  auto need_link = [&](const std::string& name, const std::string& what) -> int {
    auto i = model.find_link(name);
    if (!i) {
      std::string known;
      for (const auto& l : model.links) known += (known.empty() ? "" : ", ") + l.name;
      problems.push_back(what + ": link '" + name + "' is not in the URDF (links: " + known + ")");
      return -1;
    }
    return *i;
  };
  model.config = config;
  model.has_robot_config = true;
  model.belts.clear();
  for (size_t b = 0; b < config.belts.size(); ++b) {
    const auto& bc = config.belts[b];
    ResolvedBelt belt;
    belt.config = bc;
    belt.link = need_link(bc.link, "belts[" + std::to_string(b) + "]");
    if (belt.link >= 0) {
      const auto& link = model.links[belt.link];
      if (bc.collisions.empty()) {
        for (size_t c = 0; c < link.collisions.size(); ++c) belt.collisions.push_back(int(c));
      }
      for (const auto& cname : bc.collisions) {
        bool found = false;
        for (size_t c = 0; c < link.collisions.size(); ++c) {
          if (link.collisions[c].name == cname) {
            belt.collisions.push_back(int(c));
            found = true;
          }
        }
        if (!found) {
          problems.push_back("belts[" + std::to_string(b) + "]: link '" + bc.link +
                             "' has no collision element named '" + cname + "'");
        }
      }
      if (belt.collisions.empty()) {
        problems.push_back("belts[" + std::to_string(b) + "]: link '" + bc.link +
                           "' has no collision geometry to drive");
      }
    }
    model.belts.push_back(std::move(belt));
  }
  for (int f = 0; f < 4; ++f) {
    auto j = model.find_joint(config.flipper_joints[f]);
    if (!j) {
      problems.push_back(std::string("flipper_joints[") + core::kFlipperNames[f] + "]: joint '" +
                         config.flipper_joints[f] + "' is not in the URDF");
      continue;
    }
    if (model.joints[*j].type != JointType::kRevolute &&
        model.joints[*j].type != JointType::kContinuous) {
      problems.push_back("flipper joint '" + config.flipper_joints[f] + "' is not revolute");
      continue;
    }
    model.flipper_joints[f] = *j;
    if (config.flipper_limit_rad > 0) {
      model.joints[*j].type = JointType::kRevolute;
      model.joints[*j].lower = -config.flipper_limit_rad;
      model.joints[*j].upper = config.flipper_limit_rad;
    }
  }
  model.sensor_links.clear();
  for (const auto& s : config.sensor_links) {
    int i = need_link(s, "sensor_links");
    if (i >= 0) model.sensor_links.push_back(i);
  }
  model.lidar_link = need_link(config.lidar_link, "lidar_link");
  model.imu_link = need_link(config.imu_link, "imu_link");
  if (!problems.empty()) {
    std::string message = source + " does not match the URDF:";
    for (const auto& p : problems) message += "\n  " + p;
    throw core::InputError(message);
  }
}

RobotModel load_robot(const fs::path& robot_yaml) {
  RobotConfig config = core::read_config_file(robot_yaml, read_robot_config);
  fs::path urdf = fs::path(config.urdf);
  if (urdf.is_relative()) urdf = robot_yaml.parent_path() / urdf;
  RobotModel model = load_urdf(urdf);
  std::string name = "'";
  name += robot_yaml.string();
  name += '\'';
  attach_robot_config(model, config, name);
  return model;
}

}  // namespace crawlbench::robot
