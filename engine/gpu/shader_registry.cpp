#include "engine/gpu/shader_registry.h"

#include "engine/core/error.h"

namespace sensable::gpu {

std::span<const std::uint32_t> findShader(const ShaderTable& table, std::string_view name) {
  const auto it = table.find(name);
  if (it != table.end()) return it->second;
  std::string known;
  for (const auto& [key, code] : table) known += (known.empty() ? "" : ", ") + key;
  throw Error("unknown shader '" + std::string(name) + "' (embedded: " + known + ")");
}

}  // namespace sensable::gpu
