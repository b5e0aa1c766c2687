#pragma once
/// The tool's identity, stamped into every output record.

#include <string>

namespace crawlbench::core {

struct BuildInfo {
  std::string version;       ///< semantic version of crawlbench, from CMakeLists.txt
  std::string git_revision;  ///< short hash of the source tree at build time, "+dirty" if modified
  std::string build_type;    ///< CMAKE_BUILD_TYPE
  std::string compiler;      ///< compiler id and version
  std::string bullet_precision;  ///< "double": the one Bullet precision of this build
};

const BuildInfo& build_info();

}  // namespace crawlbench::core
