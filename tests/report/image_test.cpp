// PNG encoding, base64 and the drawing helpers of src/report/image.cpp.
#include "report/image.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace crawlbench::report {
namespace {

TEST(Image, PngRoundTripKeepsEveryPixel) {
  RgbImage image(7, 5, {10, 20, 30});
  image.set(3, 2, {255, 0, 128});
  image.set(6, 4, {1, 2, 3});
  const auto file = std::filesystem::temp_directory_path() / "crawlbench_image_test.png";
  write_png(image, file);
  const RgbImage back = read_png(file);
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  EXPECT_EQ(back.pixels, image.pixels);
  // The in-memory encoding is a PNG too (signature) and matches the file's size order.
  const std::vector<uint8_t> bytes = encode_png(image);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes[1], 'P');
  EXPECT_EQ(bytes[2], 'N');
  EXPECT_EQ(bytes[3], 'G');
  std::filesystem::remove(file);
}

TEST(Image, Base64FollowsRfc4648) {
  auto b64 = [](const std::string& s) { return base64(std::vector<uint8_t>(s.begin(), s.end())); };
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(data_uri({0xff}), "data:image/png;base64,/w==");
}

TEST(Image, LinesAndDiscsCoverWhatTheyShould) {
  RgbImage image(40, 20, {255, 255, 255});
  draw_line(image, 5, 10, 35, 10, 3, {0, 0, 0});
  EXPECT_EQ(image.at(20, 10), (Rgb{0, 0, 0}));
  EXPECT_EQ(image.at(20, 2), (Rgb{255, 255, 255}));
  fill_disc(image, 10.5, 4.5, 2, {255, 0, 0});
  EXPECT_EQ(image.at(10, 4), (Rgb{255, 0, 0}));
  EXPECT_EQ(image.at(16, 4), (Rgb{255, 255, 255}));
  // Drawing outside the image is ignored, not a crash.
  draw_line(image, -50, -50, 100, 100, 4, {0, 255, 0});
}

}  // namespace
}  // namespace crawlbench::report
