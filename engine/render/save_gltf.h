#pragma once
// Writes a Model as one self-contained glTF 2.0 file (.gltf, buffers and PNG
// textures embedded as data URIs) that loadGltf reads back: every placed mesh with
// its positions, normals, texture coordinates and material. Node hierarchy and
// segments are not written (the meshes are baked into the model frame).
#include <string>

#include "engine/render/model.h"

namespace sensable::render {

// InputError naming `path` when it cannot be written; nothing is left behind then.
void saveGltf(const Model& model, const std::string& path);

}  // namespace sensable::render
