#pragma once
// SPIR-V modules compiled from compute_shaders/ at build time and embedded in the
// library. A shader is named by its file stem and stage: "canny_nms_comp".
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>

namespace sensable::gpu {

using ShaderTable = std::map<std::string, std::span<const std::uint32_t>, std::less<>>;

namespace generated {
const ShaderTable& engineShaders();  // defined in the generated registry source
}

// Looks `name` up in `table`; throws Error listing the known names when it is absent.
std::span<const std::uint32_t> findShader(const ShaderTable& table, std::string_view name);

// The engine's own shaders.
inline std::span<const std::uint32_t> engineShader(std::string_view name) {
  return findShader(generated::engineShaders(), name);
}

}  // namespace sensable::gpu
