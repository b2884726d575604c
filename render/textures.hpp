#pragma once
// Procedural, seeded grey textures that tile seamlessly (so GL_REPEAT shows no seams) and carry
// the corners visual odometry needs. Each generator draws only from the stream it is given.
#include <filesystem>

#include "render/image.hpp"
#include "sim/problems.hpp"
#include "sim/random.hpp"

namespace mite::render {

// Multi-octave value noise: random grey values on a lattice, smoothly interpolated.
struct ValueNoiseParams {
  int width = 128;
  int height = 128;
  int cell_px = 16;          // lattice spacing of the coarsest octave; width, height multiples
  int octaves = 3;           // each octave halves the spacing (while it stays >= 1 pixel)
  double persistence = 0.5;  // amplitude ratio between successive octaves
  int low = 40;              // grey level of the darkest possible value
  int high = 215;            // grey level of the brightest possible value

  sim::Problems validate() const;
};
Image value_noise(const ValueNoiseParams& params, sim::RandomStream& stream);

// Square tiles, each one grey level drawn uniformly from [low, high]: a checkerboard whose
// every corner has a different contrast.
struct RandomTilesParams {
  int width = 128;
  int height = 128;
  int tile_px = 16;  // width and height must be multiples, so the texture tiles
  int low = 30;
  int high = 225;

  sim::Problems validate() const;
};
Image random_tiles(const RandomTilesParams& params, sim::RandomStream& stream);

// Deterministic patterns (no randomness).
struct CheckerParams {
  int width = 128;
  int height = 128;
  int square_px = 16;
  int dark = 40;
  int light = 215;

  sim::Problems validate() const;
};
Image checker(const CheckerParams& params);

struct StripesParams {
  int width = 128;
  int height = 128;
  int period_px = 16;       // one dark and one light band
  bool vertical = true;     // bands run along image columns
  double duty = 0.5;        // fraction of the period that is light
  int dark = 40;
  int light = 215;

  sim::Problems validate() const;
};
Image stripes(const StripesParams& params);

// Per pixel (1 - weight_of_b) * a + weight_of_b * b, rounded; a and b must have the same size.
Image blend(const Image& a, const Image& b, double weight_of_b);

// One texture as a scenario names it: a generator and its parameters, or an image file.
enum class TextureKind : std::uint8_t { value_noise, random_tiles, checker, stripes, file };

struct TextureSpec {
  TextureKind kind = TextureKind::value_noise;
  ValueNoiseParams value_noise;
  RandomTilesParams random_tiles;
  CheckerParams checker;
  StripesParams stripes;
  std::filesystem::path file;  // read as grey; errors name the file

  // Only the parameters of `kind` are checked, prefixed with its name ("checker/square_px").
  sim::Problems validate() const;
};

// Makes the texture; generators that need randomness draw from `stream`. Throws
// std::invalid_argument for invalid parameters, std::runtime_error naming an unreadable file.
Image make_texture(const TextureSpec& spec, sim::RandomStream& stream);

}  // namespace mite::render
