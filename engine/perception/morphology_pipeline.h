#pragma once
// The overhead_morph compute shader (byte-parallel erosion or dilation of mask words),
// shared by the overhead segmenter and the floor mosaic. Internal to engine/perception
// (it includes the Vulkan pipeline header).
#include <cstdint>
#include <memory>
#include <string>

#include "engine/gpu/pipeline.h"

namespace sensable::perception {

struct MorphologyPush {
  std::int32_t width, height;  // pixels; width a multiple of 4
};

// A pipeline of overhead_morph specialised for `radius` (in [1, 4]) and the operation;
// bind the source and target mask buffers, push a MorphologyPush, and dispatch one
// invocation per four pixels (groups of 64).
std::unique_ptr<gpu::ComputePipeline> makeMorphologyPipeline(gpu::Context& context, const std::string& name, int radius, bool dilate);

}  // namespace sensable::perception
