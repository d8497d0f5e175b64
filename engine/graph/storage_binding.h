#pragma once
// Binding a compute pipeline whose descriptor set is storage buffers only, in binding
// order, from a pass's execute callback: what the small GPU modules (range height
// map, overhead segmenter, floor mosaic) record before each dispatch.
#include <initializer_list>

#include "engine/graph/frame_graph.h"

namespace sensable::gpu {
class ComputePipeline;
}

namespace sensable::graph {

void bindStorageBuffers(const PassContext& ctx, const gpu::ComputePipeline& pipeline, std::initializer_list<BufferHandle> buffers);

}  // namespace sensable::graph
