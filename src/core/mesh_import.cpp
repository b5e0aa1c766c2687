#include "core/mesh_import.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

#include "core/error.hpp"

namespace crawlbench::core {
namespace {

namespace fs = std::filesystem;

std::string too_many_triangles_hint() {
  return "at most " + std::to_string(kMaxMeshTriangles) +
         " are read (decimate the mesh, e.g. with MeshLab's quadric edge collapse)";
}

// Walks the header and body of a PLY file and reports a problem ("" if it is whole). Assimp 5.2
// loops forever or crashes on some truncated binary PLY files, so they are checked first.
std::string check_ply(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0) return "is not a PLY file";
  struct Property {
    int size = 0;        // bytes of a scalar, or of a list's items
    int count_size = 0;  // > 0 for a list: bytes of its length
  };
  struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> properties;
  };
  const auto type_size = [](const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" ||
        t == "float32") {
      return 4;
    }
    if (t == "double" || t == "float64") return 8;
    return 0;
  };
  std::vector<Element> elements;
  std::string format;
  bool ended = false;
  for (int lines = 0; lines < 10000 && std::getline(in, line); ++lines) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      words >> format;
    } else if (word == "element") {
      Element e;
      std::string name;
      if (!(words >> name >> e.count)) return "has a bad PLY element line";
      e.name = name;
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) return "has a PLY property before any element";
      std::string type;
      words >> type;
      Property p;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type;
        p.count_size = type_size(count_type);
        p.size = type_size(item_type);
        if (p.count_size == 0) return "has an unknown PLY list type";
      } else {
        p.size = type_size(type);
      }
      if (p.size == 0) return "has an unknown PLY property type";
      elements.back().properties.push_back(p);
    } else if (word == "end_header") {
      // Nothing else on the line: assimp 5.2 loops forever on "end_header" followed by a
      // vertical tab at the end of the file (a 32-byte input of the mesh fuzz target).
      if (line.find_last_not_of(" \t") + 1 != std::string("end_header").size() ||
          line.find("end_header") != 0) {
        return "has characters after its PLY end_header";
      }
      ended = true;
      break;
    }
  }
  if (!ended) return "has no PLY end_header";
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
    return "has an unknown PLY format '" + format + "'";
  }
  const auto begin = in.tellg();
  in.seekg(0, std::ios::end);
  const uint64_t body = static_cast<uint64_t>(in.tellg() - begin);
  in.seekg(begin);
  // Every element takes at least one byte of the body (a line, or a binary value), so a
  // count above the body's size is a lie; assimp would loop that many times (a header of
  // 10^15 vertices hangs it) and so would the walk below for elements without properties.
  for (const Element& e : elements) {
    if (e.count > body)
      return "is truncated (its PLY header declares more elements than the body holds)";
  }
  for (const Element& e : elements) {
    if (e.name == "face" && e.count > kMaxMeshTriangles) {
      return "declares " + std::to_string(e.count) + " faces; " + too_many_triangles_hint();
    }
  }
  if (format == "ascii") return "";
  const bool little = format == "binary_little_endian";
  std::vector<unsigned char> data(body);
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(body));
  uint64_t at = 0;
  for (const Element& e : elements) {
    for (uint64_t k = 0; k < e.count; ++k) {
      for (const Property& p : e.properties) {
        if (p.count_size == 0) {
          at += p.size;
        } else {
          if (at + p.count_size > body) return "is truncated (a binary PLY body too short)";
          uint64_t n = 0;
          for (int b = 0; b < p.count_size; ++b) {
            const unsigned char byte = data[at + (little ? p.count_size - 1 - b : b)];
            n = n << 8 | byte;
          }
          at += p.count_size;
          // n items must fit in what is left; checked before n * size can overflow.
          if (n > (body - at) / static_cast<uint64_t>(p.size)) {
            return "is truncated (a binary PLY body too short)";
          }
          at += n * p.size;
        }
        if (at > body) return "is truncated (a binary PLY body too short)";
      }
    }
  }
  return "";
}

// Looks at the lists of numbers of a Collada file (<p>, <vcount>, <float_array>, ...) and
// reports one holding a character that cannot be part of its numbers ("" if there is none).
// Assimp 5.2 loops on such a character in an index list, appending to the list until memory
// runs out: a 2.8 KB file with one byte 0xA3 among its indices asked for 2.4 GB.
std::string check_collada(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  // Index lists hold unsigned integers only: assimp loops on "13.12" there as on "13\xa3".
  const auto is_index_char = [](unsigned char c) { return std::isdigit(c) || std::isspace(c); };
  const auto is_integer_char = [&](unsigned char c) {
    return is_index_char(c) || c == '-' || c == '+';
  };
  const auto is_real_char = [&](unsigned char c) {
    return is_integer_char(c) || c == '.' || c == 'e' || c == 'E';
  };
  const std::vector<std::pair<std::string, std::function<bool(unsigned char)>>> lists = {
      {"p", is_index_char},      {"v", is_index_char},           {"h", is_index_char},
      {"vcount", is_index_char}, {"int_array", is_integer_char}, {"float_array", is_real_char}};
  for (const auto& [tag, allowed] : lists) {
    const std::string open = "<" + tag;
    for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
      const size_t after = at + open.size();
      if (after >= text.size() ||
          (text[after] != '>' && !std::isspace(static_cast<unsigned char>(text[after])))) {
        continue;  // another tag that starts alike (<param>, <vertices>)
      }
      const size_t close = text.find('>', after);
      if (close == std::string::npos || text[close - 1] == '/') continue;  // cut off, or empty
      for (size_t i = close + 1; i < text.size() && text[i] != '<'; ++i) {
        if (!allowed(static_cast<unsigned char>(text[i]))) {
          return "has a character that does not belong in a Collada <" + tag + "> list";
        }
      }
    }
  }
  return "";
}

/// A binary STL states its triangle count in bytes 80..83; an ASCII one starts "solid".
std::string check_stl(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char header[84] = {};
  in.read(header, sizeof header);
  if (in.gcount() < 84 || std::string(header, 5) == "solid") return "";
  const auto* b = reinterpret_cast<const unsigned char*>(header + 80);
  const uint64_t count = b[0] | b[1] << 8 | b[2] << 16 | uint64_t{b[3]} << 24;
  if (count > kMaxMeshTriangles) {
    return "declares " + std::to_string(count) + " triangles; " + too_many_triangles_hint();
  }
  return "";
}

}  // namespace

MeshImport::MeshImport(const fs::path& file, const Options& options)
    : importer_(std::make_unique<Assimp::Importer>()) {
  const auto refuse = [&](const std::string& why) {
    return FileError("cannot read mesh '" + file.string() + "': " + why);
  };
  std::error_code ec;
  if (!fs::exists(file, ec)) throw refuse("it does not exist");
  if (!fs::is_regular_file(file, ec)) throw refuse("it is not a regular file");
  const uint64_t bytes = fs::file_size(file, ec);
  if (ec) throw refuse(ec.message());
  if (bytes == 0) throw refuse("it is empty");
  if (bytes > kMaxMeshFileBytes) {
    throw refuse(std::to_string(bytes) + " bytes; files of at most " +
                 std::to_string(kMaxMeshFileBytes) + " bytes are read");
  }
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  std::string problem;
  if (extension == ".ply") problem = check_ply(file.string());
  if (extension == ".dae") problem = check_collada(file.string());
  if (extension == ".stl") problem = check_stl(file);
  if (!problem.empty()) throw refuse("it " + problem);

  importer_->SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION,
                             options.ignore_collada_up_axis);
  importer_->SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  scene_ = importer_->ReadFile(file.string(), aiProcess_ValidateDataStructure);
  if (scene_ == nullptr || scene_->mRootNode == nullptr) {
    throw refuse(importer_->GetErrorString());
  }
  uint64_t faces = 0;
  for (unsigned m = 0; m < scene_->mNumMeshes; ++m) {
    const aiMesh* mesh = scene_->mMeshes[m];
    faces += mesh->mNumFaces;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices == 0) throw refuse("it has a face without vertices");
    }
  }
  if (faces > kMaxMeshTriangles) {
    throw refuse("it holds " + std::to_string(faces) + " faces; " + too_many_triangles_hint());
  }
  scene_ = importer_->ApplyPostProcessing(options.post_processing);
  if (scene_ == nullptr) throw refuse(importer_->GetErrorString());
  if (triangle_count() > kMaxMeshTriangles) {
    throw refuse("it holds " + std::to_string(triangle_count()) + " triangles; " +
                 too_many_triangles_hint());
  }
}

MeshImport::~MeshImport() = default;

uint64_t MeshImport::triangle_count() const {
  uint64_t n = 0;
  for (unsigned m = 0; m < scene_->mNumMeshes; ++m) {
    const aiMesh* mesh = scene_->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) n += mesh->mFaces[f].mNumIndices == 3;
  }
  return n;
}

}  // namespace crawlbench::core
