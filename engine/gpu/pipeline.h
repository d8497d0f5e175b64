#pragma once
// Compute and graphics pipelines with their descriptor-set and pipeline layouts. All
// pipelines use one descriptor set (set 0) and an optional push-constant block, which
// is how every Sensable shader is written.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sensable::gpu {

class Context;

struct PipelineLayoutDesc {
  std::vector<VkDescriptorType> bindings;  // binding i has type bindings[i]
  std::uint32_t push_constant_bytes = 0;
};

struct SpecializationConstant {
  std::uint32_t id = 0;
  std::uint32_t value = 0;
};

// Pipeline layout plus its set-0 layout; shared by both pipeline kinds.
class PipelineBase {
 public:
  PipelineBase(const PipelineBase&) = delete;
  PipelineBase& operator=(const PipelineBase&) = delete;
  VkPipeline handle() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout setLayout() const { return set_layout_; }
  const PipelineLayoutDesc& layoutDesc() const { return layout_desc_; }
  const std::string& name() const { return name_; }

  void pushConstants(VkCommandBuffer cmd, const void* data, std::uint32_t bytes) const;
  template <class T>
  void pushConstants(VkCommandBuffer cmd, const T& block) const {
    pushConstants(cmd, &block, static_cast<std::uint32_t>(sizeof(T)));
  }

 protected:
  PipelineBase(Context& context, std::string name, const PipelineLayoutDesc& layout, VkShaderStageFlags stages);
  ~PipelineBase();
  VkShaderModule createModule(std::span<const std::uint32_t> spirv) const;

  VkDevice device_;
  std::string name_;
  PipelineLayoutDesc layout_desc_;
  VkShaderStageFlags stages_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

class ComputePipeline : public PipelineBase {
 public:
  ComputePipeline(Context& context, std::string name, std::span<const std::uint32_t> spirv,
                  const PipelineLayoutDesc& layout, std::span<const SpecializationConstant> constants = {});
  void bind(VkCommandBuffer cmd) const;
  void bindSet(VkCommandBuffer cmd, VkDescriptorSet set) const;
};

struct VertexAttribute {
  std::uint32_t location = 0;
  VkFormat format = VK_FORMAT_R32G32B32_SFLOAT;
  std::uint32_t offset = 0;
};

struct GraphicsPipelineDesc {
  std::span<const std::uint32_t> vertex_spirv;
  std::span<const std::uint32_t> fragment_spirv;  // may be empty for depth-only passes
  PipelineLayoutDesc layout;
  std::vector<VkFormat> color_formats;
  VkFormat depth_format = VK_FORMAT_UNDEFINED;
  std::uint32_t vertex_stride = 0;  // 0: no vertex buffer (vertices generated in the shader)
  std::vector<VertexAttribute> attributes;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  bool depth_test = true;
  bool depth_write = true;
  VkCompareOp depth_compare = VK_COMPARE_OP_LESS;
};

// Uses dynamic rendering (no VkRenderPass) with dynamic viewport and scissor.
class GraphicsPipeline : public PipelineBase {
 public:
  GraphicsPipeline(Context& context, std::string name, const GraphicsPipelineDesc& desc);
  void bind(VkCommandBuffer cmd) const;
  void bindSet(VkCommandBuffer cmd, VkDescriptorSet set) const;
};

}  // namespace sensable::gpu
