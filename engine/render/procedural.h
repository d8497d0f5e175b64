#pragma once
// Procedural textures for scenes: checker, brick, value noise and solid colour, as
// RGBA8 images that tile (the sampler repeats them).
#include <Eigen/Core>

#include <cstdint>
#include <string>

#include "engine/render/model.h"

namespace sensable::render {

struct TextureSpec {
  std::string type = "solid";  // checker | brick | noise | solid
  int size = 256;              // texels per side
  Eigen::Vector3f colour{0.9f, 0.9f, 0.9f};   // checker: first cells; brick: bricks; noise: bright end
  Eigen::Vector3f colour2{0.2f, 0.2f, 0.2f};  // checker: second cells; brick: mortar; noise: dark end
  int cells = 8;                // checker cells per side; brick rows per texture; noise lattice cells
  unsigned seed = 1;            // noise and brick shade variation
};

// Throws InputError naming `source` for an unknown type or bad parameters.
Texture proceduralTexture(const TextureSpec& spec, const std::string& source = "texture");

}  // namespace sensable::render
