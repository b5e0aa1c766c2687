#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "robot/robot_model.hpp"

namespace crawlbench::robot {
namespace {

const std::filesystem::path kAssets = std::filesystem::path(CRAWLBENCH_SOURCE_DIR) / "assets";

TEST(RobotLoader, LoadsTheCrawler) {
  RobotModel model = load_robot(kAssets / "crawler" / "robot.yaml");
  EXPECT_EQ(model.name, "crawler");
  EXPECT_EQ(model.links[model.root_link].name, "base_link");
  EXPECT_NEAR(model.total_mass_kg(), 47.0, 1e-9);
  EXPECT_TRUE(model.warnings.empty());
  // Flippers LF, LB, RF, RB at x = +-0.225, y = +-0.23, revolute +-70 deg.
  const double sx[4] = {1, -1, 1, -1};
  const double sy[4] = {1, 1, -1, -1};
  for (int f = 0; f < 4; ++f) {
    ASSERT_GE(model.flipper_joints[f], 0);
    const Joint& j = model.joints[model.flipper_joints[f]];
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_NEAR(j.X_PJ.translation().x(), 0.225 * sx[f], 1e-9);
    EXPECT_NEAR(j.X_PJ.translation().y(), 0.23 * sy[f], 1e-9);
    EXPECT_NEAR(j.upper, 70.0 * M_PI / 180.0, 1e-9);
    EXPECT_NEAR(j.lower, -70.0 * M_PI / 180.0, 1e-9);
    EXPECT_GT(j.effort, 0);
    EXPECT_GT(j.velocity, 0);
  }
  // Positive joint angle raises the tip: the flipper tip point (l_f along link x) goes up.
  for (int f = 0; f < 4; ++f) {
    std::vector<double> q(model.joints.size(), 0.0);
    q[model.flipper_joints[f]] = 0.3;
    auto X = model.link_poses_root(q);
    int link = model.joints[model.flipper_joints[f]].child_link;
    core::Vec3 tip = X[link] * core::Vec3(0.29, 0, 0);
    EXPECT_NEAR(tip.z(), 0.29 * std::sin(0.3), 1e-9) << f;
    EXPECT_NEAR(std::abs(tip.x()), 0.225 + 0.29 * std::cos(0.3), 1e-9) << f;
  }
  EXPECT_EQ(model.belts.size(), 6u);
  for (const auto& b : model.belts) EXPECT_FALSE(b.collisions.empty());
  // Track collision hulls came from the OBJ meshes through assimp.
  auto track = model.find_link("left_track");
  ASSERT_TRUE(track);
  ASSERT_EQ(model.links[*track].collisions.size(), 3u);
  double max_x = -1;
  double min_z = 1;
  for (const auto& c : model.links[*track].collisions) {
    EXPECT_EQ(c.kind, ShapeKind::kConvexMesh);
    for (const auto& p : c.vertices_L) {
      max_x = std::max(max_x, p.x());
      min_z = std::min(min_z, p.z());
    }
  }
  EXPECT_NEAR(max_x, 0.225 + 0.082, 1e-4);
  EXPECT_NEAR(min_z, -0.082, 1e-4);
  EXPECT_GE(model.lidar_link, 0);
  EXPECT_GE(model.imu_link, 0);
}

TEST(RobotLoader, MissingMeshIsNamed) {
  const std::string urdf = R"(<robot name="r"><link name="a"><collision><geometry>
      <mesh filename="meshes/nope.stl"/></geometry></collision></link></robot>)";
  try {
    load_urdf_string(urdf, "/tmp", "test.urdf");
    FAIL() << "no exception";
  } catch (const core::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.stl"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("link 'a'"), std::string::npos) << e.what();
  }
}

TEST(RobotLoader, UnreadableMeshIsNamed) {
  auto dir = std::filesystem::temp_directory_path() / "crawlbench_robot_loader_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.stl") << "this is not a mesh";
  const std::string urdf = R"(<robot name="r"><link name="a"><collision><geometry>
      <mesh filename="package://r/bad.stl"/></geometry></collision></link></robot>)";
  try {
    load_urdf_string(urdf, dir, "test.urdf");
    FAIL() << "no exception";
  } catch (const core::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.stl"), std::string::npos) << e.what();
  }
}

// A link's mesh gets the checks a mesh terrain's file gets: the inputs that hung, crashed or
// exhausted memory in assimp (the mesh fuzz target's findings) are refused, naming link and file.
TEST(RobotLoader, MeshesThatBreakAssimpAreRefusedAsForMeshTerrains) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "crawlbench_robot_loader_bad_meshes";
  fs::create_directories(dir);
  const fs::path regressions = fs::path(CRAWLBENCH_SOURCE_DIR) / "tests/fuzz/regressions/mesh";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"crash-assimp-ply-face-index-beyond-vertices", "ply"},
      {"crash-assimp-ply-face-without-vertices", "ply"},
      {"hang-ply-ascii-element-count-beyond-body", "ply"},
      {"hang-ply-binary-element-without-properties", "ply"},
      {"oom-assimp-collada-byte-a3-in-index-list", "dae"},
      {"timeout-assimp-collada-real-number-in-index-list", "dae"}};
  for (const auto& [name, extension] : cases) {
    const fs::path mesh = dir / (name + "." + extension);
    fs::copy_file(regressions / name, mesh, fs::copy_options::overwrite_existing);
    const std::string urdf =
        "<robot name=\"r\"><link name=\"a\"><collision><geometry><mesh "
        "filename=\"" +
        mesh.filename().string() + "\"/></geometry></collision></link></robot>";
    try {
      load_urdf_string(urdf, dir, "test.urdf");
      ADD_FAILURE() << name << ": no exception";
    } catch (const core::FileError& e) {
      EXPECT_NE(std::string(e.what()).find("link 'a'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("cannot read mesh '" + mesh.string() + "'"),
                std::string::npos)
          << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(RobotLoader, UnsupportedJointIsReported) {
  const std::string urdf = R"(<robot name="r"><link name="a"/><link name="b"/>
      <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>)";
  try {
    load_urdf_string(urdf, "/tmp", "test.urdf");
    FAIL() << "no exception";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("floating"), std::string::npos) << e.what();
  }
}

TEST(RobotLoader, MimicIsWarned) {
  const std::string urdf = R"(<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j1" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
      <joint name="j2" type="continuous"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/>
      <mimic joint="j1"/></joint></robot>)";
  RobotModel m = load_urdf_string(urdf, "/tmp", "test.urdf");
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("mimic"), std::string::npos);
}

TEST(RobotLoader, BadXmlIsAnError) {
  EXPECT_THROW(load_urdf_string("<robot name='r'><link", "/tmp", "t.urdf"), core::FileError);
}

TEST(RobotLoader, TrackAsChainOfSegmentsLoads) {
  // A tree with dozens of links: a base with two tracks of 24 wheel segments each, every
  // segment on a continuous joint with a cylinder and a sphere.
  std::string urdf = R"(<robot name="chain"><link name="base"><inertial><mass value="10"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
      <collision><geometry><box size="0.5 0.3 0.1"/></geometry></collision></link>)";
  int n = 0;
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i < 24; ++i, ++n) {
      std::string name = "seg" + std::to_string(n);
      urdf += "<link name='" + name +
              "'><inertial><mass value='0.1'/><inertia ixx='1e-4' ixy='0' "
              "ixz='0' iyy='1e-4' iyz='0' izz='1e-4'/></inertial><collision><origin rpy='1.5708 0 "
              "0'/><geometry><cylinder radius='0.03' length='0.05'/></geometry></collision>"
              "<collision><geometry><sphere radius='0.01'/></geometry></collision></link>";
      urdf += "<joint name='j" + std::to_string(n) + "' type='continuous'><parent link='" +
              (i == 0 ? std::string("base") : "seg" + std::to_string(n - 1)) + "'/><child link='" +
              name + "'/><origin xyz='0.02 " + (side ? "0.2" : "-0.2") +
              " 0'/><axis xyz='0 1 0'/></joint>";
    }
  }
  urdf += "</robot>";
  RobotModel m = load_urdf_string(urdf, "/tmp", "chain.urdf");
  EXPECT_EQ(m.links.size(), 49u);
  EXPECT_EQ(m.joints.size(), 48u);
  EXPECT_NEAR(m.total_mass_kg(), 10 + 48 * 0.1, 1e-9);
  for (const auto& l : m.links) {
    for (const auto& c : l.collisions) EXPECT_FALSE(c.triangles.empty());
  }
  // Parents precede children.
  for (const auto& j : m.joints) EXPECT_LT(j.parent_link, j.child_link);
}

TEST(RobotLoader, RobotYamlNamingAMissingLinkIsAClearError) {
  RobotModel m = load_urdf(kAssets / "crawler" / "crawler.urdf");
  RobotConfig c;
  c.belts.push_back({"left_trak", {}, Side::kLeft, BeltKind::kMain, core::Vec3::UnitY()});
  try {
    attach_robot_config(m, c, "robot.yaml");
    FAIL() << "no exception";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("left_trak"), std::string::npos) << e.what();
  }
}

TEST(RobotLoader, TessellatedPrimitivesAreClosed) {
  RobotModel m = load_robot(kAssets / "crawler" / "robot.yaml");
  // Every mesh edge is shared by exactly two triangles in opposite directions.
  for (const auto& l : m.links) {
    for (const auto& c : l.collisions) {
      std::map<std::pair<uint32_t, uint32_t>, int> edges;
      for (const auto& t : c.triangles) {
        for (int k = 0; k < 3; ++k) edges[{t[k], t[(k + 1) % 3]}]++;
      }
      for (const auto& [e, count] : edges) {
        EXPECT_EQ(count, 1) << l.name << " " << c.name;
        EXPECT_EQ(edges.count({e.second, e.first}), 1u) << l.name << " " << c.name;
      }
      // Outward: the signed volume is positive.
      double vol = 0;
      for (const auto& t : c.triangles) {
        vol += c.vertices_L[t[0]].dot(c.vertices_L[t[1]].cross(c.vertices_L[t[2]])) / 6;
      }
      EXPECT_GT(vol, 0) << l.name << " " << c.name;
    }
  }
}

}  // namespace
}  // namespace crawlbench::robot
