// The layer rule of src/README.md, checked on the source itself: every `#include` of every file
// under src/ and every crawlbench:: target a layer's CMakeLists.txt links. A layer may include
// only the layers its row allows (those below it), and the libraries that make a layer what it
// is stay in that layer: Bullet in sim, Embree in sensors, SQLite in analysis, MPI in
// distributed, dlopen and process spawning out of the controller stack (perception, control).
// The checker is a plain function of (path, text) pairs, so the tests below also plant
// violations and show that each one is caught.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace crawlbench::architecture {
namespace {

namespace fs = std::filesystem;

/// Each layer and the layers it may include, itself included; in the order of src/README.md
/// and src/CMakeLists.txt. `api` is the installed header folder src/api/crawlbench/, included
/// as "crawlbench/...".
const std::map<std::string, std::set<std::string>>& allowed_layers() {
  static const std::map<std::string, std::set<std::string>> table = {
      {"core", {"core"}},
      {"api", {"api"}},
      {"terrain", {"core", "terrain"}},
      {"robot", {"core", "robot"}},
      {"sim", {"core", "terrain", "robot", "sim"}},
      {"sensors", {"core", "terrain", "robot", "sensors"}},
      {"perception", {"core", "perception"}},
      {"control", {"core", "perception", "control"}},
      {"hosting", {"core", "api", "perception", "control", "hosting"}},
      {"batch", {"core", "batch"}},
      {"analysis", {"core", "batch", "analysis"}},
      {"study", {"core", "batch", "analysis", "study"}},
      {"runner",
       {"core", "api", "terrain", "robot", "sim", "sensors", "perception", "control", "hosting",
        "batch", "runner"}},
      {"distributed", {"core", "batch", "analysis", "study", "distributed"}},
      {"report",
       {"core", "terrain", "robot", "sensors", "perception", "batch", "analysis", "study",
        "report"}},
      {"app",
       {"core", "api", "terrain", "robot", "sim", "sensors", "perception", "control", "hosting",
        "batch", "analysis", "study", "runner", "distributed", "report", "app"}},
  };
  return table;
}

/// A third-party header family and the only layers that may include it.
struct LibraryRule {
  std::string library;
  std::regex header;  ///< matched against the text between <>
  std::set<std::string> layers;
};

const std::vector<LibraryRule>& library_rules() {
  static const std::vector<LibraryRule> rules = {
      {"Bullet",
       std::regex(
           R"(^(btBulletDynamicsCommon|btBulletCollisionCommon)\.h$|^(BulletCollision|BulletDynamics|LinearMath|Bullet3[A-Za-z]*)/)"),
       {"sim"}},
      {"Embree", std::regex(R"(^embree[0-9]/)"), {"sensors"}},
      {"SQLite", std::regex(R"(^sqlite3\.h$)"), {"analysis"}},
      {"MPI", std::regex(R"(^mpi\.h$)"), {"distributed"}},
      // Plugins and child processes are the controller host's business; a controller stack
      // that runs on a robot unchanged loads no plugin and starts no process.
      {"dlopen", std::regex(R"(^dlfcn\.h$)"), {"hosting"}},
      {"process spawning", std::regex(R"(^spawn\.h$)"), {"hosting", "report", "app"}},
  };
  return rules;
}

/// crawlbench:: CMake targets that are not named after their layer.
std::string layer_of_target(const std::string& target) {
  if (target == "controller_api") return "api";
  if (target == "app_commands") return "app";
  return target;
}

struct SourceFile {
  std::string path;  ///< relative to the repository, e.g. src/control/baselines.cpp
  std::string text;
};

/// The layer a path under src/ belongs to: its first folder.
std::string layer_of_path(const std::string& path) {
  const std::string rest = path.substr(std::string("src/").size());
  return rest.substr(0, rest.find('/'));
}

/// "a, b, c".
std::string comma_list(const std::set<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

/// Every violation of the rule in `files`, one line each ("file:line: what"). CMakeLists.txt
/// files are read for their crawlbench:: targets, everything else for its #include lines.
std::vector<std::string> find_violations(const std::vector<SourceFile>& files) {
  static const std::regex project_include(R"(^\s*#\s*include\s+"([A-Za-z_0-9]+)/)");
  static const std::regex system_include(R"(^\s*#\s*include\s+<([^>]+)>)");
  static const std::regex target(R"(crawlbench::([A-Za-z_0-9]+))");
  std::vector<std::string> out;
  for (const SourceFile& file : files) {
    const std::string layer = layer_of_path(file.path);
    const auto row = allowed_layers().find(layer);
    if (row == allowed_layers().end()) {
      out.push_back(file.path + ": folder src/" + layer +
                    " is not a layer of src/README.md (add it to the table there and here)");
      continue;
    }
    const bool is_cmake = fs::path(file.path).filename() == "CMakeLists.txt";
    std::istringstream lines(file.text);
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
      const std::string where = file.path + ":" + std::to_string(number) + ": ";
      std::smatch m;
      if (is_cmake) {
        if (line.find('#') != std::string::npos) line = line.substr(0, line.find('#'));
        for (auto it = std::sregex_iterator(line.begin(), line.end(), target);
             it != std::sregex_iterator(); ++it) {
          const std::string name = (*it)[1];
          if (name == "bullet") {
            if (layer != "sim") out.push_back(where + layer + " links Bullet (only sim may)");
            continue;
          }
          const std::string used = layer_of_target(name);
          if (allowed_layers().count(used) && !row->second.count(used)) {
            out.push_back(where + layer + " links crawlbench::" + name + " (layer " + used +
                          ", not below " + layer + ")");
          }
        }
        continue;
      }
      if (std::regex_search(line, m, project_include)) {
        std::string used = m[1];
        if (used == "crawlbench") used = "api";
        if (!allowed_layers().count(used)) continue;  // e.g. a generated header
        if (!row->second.count(used)) {
          out.push_back(where + layer + " includes " + used + " (\"" + line.substr(line.find('"')) +
                        "), which is not below it");
        }
      } else if (std::regex_search(line, m, system_include)) {
        const std::string header = m[1];
        for (const LibraryRule& rule : library_rules()) {
          if (std::regex_search(header, rule.header) && !rule.layers.count(layer)) {
            out.push_back(where + layer + " includes <" + header + "> (" + rule.library +
                          " belongs to " + comma_list(rule.layers) + ")");
          }
        }
      }
    }
  }
  return out;
}

std::vector<SourceFile> source_tree() {
  const fs::path root = CRAWLBENCH_SOURCE_DIR;
  std::vector<SourceFile> files;
  for (const auto& entry : fs::recursive_directory_iterator(root / "src")) {
    if (!entry.is_regular_file()) continue;
    const std::string ext = entry.path().extension().string();
    const bool cmake = entry.path().filename() == "CMakeLists.txt";
    if (!cmake && ext != ".hpp" && ext != ".cpp" && ext != ".h") continue;
    // The top-level src/CMakeLists.txt only lists the layers.
    if (entry.path().parent_path() == root / "src") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    files.push_back({fs::relative(entry.path(), root).string(), text.str()});
  }
  std::sort(files.begin(), files.end(),
            [](const SourceFile& a, const SourceFile& b) { return a.path < b.path; });
  return files;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

TEST(Layers, NoFileUnderSrcIncludesALayerAboveItsOwnOrALibraryOfAnotherLayer) {
  const std::vector<SourceFile> files = source_tree();
  ASSERT_GT(files.size(), 150u) << "the source tree was not found under " CRAWLBENCH_SOURCE_DIR;
  const std::vector<std::string> violations = find_violations(files);
  EXPECT_TRUE(violations.empty()) << joined(violations);
}

TEST(Layers, EveryFolderUnderSrcIsInTheTableAndInTheArchitecturePage) {
  const fs::path root = CRAWLBENCH_SOURCE_DIR;
  std::ifstream in(root / "src/README.md");
  std::stringstream page;
  page << in.rdbuf();
  for (const auto& entry : fs::directory_iterator(root / "src")) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(allowed_layers().count(name)) << "src/" << name << " is not in the layer table";
    EXPECT_NE(page.str().find("`" + name + "/`"), std::string::npos)
        << "src/README.md does not describe src/" << name << "/";
  }
  for (const auto& [layer, allowed] : allowed_layers()) {
    EXPECT_TRUE(fs::is_directory(root / "src" / layer)) << layer << " has no folder";
    for (const std::string& below : allowed) {
      // A layer's row holds only layers whose own rows it contains: the table is an order.
      for (const std::string& further : allowed_layers().at(below)) {
        EXPECT_TRUE(allowed.count(further)) << layer << " may use " << below << " but not "
                                            << further << ", which " << below << " uses";
      }
    }
  }
}

TEST(Layers, PlantedViolationsAreEachCaught) {
  const std::vector<SourceFile> planted = {
      {"src/control/planted.cpp",
       "#include \"control/controller.hpp\"\n#include \"sim/world.hpp\"\n"
       "#include <btBulletDynamicsCommon.h>\n#include <dlfcn.h>\n"},
      {"src/perception/planted.hpp", "#include <embree3/rtcore.h>\n#include <spawn.h>\n"},
      {"src/batch/planted.cpp",
       "#include <sqlite3.h>\n#include \"analysis/gate.hpp\"\n#include <mpi.h>\n"},
      {"src/analysis/planted.cpp", "#include \"study/run.hpp\"\n#include <sqlite3.h>\n"},
      {"src/runner/planted.cpp", "#include \"crawlbench/controller.hpp\"\n"},
      {"src/hosting/planted.cpp", "#include \"runner/simulation_runner.hpp\"\n"},
      {"src/batch/CMakeLists.txt",
       "crawlbench_library(batch SOURCES x.cpp\n  DEPS crawlbench::core crawlbench::sim "
       "crawlbench::bullet)  # crawlbench::app_commands\n"},
      {"src/newlayer/thing.cpp", "#include \"core/error.hpp\"\n"},
  };
  const std::vector<std::string> v = find_violations(planted);
  const std::string all = joined(v);
  const std::vector<std::string> expected = {
      "src/control/planted.cpp:2: control includes sim",
      "src/control/planted.cpp:3: control includes <btBulletDynamicsCommon.h> (Bullet",
      "src/control/planted.cpp:4: control includes <dlfcn.h> (dlopen",
      "src/perception/planted.hpp:1: perception includes <embree3/rtcore.h> (Embree",
      "src/perception/planted.hpp:2: perception includes <spawn.h> (process spawning",
      "src/batch/planted.cpp:1: batch includes <sqlite3.h> (SQLite",
      "src/batch/planted.cpp:2: batch includes analysis",
      "src/batch/planted.cpp:3: batch includes <mpi.h> (MPI",
      "src/analysis/planted.cpp:1: analysis includes study",
      "src/hosting/planted.cpp:1: hosting includes runner",
      "src/batch/CMakeLists.txt:2: batch links crawlbench::sim",
      "src/batch/CMakeLists.txt:2: batch links Bullet",
      "src/newlayer/thing.cpp: folder src/newlayer is not a layer",
  };
  for (const std::string& e : expected) {
    EXPECT_NE(all.find(e), std::string::npos) << "not caught: " << e << "\nfound:\n" << all;
  }
  // What is allowed stays allowed: control on itself, analysis on SQLite, runner on the API,
  // and a target named in a CMake comment.
  EXPECT_EQ(v.size(), expected.size()) << all;
}

}  // namespace
}  // namespace crawlbench::architecture
