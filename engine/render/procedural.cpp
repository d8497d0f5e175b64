#include "engine/render/procedural.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace sensable::render {
namespace {

// A reproducible hash in [0, 1) of a lattice point.
float hash01(int x, int y, unsigned seed) {
  std::uint32_t h = std::uint32_t(x) * 374761393u + std::uint32_t(y) * 668265263u + seed * 2246822519u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return float((h ^ (h >> 16)) & 0xFFFFFFu) / float(0x1000000);
}

// Tiling value noise: bilinear between lattice values, the lattice wrapping at `cells`.
float valueNoise(float u, float v, int cells, unsigned seed) {
  const float x = u * float(cells), y = v * float(cells);
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const float fx = x - float(x0), fy = y - float(y0);
  auto at = [&](int i, int j) { return hash01(((i % cells) + cells) % cells, ((j % cells) + cells) % cells, seed); };
  const float sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const float top = at(x0, y0) * (1 - sx) + at(x0 + 1, y0) * sx, bottom = at(x0, y0 + 1) * (1 - sx) + at(x0 + 1, y0 + 1) * sx;
  return top * (1 - sy) + bottom * sy;
}

}  // namespace

Texture proceduralTexture(const TextureSpec& spec, const std::string& source) {
  if (spec.size < 1 || spec.size > 4096) throw InputError(source, "size", "must be in [1, 4096]");
  if (spec.cells < 1 || spec.cells > spec.size) throw InputError(source, "cells", "must be in [1, size]");
  for (const Eigen::Vector3f& c : {spec.colour, spec.colour2})
    if (!(c.minCoeff() >= 0 && c.maxCoeff() <= 1)) throw InputError(source, "colour", "components must be in [0, 1]");
  Texture t;
  t.name = spec.type;
  t.width = t.height = spec.size;
  t.rgba.resize(std::size_t(spec.size) * std::size_t(spec.size) * 4);
  for (int y = 0; y < spec.size; ++y)
    for (int x = 0; x < spec.size; ++x) {
      const float u = (float(x) + 0.5f) / float(spec.size), v = (float(y) + 0.5f) / float(spec.size);
      Eigen::Vector3f c;
      if (spec.type == "solid") {
        c = spec.colour;
      } else if (spec.type == "checker") {
        const int cx = int(u * float(spec.cells)), cy = int(v * float(spec.cells));
        c = (cx + cy) % 2 == 0 ? spec.colour : spec.colour2;
      } else if (spec.type == "brick") {
        // Rows of bricks twice as long as high, every other row offset by half a brick.
        const float row_f = v * float(spec.cells);
        const int row = int(row_f);
        const float col_f = u * float(spec.cells) / 2 + (row % 2 ? 0.5f : 0.0f);
        const int col = int(std::floor(col_f));
        const float in_row = row_f - float(row), in_col = col_f - float(col);
        const bool mortar = in_row < 0.08f || in_col < 0.04f;
        const float shade = 0.85f + 0.3f * hash01(col % std::max(1, spec.cells / 2), row, spec.seed);
        c = mortar ? spec.colour2 : Eigen::Vector3f((spec.colour * shade).cwiseMin(1.0f));
      } else if (spec.type == "noise") {
        const float n = 0.6f * valueNoise(u, v, spec.cells, spec.seed) + 0.3f * valueNoise(u, v, 2 * spec.cells, spec.seed + 1) +
                        0.1f * valueNoise(u, v, 4 * spec.cells, spec.seed + 2);
        c = spec.colour2 + n * (spec.colour - spec.colour2);
      } else {
        throw InputError(source, "type", "unknown texture '" + spec.type + "' (checker, brick, noise or solid)");
      }
      std::uint8_t* p = &t.rgba[(std::size_t(y) * std::size_t(spec.size) + std::size_t(x)) * 4];
      for (int k = 0; k < 3; ++k) p[k] = std::uint8_t(std::lround(255 * std::clamp(c[k], 0.0f, 1.0f)));
      p[3] = 255;
    }
  return t;
}

}  // namespace sensable::render
