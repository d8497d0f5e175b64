#include "engine/graph/resource.h"

namespace sensable::graph {

bool accessWrites(Access a) {
  switch (a) {
    case Access::StorageWrite:
    case Access::StorageReadWrite:
    case Access::TransferWrite:
    case Access::ColorAttachment:
    case Access::DepthAttachment:
    case Access::HostWrite: return true;
    default: return false;
  }
}

bool accessReads(Access a) {
  switch (a) {
    case Access::StorageWrite:
    case Access::TransferWrite:
    case Access::HostWrite: return false;
    default: return true;  // attachments are loaded, read-write storage is read
  }
}

const char* accessName(Access a) {
  switch (a) {
    case Access::StorageRead: return "storage-read";
    case Access::StorageWrite: return "storage-write";
    case Access::StorageReadWrite: return "storage-read-write";
    case Access::UniformRead: return "uniform";
    case Access::SampledRead: return "sampled";
    case Access::IndirectRead: return "indirect";
    case Access::TransferRead: return "transfer-read";
    case Access::TransferWrite: return "transfer-write";
    case Access::ColorAttachment: return "color-attachment";
    case Access::DepthAttachment: return "depth-attachment";
    case Access::VertexRead: return "vertex";
    case Access::IndexRead: return "index";
    case Access::HostRead: return "host-read";
    case Access::HostWrite: return "host-write";
  }
  return "?";
}

// Storage access to a buffer may go through a storage-buffer or a storage-texel-buffer
// descriptor; transient buffers allow both.
constexpr VkBufferUsageFlags kStorageBufferUsage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;

AccessScope scopeOf(PassKind kind, Access a) {
  const VkPipelineStageFlags2 shader = kind == PassKind::Graphics
                                           ? (VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT)
                                           : VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  AccessScope s;
  switch (a) {
    case Access::StorageRead:
      s = {shader, VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_GENERAL, kStorageBufferUsage,
           VK_IMAGE_USAGE_STORAGE_BIT};
      break;
    case Access::StorageWrite:
      s = {shader, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL, kStorageBufferUsage,
           VK_IMAGE_USAGE_STORAGE_BIT};
      break;
    case Access::StorageReadWrite:
      s = {shader, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL,
           kStorageBufferUsage, VK_IMAGE_USAGE_STORAGE_BIT};
      break;
    case Access::UniformRead:
      s = {shader, VK_ACCESS_2_UNIFORM_READ_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, 0};
      break;
    case Access::SampledRead:
      s = {shader, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
           VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, VK_IMAGE_USAGE_SAMPLED_BIT};
      break;
    case Access::IndirectRead:
      s = {VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
           VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, 0};
      break;
    case Access::TransferRead:
      s = {VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
           VK_BUFFER_USAGE_TRANSFER_SRC_BIT, VK_IMAGE_USAGE_TRANSFER_SRC_BIT};
      break;
    case Access::TransferWrite:
      s = {VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
           VK_BUFFER_USAGE_TRANSFER_DST_BIT, VK_IMAGE_USAGE_TRANSFER_DST_BIT};
      break;
    case Access::ColorAttachment:
      s = {VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
           VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
           VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, 0, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT};
      break;
    case Access::DepthAttachment:
      s = {VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
           VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
           VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, 0, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT};
      break;
    case Access::VertexRead:
      s = {VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT, VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT,
           VK_IMAGE_LAYOUT_UNDEFINED, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, 0};
      break;
    case Access::IndexRead:
      s = {VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT, VK_ACCESS_2_INDEX_READ_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
           VK_BUFFER_USAGE_INDEX_BUFFER_BIT, 0};
      break;
    case Access::HostRead:
      s = {VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT, VK_IMAGE_LAYOUT_GENERAL, 0, 0};
      break;
    case Access::HostWrite:
      s = {VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL, 0, 0};
      break;
  }
  return s;
}

}  // namespace sensable::graph
