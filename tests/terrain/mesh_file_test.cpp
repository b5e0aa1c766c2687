// Terrains from files: meshes through assimp (units, scale, pose, errors naming the file) and
// heightmaps from 16-bit PNG and CSV.
#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>
#include <fstream>

#include "mesh_checks.hpp"
#include "terrain/terrain_spec.hpp"

// Assimp 5.2's STL importer leaks about 2.4 kB when it throws on a corrupt file (its own
// allocations, reproduced with a bare Importer::ReadFile). LeakSanitizer calls this hook in
// sanitizer builds; leaks anywhere else still fail the test.
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so"; }

namespace crawlbench::terrain {
namespace {

namespace fs = std::filesystem;

class MeshFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("crawlbench_mesh_file_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  TerrainMesh load(const std::string& yaml) {
    const TerrainSpec spec =
        core::read_config_string(yaml, (dir_ / "spec.yaml").string(), read_terrain_spec);
    core::Rng rng(1);
    return generate_terrain(spec, rng);
  }

  fs::path dir_;
};

// An ASCII STL of the box [0, sx] x [-sy/2, sy/2] x [0, sz] in the file's own units,
// triangles counter-clockwise seen from outside.
std::string box_stl(double sx, double sy, double sz) {
  const double v[8][3] = {{0, -sy / 2, 0},  {sx, -sy / 2, 0},  {sx, sy / 2, 0},  {0, sy / 2, 0},
                          {0, -sy / 2, sz}, {sx, -sy / 2, sz}, {sx, sy / 2, sz}, {0, sy / 2, sz}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::string s = "solid box\n";
  for (const auto& t : f) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int k : t) {
      s += "   vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " +
           std::to_string(v[k][2]) + "\n";
    }
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid box\n";
}

TEST_F(MeshFile, StlInMillimetresWithTheUnitOption) {
  // A 1000 x 600 x 250 mm block, 2 m ahead.
  write("block_mm.stl", box_stl(1000, 600, 250));
  const TerrainMesh mesh = load("type: mesh\nfile: " + (dir_ / "block_mm.stl").string() +
                                "\nunit: mm\npose: [2, 0, 0, 0, 0, 0]\n");
  HeightOracle oracle(mesh);
  EXPECT_NEAR(oracle.height_at(2.5, 0.0), 0.25, 1e-9);
  EXPECT_NEAR(oracle.height_at(2.01, 0.29), 0.25, 1e-9);
  EXPECT_NEAR(oracle.height_at(1.99, 0.0), 0.0, 1e-12);  // the ground plane
  EXPECT_NEAR(oracle.height_at(3.01, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(oracle.height_at(2.5, 0.31), 0.0, 1e-12);
  EXPECT_NEAR(mesh.course_length_m, 3.0, 1e-9);
  testing::expect_no_degenerate_triangles(mesh);
  testing::expect_closed_outward_solids(mesh);
  int mismatches = -1;
  EXPECT_LE(testing::oracle_vs_ray_cast(mesh, 10000, 4, &mismatches), 1e-3);
  EXPECT_EQ(mismatches, 0);
  // Without the unit it is read as metres: 250 m high.
  const TerrainMesh metres =
      load("type: mesh\nfile: " + (dir_ / "block_mm.stl").string() + "\nground: false\n");
  EXPECT_NEAR(HeightOracle(metres).height_at(500, 0), 250.0, 1e-9);
}

TEST_F(MeshFile, ScaleAndPoseAndCentimetres) {
  write("block.obj",
        "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nv 0 0 10\nv 100 0 10\nv 100 100 10\n"
        "v 0 100 10\nf 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
        "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  // 100 cm x 100 cm x 10 cm, doubled, yawed 90 deg about its origin, moved to x = 3.
  const TerrainMesh mesh = load("type: mesh\nfile: " + (dir_ / "block.obj").string() +
                                "\nunit: cm\nscale: 2\npose: [3, 0, 0.1, 0, 0, 90]\n");
  HeightOracle oracle(mesh);
  // After the yaw the block covers x in [1, 3], y in [0, 2], z in [0.1, 0.3].
  EXPECT_NEAR(oracle.height_at(2.0, 1.0), 0.3, 1e-9);
  EXPECT_NEAR(oracle.height_at(2.0, -0.5), 0.0, 1e-12);
  EXPECT_NEAR(oracle.height_at(3.5, 1.0), 0.0, 1e-12);
}

TEST_F(MeshFile, MissingEmptyAndCorruptFilesNameTheFile) {
  const fs::path missing = dir_ / "missing.stl";
  MeshSpec spec;
  spec.file = missing.string();
  core::Rng rng(1);
  const auto message = [&](const MeshSpec& s) -> std::string {
    try {
      generate_mesh(s, rng);
    } catch (const core::FileError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(spec).find(missing.string()), std::string::npos);
  EXPECT_NE(message(spec).find("does not exist"), std::string::npos);
  spec.file = write("empty.stl", "").string();
  EXPECT_NE(message(spec).find("empty.stl' is empty"), std::string::npos) << message(spec);
  spec.file =
      write("corrupt.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 1 2\n").string();
  EXPECT_NE(message(spec).find("corrupt.stl"), std::string::npos) << message(spec);
  spec.file =
      write("garbage.ply", std::string("ply\nformat binary_little_endian 1.0\n\x01\x02", 38))
          .string();
  EXPECT_NE(message(spec).find("garbage.ply"), std::string::npos) << message(spec);
  spec.file =
      write("truncated.ply", std::string("ply\nformat binary_little_endian 1.0\nelement vertex 8\n"
                                         "property float x\nproperty float y\nproperty float z\n"
                                         "element face 12\nproperty list uchar int vertex_indices\n"
                                         "end_header\n\x01\x02\x03"))
          .string();
  EXPECT_NE(message(spec).find("truncated.ply': it is truncated"), std::string::npos)
      << message(spec);
  spec.file = write("noise.obj", "this is not a mesh at all\n").string();
  EXPECT_NE(message(spec).find("noise.obj"), std::string::npos) << message(spec);
  // A reader names the missing file at its key.
  try {
    load("type: mesh\nfile: nowhere.dae\n");
    FAIL();
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.dae"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("file"), std::string::npos);
  }
}

// Files claiming 10^7 triangles (sparse: they take no disk) are refused from their headers,
// before assimp allocates anything for them; a file past the size limit from its size.
TEST_F(MeshFile, TenMillionTriangleFilesAreRefusedBeforeTheyAreRead) {
  core::Rng rng(1);
  const auto refusal = [&](const fs::path& file) -> std::string {
    MeshSpec spec;
    spec.file = file.string();
    try {
      generate_mesh(spec, rng);
    } catch (const core::FileError& e) {
      return e.what();
    }
    return "";
  };
  constexpr uint64_t kTriangles = 10'000'000;
  const fs::path stl = dir_ / "huge.stl";
  {
    std::string header(80, ' ');
    for (int b = 0; b < 4; ++b) header.push_back(static_cast<char>((kTriangles >> (8 * b)) & 255));
    std::ofstream(stl, std::ios::binary) << header;
  }
  fs::resize_file(stl, 84 + 50 * kTriangles);
  EXPECT_NE(refusal(stl).find("declares 10000000 triangles; at most 8388608 are read"),
            std::string::npos)
      << refusal(stl);
  const fs::path ply = write("huge.ply",
                             "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                             "property float x\nproperty float y\nproperty float z\n"
                             "element face 10000000\nproperty list uchar int vertex_indices\n"
                             "end_header\n");
  fs::resize_file(ply, fs::file_size(ply) + 13 * kTriangles + 36);
  EXPECT_NE(refusal(ply).find("declares 10000000 faces; at most 8388608"), std::string::npos)
      << refusal(ply);
  const fs::path obj = write("huge.obj", "v 0 0 0\n");
  fs::resize_file(obj, uint64_t{3} << 30);
  EXPECT_NE(refusal(obj).find("bytes; files of at most 2147483648 bytes are read"),
            std::string::npos)
      << refusal(obj);
}

// Writes a 16-bit greyscale PNG (libpng's simplified interface, linear samples).
void write_png16(const fs::path& path, int width, int height, const std::vector<uint16_t>& v) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = width;
  image.height = height;
  image.format = PNG_FORMAT_LINEAR_Y;
  ASSERT_TRUE(png_image_write_to_file(&image, path.c_str(), 0, v.data(), 0, nullptr));
}

TEST_F(MeshFile, HeightmapFromSixteenBitPng) {
  // 4 columns x 3 rows; row 0 is the top of the image (+y).
  const std::vector<uint16_t> v = {0,     1000,  2000,  3000,   //
                                   10000, 20000, 30000, 40000,  //
                                   65535, 65535, 65535, 65535};
  write_png16(dir_ / "dem.png", 4, 3, v);
  const TerrainMesh mesh = load("type: heightmap\nfile: " + (dir_ / "dem.png").string() +
                                "\ncell_m: 0.5\nheight_scale_m: 0.65535\ndistance_m: 1\n");
  HeightOracle oracle(mesh);
  // Column c at x = 1 + 0.5 c; row r at y = 0.5 - 0.5 r; height = value / 65535 * 0.65535.
  EXPECT_NEAR(oracle.height_at(1.0 + 1e-9, 0.5 - 1e-9), 0.0, 1e-6);
  EXPECT_NEAR(oracle.height_at(2.5 - 1e-9, 0.5 - 1e-9), 0.03, 1e-6);
  EXPECT_NEAR(oracle.height_at(1.5, 0.0), 0.2, 1e-6);
  EXPECT_NEAR(oracle.height_at(2.0, -0.5 + 1e-9), 0.65535, 1e-6);
  testing::expect_closed_outward_solids(mesh);
  // Not greyscale, or not a PNG at all: the error names the file.
  write("fake.png", "not a png");
  try {
    load("type: heightmap\nfile: " + (dir_ / "fake.png").string() + "\n");
    FAIL();
  } catch (const core::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("fake.png"), std::string::npos);
  }
}

TEST_F(MeshFile, HeightmapFromCsv) {
  write("dem.csv", "# heights in cm\n0, 10, 20\n30, 40, 50\n");
  const TerrainMesh mesh = load("type: heightmap\nfile: " + (dir_ / "dem.csv").string() +
                                "\ncell_m: 1\nheight_scale_m: 0.01\ndistance_m: 0\n");
  HeightOracle oracle(mesh);
  EXPECT_NEAR(oracle.height_at(1.0, 0.5 - 1e-9), 0.1, 1e-6);  // row 0 at +y
  EXPECT_NEAR(oracle.height_at(2.0 - 1e-9, -0.5 + 1e-9), 0.5, 1e-6);
  write("bad.csv", "0, 1, 2\n3, x, 5\n");
  try {
    load("type: heightmap\nfile: " + (dir_ / "bad.csv").string() + "\n");
    FAIL();
  } catch (const core::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv' line 2"), std::string::npos) << e.what();
  }
  write("ragged.csv", "0, 1, 2\n3, 4\n");
  EXPECT_THROW(load("type: heightmap\nfile: " + (dir_ / "ragged.csv").string() + "\n"),
               core::FileError);
}

}  // namespace
}  // namespace crawlbench::terrain
