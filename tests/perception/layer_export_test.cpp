#include "perception/layer_export.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"

namespace crawlbench::perception {
namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::path(::testing::TempDir()) / name;
}

GridMap small_map() {
  GridMap map(GridGeometry(0.04, 0.04, 0.04));  // 3 x 3
  map.layer(Layer::kMedian).setConstant(0.1);
  map.layer(Layer::kMedian)(2, 0) = 0.25;
  map.layer(Layer::kTraversalMask).setZero();
  map.layer(Layer::kTraversalMask)(1, 1) = 1;
  return map;
}

TEST(LayerExport, CsvHasOneRowPerCellAndEmptyFieldsForNoData) {
  const auto file = temp_file("layers.csv");
  const Layer layers[] = {Layer::kMedian, Layer::kTraversalMask, Layer::kElevation};
  write_layers_csv(small_map(), layers, file);
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x_m,y_m,h_med,h_m_trav,h_elev");
  int rows = 0;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 9);
  EXPECT_EQ(last, "0.0400,0.0400,0.1,0,");
}

TEST(LayerExport, PngHasTheExpectedSize) {
  const auto file = temp_file("h_med.png");
  write_layer_png(small_map(), Layer::kMedian, file, 4);
  std::ifstream in(file, std::ios::binary);
  unsigned char header[24];
  in.read(reinterpret_cast<char*>(header), 24);
  ASSERT_TRUE(in);
  EXPECT_EQ(header[1], 'P');
  EXPECT_EQ(header[2], 'N');
  EXPECT_EQ(header[3], 'G');
  // IHDR width and height (big endian) at bytes 16..23: 3 cells x 4 pixels each way.
  EXPECT_EQ(header[19], 12);
  EXPECT_EQ(header[23], 12);
}

TEST(LayerExport, MapDebugWritesEveryLayer) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "map_debug";
  std::filesystem::create_directories(dir);
  write_map_debug(small_map(), dir, "tick7", 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "tick7.csv"));
  for (Layer layer : kAllLayers) {
    EXPECT_TRUE(std::filesystem::exists(dir / ("tick7_" + std::string(layer_name(layer)) + ".png")))
        << layer_name(layer);
  }
}

TEST(LayerExport, UnwritablePathThrows) {
  EXPECT_THROW(write_layer_png(small_map(), Layer::kMedian, "/nonexistent/dir/x.png"),
               core::FileError);
  const Layer layers[] = {Layer::kMedian};
  EXPECT_THROW(write_layers_csv(small_map(), layers, "/nonexistent/dir/x.csv"), core::FileError);
}

}  // namespace
}  // namespace crawlbench::perception
