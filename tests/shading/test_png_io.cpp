// The native PNG codec (shading/png_io.h): exact round trips, bytes independent of the thread
// count, and clear errors for damaged files.
#include <cstdint>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "geometry/error.h"
#include "shading/image.h"
#include "shading/png_io.h"
#include "test_support.h"

namespace lw {
namespace {
namespace fs = std::filesystem;

// Smooth gradients with a few hard edges and noise: every PNG filter gets used somewhere.
RawImage test_pattern(int width, int height, int channels, int bits) {
  RawImage image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.bits = bits;
  const std::size_t n = std::size_t(width) * std::size_t(height) * std::size_t(channels);
  const int max = bits == 16 ? 65535 : 255;
  std::uint32_t noise = 12345;
  auto value = [&](std::size_t i) {
    const auto x = int(i / std::size_t(channels) % std::size_t(width));
    const auto y = int(i / std::size_t(channels) / std::size_t(width));
    const auto c = int(i % std::size_t(channels));
    noise = noise * 1664525u + 1013904223u;
    const int base = (x * 7 + y * 3 + c * 50) % (max + 1);
    return (x / 40 + y / 30) % 3 == 0 ? int(noise >> 16) % (max + 1) : base;
  };
  if (bits == 16) {
    image.bytes16.resize(n);
    for (std::size_t i = 0; i < n; ++i) image.bytes16[i] = std::uint16_t(value(i));
  } else {
    image.bytes8.resize(n);
    for (std::size_t i = 0; i < n; ++i) image.bytes8[i] = std::uint8_t(value(i));
  }
  return image;
}

TEST(PngIo, EightBitRgbaRoundTripsExactlyAcrossManyBands) {
  const fs::path dir = testing::scratch_dir();
  const RawImage image = test_pattern(301, 517, 4, 8);  // 517 rows: 9 bands, the last partial
  PngWriteOptions options;
  options.dpi = 300;
  write_png(image, dir / "a.png", options);
  const RawImage back = read_png(dir / "a.png", 1 << 24);
  EXPECT_EQ(back.width, 301);
  EXPECT_EQ(back.height, 517);
  EXPECT_EQ(back.channels, 4);
  EXPECT_EQ(back.bits, 8);
  EXPECT_NEAR(back.dpi, 300.0, 0.01);
  EXPECT_TRUE(back.bytes8 == image.bytes8);
}

TEST(PngIo, SixteenBitRgbRoundTripsExactly) {
  const fs::path dir = testing::scratch_dir();
  const RawImage image = test_pattern(130, 70, 3, 16);
  write_png(image, dir / "b.png");
  const RawImage back = read_png(dir / "b.png", 1 << 24);
  EXPECT_EQ(back.channels, 3);
  EXPECT_EQ(back.bits, 16);
  EXPECT_EQ(back.dpi, 0.0);
  EXPECT_TRUE(back.bytes16 == image.bytes16);
}

TEST(PngIo, BytesDoNotDependOnTheThreadCount) {
  const fs::path dir = testing::scratch_dir();
  const RawImage image = test_pattern(640, 480, 4, 8);
  tbb::task_arena one(1), two(2);
  one.execute([&] { write_png(image, dir / "one.png"); });
  two.execute([&] { write_png(image, dir / "two.png"); });
  const std::string a = testing::read_file(dir / "one.png"), b = testing::read_file(dir / "two.png");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b);
}

TEST(PngIo, FlatAreasCompressAcrossBandBoundaries) {
  // A white 2048x2048 page with one dark row: each band is primed with the previous band's
  // data, so the file stays tiny (without filters and priming it would be ~100 times larger).
  const fs::path dir = testing::scratch_dir();
  RawImage page;
  page.width = page.height = 2048;
  page.channels = 3;
  page.bytes8.assign(std::size_t(2048) * 2048 * 3, 255);
  for (std::size_t x = 0; x < 2048 * 3; ++x) page.bytes8[std::size_t(1000) * 2048 * 3 + x] = 20;
  write_png(page, dir / "page.png");
  EXPECT_LT(fs::file_size(dir / "page.png"), 40'000u);
  EXPECT_TRUE(read_png(dir / "page.png", 1 << 24).bytes8 == page.bytes8);
}

TEST(PngIo, DamagedAndForeignFilesAreRefusedWithTheirName) {
  const fs::path dir = testing::scratch_dir();
  write_png(test_pattern(200, 200, 3, 8), dir / "whole.png");
  const std::string whole = testing::read_file(dir / "whole.png");
  testing::write_file(dir / "cut.png", whole.substr(0, whole.size() / 2));
  std::string flipped = whole;
  flipped[flipped.size() / 2] = char(flipped[flipped.size() / 2] ^ 0x5a);
  testing::write_file(dir / "flipped.png", flipped);
  testing::write_file(dir / "text.png", "not a picture\n");
  for (const char* name : {"cut.png", "flipped.png", "text.png", "missing.png"}) {
    try {
      read_png(dir / name, 1 << 24);
      ADD_FAILURE() << name << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_png(dir / "whole.png", 100), InputError);  // over the pixel limit
}

TEST(PngIo, ReadImageDecodesSrgbAndPremultiplies) {
  const fs::path dir = testing::scratch_dir();
  RawImage two;
  two.width = 2;
  two.height = 1;
  two.channels = 4;
  two.bytes8 = {188, 188, 188, 255, 188, 0, 0, 128};  // sRGB 188 = linear 0.5
  write_png(two, dir / "two.png");
  const Image image = read_image(dir / "two.png");
  EXPECT_NEAR(image.at(0, 0).r, 0.5f, 0.003f);
  EXPECT_NEAR(image.at(0, 0).a, 1.0f, 1e-6f);
  EXPECT_NEAR(image.at(1, 0).a, 128.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(image.at(1, 0).r, 0.5f * 128.0f / 255.0f, 0.003f);  // premultiplied once
  EXPECT_EQ(image.at(1, 0).g, 0.0f);
}

}  // namespace
}  // namespace lw
