// Fuzz target `robot`: robot.yaml reading, URDF loading and their match.
#include <optional>
#include <string>
#include <string_view>

#include "core/config_reader.hpp"
#include "core/error.hpp"
#include "fuzz/fuzz_targets.hpp"
#include "robot/robot_config.hpp"
#include "robot/robot_model.hpp"

namespace crawlbench::fuzz {
namespace {

// The folder URDF mesh references resolve in: the scratch folder, holding a tetrahedron under
// each mesh name of assets/crawler, so that the crawler's URDF builds in microseconds (mesh
// files themselves are the `mesh` target's inputs).
const std::filesystem::path& mesh_directory() {
  static const std::filesystem::path dir = [] {
    const char* tetrahedron =
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    for (const char* name :
         {"chassis", "track_rear", "track_mid", "track_front", "flipper_root", "flipper_tip"}) {
      write_scratch_file(std::string("robot_meshes/meshes/") + name + ".obj", tetrahedron);
    }
    return scratch_directory() / "robot_meshes";
  }();
  return dir;
}

std::optional<robot::RobotConfig> read_config(std::string_view text) {
  try {
    return core::read_config_string(text, "robot.yaml", robot::read_robot_config);
  } catch (const core::InputError& e) {
    note_refusal(e);
    return std::nullopt;
  }
}

std::optional<robot::RobotModel> load_model(std::string_view text) {
  try {
    return robot::load_urdf_string(std::string(text), mesh_directory(), "'fuzz.urdf'");
  } catch (const core::InputError& e) {  // FileError for an unreadable URDF or mesh
    note_refusal(e);
    return std::nullopt;
  }
}

}  // namespace

// Input: robot.yaml text, a NUL byte, URDF text: both are read and the config attached to the
// model as load_robot() does. Without a NUL byte the whole input is read as either.
void robot_body(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t nul = input.find('\0');
  if (nul == std::string_view::npos) {
    (void)read_config(input);
    (void)load_model(input);
    return;
  }
  const std::optional<robot::RobotConfig> config = read_config(input.substr(0, nul));
  std::optional<robot::RobotModel> model = load_model(input.substr(nul + 1));
  if (!config || !model) return;
  try {
    robot::attach_robot_config(*model, *config, "'robot.yaml'");
  } catch (const core::InputError& e) {
    note_refusal(e);
  }
}

}  // namespace crawlbench::fuzz
