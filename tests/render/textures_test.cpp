// Procedural textures: seeded, tileable, in range, and refused with named fields when invalid.
#include <gtest/gtest.h>

#include "render/texture_upload.hpp"
#include "render/textures.hpp"

namespace mite::render {
namespace {

TEST(Textures, SameSeedSameTextureDifferentSeedDifferent) {
  sim::RandomStream a(5, "tex"), b(5, "tex"), c(6, "tex");
  const ValueNoiseParams params;
  EXPECT_EQ(value_noise(params, a).pixels, value_noise(params, b).pixels);
  EXPECT_NE(value_noise(params, a).pixels, value_noise(params, c).pixels);
}

TEST(Textures, ValueNoiseStaysInRangeAndTiles) {
  sim::RandomStream stream(1, "tex");
  const Image image = value_noise({64, 32, 16, 3, 0.5, 40, 200}, stream);
  int lo = 255, hi = 0;
  for (std::uint8_t p : image.pixels) {
    lo = std::min<int>(lo, p);
    hi = std::max<int>(hi, p);
  }
  EXPECT_GE(lo, 40);
  EXPECT_LE(hi, 200);
  EXPECT_GT(hi - lo, 60);
  // Across the wrap the step is as small as between neighbours inside the texture.
  int max_wrap_step = 0, max_inner_step = 0;
  for (int y = 0; y < 32; ++y) {
    max_wrap_step = std::max(max_wrap_step, std::abs(image.at(63, y) - image.at(0, y)));
    for (int x = 0; x + 1 < 64; ++x)
      max_inner_step = std::max(max_inner_step, std::abs(image.at(x, y) - image.at(x + 1, y)));
  }
  EXPECT_LE(max_wrap_step, max_inner_step);
}

TEST(Textures, TilesCheckerStripesAndBlend) {
  sim::RandomStream stream(2, "tex");
  const Image tiles = random_tiles({32, 32, 8, 10, 20}, stream);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      EXPECT_EQ(tiles.at(x, y), tiles.at(x / 8 * 8, y / 8 * 8));
      EXPECT_GE(tiles.at(x, y), 10);
      EXPECT_LE(tiles.at(x, y), 20);
    }
  const Image board = checker({16, 16, 4, 0, 255});
  EXPECT_EQ(board.at(0, 0), 255);
  EXPECT_EQ(board.at(4, 0), 0);
  EXPECT_EQ(board.at(4, 4), 255);
  const Image bands = stripes({16, 4, 8, true, 0.25, 1, 9});
  EXPECT_EQ(bands.at(1, 2), 9);
  EXPECT_EQ(bands.at(2, 2), 1);
  EXPECT_EQ(bands.at(8, 0), 9);
  const Image mixed = blend(make_image(2, 2, 1, 100), make_image(2, 2, 1, 201), 0.5);
  EXPECT_EQ(mixed.at(1, 1), 151);  // 150.5 rounds up
}

TEST(Textures, InvalidParametersNameTheField) {
  ValueNoiseParams params;
  params.cell_px = 24;  // does not divide 128
  params.high = 300;
  const sim::Problems problems = params.validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "cell_px: expected a divisor of width and height, got 24");
  EXPECT_EQ(problems[1], "high: expected an integer in [0, 255], got 300");
  sim::RandomStream stream(1, "tex");
  EXPECT_THROW(value_noise(params, stream), std::invalid_argument);
  EXPECT_THROW(blend(make_image(2, 2, 1), make_image(3, 2, 1), 0.5), std::invalid_argument);
}

TEST(TextureSpec, MakesEachKindAndNamesProblems) {
  TextureSpec spec;
  spec.kind = TextureKind::checker;
  spec.checker = {8, 8, 2, 0, 255};
  sim::RandomStream stream(1, "tex");
  EXPECT_EQ(make_texture(spec, stream).pixels, checker({8, 8, 2, 0, 255}).pixels);
  spec.kind = TextureKind::random_tiles;
  spec.random_tiles = {16, 16, 4, 0, 255};
  sim::RandomStream a(2, "tex"), b(2, "tex");
  EXPECT_EQ(make_texture(spec, a).pixels, random_tiles({16, 16, 4, 0, 255}, b).pixels);

  spec.kind = TextureKind::stripes;
  spec.stripes.period_px = 1;
  spec.checker.square_px = 0;  // not checked: another kind's parameters
  EXPECT_EQ(spec.validate(), sim::Problems{"stripes/period_px: expected an integer in [2, 8192], got 1"});

  spec.kind = TextureKind::file;
  spec.file = "/nonexistent/ground.png";
  try {
    make_texture(spec, stream);
    FAIL() << "expected a runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ground.png"), std::string::npos) << e.what();
  }
}

TEST(Mipmaps, HalfSizeAveragesBlocks) {
  Image image = make_image(3, 2, 1);
  image.pixels = {0, 10, 200, 1, 11, 255};
  const Image half = half_size(image);
  ASSERT_EQ(half.width, 1);
  ASSERT_EQ(half.height, 1);
  EXPECT_EQ(half.at(0, 0), (0 + 10 + 1 + 11 + 2) / 4);
}

}  // namespace
}  // namespace mite::render
