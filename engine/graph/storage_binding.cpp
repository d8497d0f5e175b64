#include "engine/graph/storage_binding.h"

#include "engine/gpu/descriptors.h"
#include "engine/gpu/pipeline.h"

namespace sensable::graph {

void bindStorageBuffers(const PassContext& ctx, const gpu::ComputePipeline& pipeline, std::initializer_list<BufferHandle> buffers) {
  const VkDescriptorSet set = ctx.descriptors().allocate(pipeline.setLayout());
  gpu::DescriptorWriter writer;
  std::uint32_t binding = 0;
  for (const BufferHandle b : buffers) writer.buffer(binding++, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, ctx.buffer(b));
  writer.update(ctx.device(), set);
  pipeline.bind(ctx.cmd());
  pipeline.bindSet(ctx.cmd(), set);
}

}  // namespace sensable::graph
