#include "engine/perception/morphology_pipeline.h"

#include "engine/gpu/shader_registry.h"

namespace sensable::perception {

std::unique_ptr<gpu::ComputePipeline> makeMorphologyPipeline(gpu::Context& context, const std::string& name, int radius, bool dilate) {
  const gpu::SpecializationConstant constants[2] = {{0, std::uint32_t(radius)}, {1, dilate ? 1u : 0u}};
  const gpu::PipelineLayoutDesc layout{{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, sizeof(MorphologyPush)};
  return std::make_unique<gpu::ComputePipeline>(context, name, gpu::engineShader("overhead_morph_comp"), layout, constants);
}

}  // namespace sensable::perception
