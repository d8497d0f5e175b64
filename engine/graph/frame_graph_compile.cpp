// compile(): culling, ordering, lifetimes, aliasing and barrier derivation.
#include <algorithm>
#include <map>
#include <queue>

#include "engine/gpu/context.h"
#include "engine/gpu/vk_check.h"
#include "engine/graph/frame_graph.h"
#include "engine/graph/frame_graph_impl.h"

namespace sensable::graph {
namespace {

constexpr VkAccessFlags2 kWriteAccessMask =
    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_HOST_WRITE_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT |
    VK_ACCESS_2_SHADER_WRITE_BIT;

VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

// All accesses of one pass to one resource, merged.
struct MergedAccess {
  std::uint32_t resource = 0;
  AccessScope scope;
  bool writes = false;
  bool reads = false;
};

std::vector<MergedAccess> mergeAccesses(const PassNode& pass, const std::vector<ResourceNode>& resources) {
  std::vector<MergedAccess> out;
  for (const AccessRecord& a : pass.accesses) {
    const AccessScope s = scopeOf(pass.kind, a.access);
    auto it = std::find_if(out.begin(), out.end(), [&](const MergedAccess& m) { return m.resource == a.resource; });
    if (it == out.end()) {
      out.push_back({a.resource, s, accessWrites(a.access), accessReads(a.access)});
      continue;
    }
    if (resources[a.resource].is_image && it->scope.layout != s.layout)
      throw Error("frame graph pass '" + pass.name + "' uses image '" + resources[a.resource].name +
                  "' in two layouts at once");
    it->scope.stages |= s.stages;
    it->scope.access |= s.access;
    it->scope.buffer_usage |= s.buffer_usage;
    it->scope.image_usage |= s.image_usage;
    it->writes |= accessWrites(a.access);
    it->reads |= accessReads(a.access);
  }
  return out;
}

// Per-resource hazard tracking while walking the ordered passes.
struct Tracked {
  bool touched = false;
  VkPipelineStageFlags2 write_stages = 0;
  VkAccessFlags2 write_access = 0;
  VkPipelineStageFlags2 read_stages = 0;
  VkPipelineStageFlags2 visible_stages = 0;
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
};

}  // namespace

void FrameGraph::compile() {
  if (compiled_) throw Error("frame graph: compile() called twice");
  Impl& g = *impl_;
  const auto pass_count = static_cast<std::uint32_t>(g.passes.size());
  plan_ = Plan{};
  plan_.culled.assign(pass_count, true);

  // 1. Culling: keep passes with side effects or writes to imported resources, and
  //    everything they depend on.
  std::vector<std::uint32_t> stack;
  for (std::uint32_t p = 0; p < pass_count; ++p) {
    bool root = g.passes[p].side_effect;
    for (const auto& a : g.passes[p].accesses) root |= accessWrites(a.access) && g.resources[a.resource].imported;
    if (root) stack.push_back(p);
  }
  while (!stack.empty()) {
    const std::uint32_t p = stack.back();
    stack.pop_back();
    if (!plan_.culled[p]) continue;
    plan_.culled[p] = false;
    for (auto d : g.passes[p].depends_on) stack.push_back(d);
  }

  // 2. Topological order of the kept passes (Kahn), declaration order breaking ties.
  std::vector<std::uint32_t> indegree(pass_count, 0);
  std::vector<std::vector<std::uint32_t>> dependents(pass_count);
  for (std::uint32_t p = 0; p < pass_count; ++p) {
    if (plan_.culled[p]) continue;
    for (auto d : g.passes[p].depends_on) {
      if (plan_.culled[d]) continue;  // e.g. a culled reader of an older version: no ordering needed
      ++indegree[p];
      dependents[d].push_back(p);
    }
  }
  std::priority_queue<std::uint32_t, std::vector<std::uint32_t>, std::greater<>> ready;
  for (std::uint32_t p = 0; p < pass_count; ++p)
    if (!plan_.culled[p] && indegree[p] == 0) ready.push(p);
  while (!ready.empty()) {
    const std::uint32_t p = ready.top();
    ready.pop();
    plan_.steps.push_back({p, {}});
    for (auto q : dependents[p])
      if (--indegree[q] == 0) ready.push(q);
  }
  const std::size_t kept = static_cast<std::size_t>(std::count(plan_.culled.begin(), plan_.culled.end(), false));
  if (plan_.steps.size() != kept) throw Error("frame graph: passes form a dependency cycle");

  // 3. Lifetimes and usage flags.
  const auto resource_count = static_cast<std::uint32_t>(g.resources.size());
  plan_.resources.assign(resource_count, {});
  std::vector<std::vector<MergedAccess>> merged(plan_.steps.size());
  std::vector<VkBufferUsageFlags> buffer_usage(resource_count, 0);
  std::vector<VkImageUsageFlags> image_usage(resource_count, 0);
  std::vector<bool> written_in_frame(resource_count, false);
  for (std::uint32_t s = 0; s < plan_.steps.size(); ++s) {
    merged[s] = mergeAccesses(g.passes[plan_.steps[s].pass], g.resources);
    for (const auto& m : merged[s]) {
      ResourcePlan& rp = plan_.resources[m.resource];
      if (!rp.used) rp.first = s;
      rp.used = true;
      rp.last = s;
      rp.imported = g.resources[m.resource].imported;
      buffer_usage[m.resource] |= m.scope.buffer_usage;
      image_usage[m.resource] |= m.scope.image_usage;
      written_in_frame[m.resource] = written_in_frame[m.resource] || m.writes;
    }
  }

  // 4. Physical transient resources for every slot; memory requirements from slot 0.
  VkDevice device = context_.device();
  g.slots.resize(frames_in_flight_);
  for (auto& slot : g.slots) {
    slot.buffers.assign(resource_count, VK_NULL_HANDLE);
    slot.images.assign(resource_count, VK_NULL_HANDLE);
    slot.views.assign(resource_count, VK_NULL_HANDLE);
  }
  std::vector<VkMemoryRequirements> requirements(resource_count);
  for (std::uint32_t r = 0; r < resource_count; ++r) {
    const ResourceNode& node = g.resources[r];
    if (!plan_.resources[r].used || node.imported) continue;
    for (auto& slot : g.slots) {
      if (node.is_image) {
        VkImageCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO;
        info.imageType = VK_IMAGE_TYPE_2D;
        info.format = node.image.format;
        info.extent = {node.image.width, node.image.height, 1};
        info.mipLevels = node.image.mip_levels;
        info.arrayLayers = 1;
        info.samples = VK_SAMPLE_COUNT_1_BIT;
        info.tiling = VK_IMAGE_TILING_OPTIMAL;
        info.usage = image_usage[r];
        info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        SENSABLE_VK_CHECK(vkCreateImage(device, &info, nullptr, &slot.images[r]));
        vkGetImageMemoryRequirements(device, slot.images[r], &requirements[r]);
      } else {
        VkBufferCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
        info.size = node.buffer.size;
        info.usage = buffer_usage[r];
        SENSABLE_VK_CHECK(vkCreateBuffer(device, &info, nullptr, &slot.buffers[r]));
        vkGetBufferMemoryRequirements(device, slot.buffers[r], &requirements[r]);
      }
    }
  }

  // 5. Aliasing: place each transient resource, largest first, at the lowest offset of
  //    its memory group not used by a resource whose lifetime overlaps.
  std::vector<std::uint32_t> order;
  for (std::uint32_t r = 0; r < resource_count; ++r)
    if (plan_.resources[r].used && !g.resources[r].imported) order.push_back(r);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return requirements[a].size > requirements[b].size; });
  std::map<std::pair<std::uint32_t, int>, std::uint32_t> group_of;  // (memory type, tiling) -> group
  std::vector<VkDeviceSize> group_alignment;
  std::vector<std::uint32_t> placed;
  for (std::uint32_t r : order) {
    const auto type = context_.memory().chooseMemoryType(requirements[r].memoryTypeBits, gpu::MemoryUsage::DeviceLocal);
    const int tiling = g.resources[r].is_image ? 1 : 0;
    auto [it, inserted] = group_of.emplace(std::make_pair(type, tiling), static_cast<std::uint32_t>(group_of.size()));
    if (inserted) {
      g.group_memory_type.push_back(type);
      g.group_tiling.push_back(tiling ? gpu::ResourceTiling::Optimal : gpu::ResourceTiling::Linear);
      plan_.group_bytes.push_back(0);
      group_alignment.push_back(1);
    }
    ResourcePlan& rp = plan_.resources[r];
    rp.memory_group = it->second;
    rp.size = requirements[r].size;
    std::vector<std::pair<VkDeviceSize, VkDeviceSize>> busy;  // [begin, end) of conflicting placements
    for (std::uint32_t o : placed) {
      const ResourcePlan& op = plan_.resources[o];
      if (op.memory_group != rp.memory_group) continue;
      if (op.last < rp.first || rp.last < op.first) continue;  // lifetimes disjoint: may share memory
      busy.emplace_back(op.offset, op.offset + op.size);
    }
    std::sort(busy.begin(), busy.end());
    VkDeviceSize offset = 0;
    for (const auto& [begin, end] : busy) {
      if (offset + rp.size <= begin) break;
      offset = std::max(offset, alignUp(end, requirements[r].alignment));
    }
    rp.offset = offset;
    plan_.group_bytes[rp.memory_group] = std::max(plan_.group_bytes[rp.memory_group], offset + rp.size);
    group_alignment[rp.memory_group] = std::max(group_alignment[rp.memory_group], requirements[r].alignment);
    placed.push_back(r);
  }
  // The previous occupant of each placement: the overlapping resource used last before it.
  std::vector<std::vector<std::uint32_t>> earlier_occupants(resource_count);
  for (std::uint32_t r : placed) {
    ResourcePlan& rp = plan_.resources[r];
    std::int64_t latest = -1;
    for (std::uint32_t o : placed) {
      const ResourcePlan& op = plan_.resources[o];
      if (o == r || op.memory_group != rp.memory_group || op.last >= rp.first) continue;
      if (op.offset >= rp.offset + rp.size || rp.offset >= op.offset + op.size) continue;
      earlier_occupants[r].push_back(o);
      if (latest < 0 || op.last > plan_.resources[static_cast<std::uint32_t>(latest)].last) latest = o;
    }
    rp.aliases = latest;
  }

  // 6. Memory per slot and group, then bind and create views.
  for (auto& slot : g.slots) {
    slot.memory.resize(plan_.group_bytes.size());
    for (std::size_t grp = 0; grp < plan_.group_bytes.size(); ++grp) {
      VkMemoryRequirements req{plan_.group_bytes[grp], group_alignment[grp], 1u << g.group_memory_type[grp]};
      slot.memory[grp] = context_.memory().allocate(req, gpu::MemoryUsage::DeviceLocal, g.group_tiling[grp]);
    }
    for (std::uint32_t r : placed) {
      const ResourcePlan& rp = plan_.resources[r];
      const gpu::Allocation& mem = slot.memory[rp.memory_group];
      if (g.resources[r].is_image) {
        SENSABLE_VK_CHECK(vkBindImageMemory(device, slot.images[r], mem.memory, mem.offset + rp.offset));
        slot.views[r] = gpu::createImageView(device, slot.images[r], g.resources[r].image.format,
                                             g.resources[r].image.mip_levels);
      } else {
        SENSABLE_VK_CHECK(vkBindBufferMemory(device, slot.buffers[r], mem.memory, mem.offset + rp.offset));
      }
    }
    for (std::uint32_t r = 0; r < resource_count; ++r) {
      const ResourceNode& node = g.resources[r];
      if (!node.imported) continue;
      const std::size_t i = &slot - g.slots.data();
      if (node.is_image) {
        gpu::Image* img = node.imported_images[node.imported_images.size() == 1 ? 0 : i];
        slot.images[r] = img->handle();
        slot.views[r] = img->view();
      } else {
        slot.buffers[r] = node.imported_buffers[node.imported_buffers.size() == 1 ? 0 : i]->handle();
      }
    }
  }

  // 7. Barriers.
  std::vector<Tracked> state(resource_count);
  for (std::uint32_t r = 0; r < resource_count; ++r) {
    const ResourceNode& node = g.resources[r];
    if (!node.imported) continue;
    state[r].touched = true;
    state[r].layout = node.is_image ? node.options.steady_layout : VK_IMAGE_LAYOUT_UNDEFINED;
    if (written_in_frame[r]) {  // the previous frame may still be writing it
      state[r].write_stages = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
      state[r].write_access = VK_ACCESS_2_MEMORY_WRITE_BIT;
    }
  }
  for (std::uint32_t s = 0; s < plan_.steps.size(); ++s) {
    for (const MergedAccess& m : merged[s]) {
      Tracked& t = state[m.resource];
      const bool image = g.resources[m.resource].is_image;
      Barrier b;
      b.resource = m.resource;
      b.image = image;
      b.dst_stages = m.scope.stages;
      b.dst_access = m.scope.access;
      b.old_layout = t.layout;
      b.new_layout = image ? m.scope.layout : VK_IMAGE_LAYOUT_UNDEFINED;
      bool needed = false;
      if (!t.touched) {
        // First use of a transient: wait for whoever used its memory before.
        for (std::uint32_t o : earlier_occupants[m.resource]) {
          b.src_stages |= state[o].write_stages | state[o].read_stages;
          b.src_access |= state[o].write_access;
        }
        if (b.src_stages) {
          b.aliasing = true;
          b.previous_resource = static_cast<std::uint32_t>(plan_.resources[m.resource].aliases);
          needed = true;
        }
        b.old_layout = VK_IMAGE_LAYOUT_UNDEFINED;
        needed |= image;
      } else if (m.writes || (image && t.layout != m.scope.layout)) {
        b.src_stages = t.write_stages | t.read_stages;
        b.src_access = t.write_access;
        needed = b.src_stages != 0 || (image && t.layout != m.scope.layout);
      } else if (t.write_stages && (m.scope.stages & ~t.visible_stages)) {
        b.src_stages = t.write_stages;
        b.src_access = t.write_access;
        needed = true;
      }
      if (needed) plan_.steps[s].barriers.push_back(b);

      const bool layout_changed = image && t.layout != m.scope.layout;
      t.touched = true;
      if (m.writes || layout_changed) {
        // A write or a layout transition: later accesses must wait for this pass.
        t.write_stages = m.scope.stages;
        t.write_access = m.writes ? (m.scope.access & kWriteAccessMask) : 0;
        t.read_stages = m.reads ? m.scope.stages : 0;
        // A new write is visible to no one yet; a bare layout transition is visible to
        // the stages its barrier waited for.
        t.visible_stages = m.writes ? 0 : m.scope.stages;
      } else {
        t.read_stages |= m.scope.stages;
        if (needed) t.visible_stages |= m.scope.stages;
      }
      t.layout = image ? m.scope.layout : t.layout;
    }
  }
  for (std::uint32_t r = 0; r < resource_count; ++r) {
    const ResourceNode& node = g.resources[r];
    if (!node.imported || !plan_.resources[r].used) continue;
    const Tracked& t = state[r];
    Barrier b;
    b.resource = r;
    b.image = node.is_image;
    b.src_stages = t.write_stages | t.read_stages;
    b.src_access = t.write_access;
    b.old_layout = t.layout;
    if (node.is_image && t.layout != node.options.steady_layout) {
      b.new_layout = node.options.steady_layout;
      b.dst_stages = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
      b.dst_access = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
      plan_.final_barriers.push_back(b);
    } else if (!node.is_image && node.options.host_reads_after_frame && t.write_stages) {
      b.src_stages = t.write_stages;
      b.dst_stages = VK_PIPELINE_STAGE_2_HOST_BIT;
      b.dst_access = VK_ACCESS_2_HOST_READ_BIT;
      plan_.final_barriers.push_back(b);
    }
  }

  createFrameResources();
  compiled_ = true;
}

}  // namespace sensable::graph
