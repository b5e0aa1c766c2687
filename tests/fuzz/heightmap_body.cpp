// Fuzz target `heightmap`: heightmap terrains from PNG and CSV files.
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "fuzz/fuzz_targets.hpp"
#include "terrain/terrain_spec.hpp"

namespace crawlbench::fuzz {

// Input: a PNG file (when it starts with the PNG signature) or CSV text, written to the
// scratch folder and loaded as a `type: heightmap` terrain.
void heightmap_body(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const bool png = bytes.rfind("\x89PNG", 0) == 0;
  terrain::HeightmapSpec spec;
  spec.file = write_scratch_file(png ? "heightmap.png" : "heightmap.csv", bytes).string();
  core::Rng rng(1);
  try {
    (void)terrain::generate_heightmap(spec, rng);
  } catch (const core::InputError& e) {  // FileError: not a PNG, not numbers, too small, ...
    note_refusal(e);
  }
}

}  // namespace crawlbench::fuzz
