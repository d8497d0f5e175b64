// Graph construction: passes, virtual resources, versioned handles.
#include "engine/graph/frame_graph.h"

#include <spdlog/spdlog.h>

#include "engine/gpu/context.h"
#include "engine/gpu/vk_check.h"
#include "engine/graph/frame_graph_impl.h"

namespace sensable::graph {

void FrameGraph::Impl::checkHandle(const ResourceHandle& h, bool image, const std::string& pass) const {
  if (!h.valid() || h.index >= resources.size())
    throw Error("frame graph pass '" + pass + "': invalid resource handle");
  const ResourceNode& r = resources[h.index];
  if (r.is_image != image)
    throw Error("frame graph pass '" + pass + "': '" + r.name + "' is " + (r.is_image ? "an image" : "a buffer"));
  if (h.version != r.version())
    throw Error("frame graph pass '" + pass + "': handle of '" + r.name + "' is stale (version " +
                std::to_string(h.version) + ", current " + std::to_string(r.version()) +
                "); use the handle returned by write()");
}

FrameGraph::FrameGraph(gpu::Context& context, std::uint32_t frames_in_flight)
    : context_(context), frames_in_flight_(frames_in_flight), impl_(std::make_unique<Impl>()) {
  if (frames_in_flight == 0) throw Error("frame graph: frames_in_flight must be at least 1");
}

std::uint32_t FrameGraph::beginPass(const std::string& name, PassKind kind) {
  if (compiled_) throw Error("frame graph: cannot add pass '" + name + "' after compile()");
  impl_->passes.push_back(PassNode{name, kind, {}, {}, false, {}});
  return static_cast<std::uint32_t>(impl_->passes.size() - 1);
}

void FrameGraph::endPass(std::uint32_t pass, std::function<void(PassContext&)> execute) {
  impl_->passes[pass].execute = std::move(execute);
}

BufferHandle FrameGraph::importBuffer(const std::string& name, std::vector<gpu::Buffer*> per_slot,
                                      ImportOptions options) {
  if (per_slot.empty() || (per_slot.size() != 1 && per_slot.size() != frames_in_flight_))
    throw Error("frame graph: import of '" + name + "' needs 1 or " + std::to_string(frames_in_flight_) + " buffers");
  ResourceNode r;
  r.name = name;
  r.imported = true;
  r.options = options;
  r.buffer.size = per_slot.front()->size();
  r.imported_buffers = std::move(per_slot);
  impl_->resources.push_back(std::move(r));
  BufferHandle h;
  h.index = static_cast<std::uint32_t>(impl_->resources.size() - 1);
  return h;
}

ImageHandle FrameGraph::importImage(const std::string& name, std::vector<gpu::Image*> per_slot, ImportOptions options) {
  if (per_slot.empty() || (per_slot.size() != 1 && per_slot.size() != frames_in_flight_))
    throw Error("frame graph: import of '" + name + "' needs 1 or " + std::to_string(frames_in_flight_) + " images");
  ResourceNode r;
  r.name = name;
  r.is_image = true;
  r.imported = true;
  r.options = options;
  const auto& d = per_slot.front()->desc();
  r.image = {d.width, d.height, d.format, d.mip_levels};
  r.imported_images = std::move(per_slot);
  impl_->resources.push_back(std::move(r));
  ImageHandle h;
  h.index = static_cast<std::uint32_t>(impl_->resources.size() - 1);
  return h;
}

BufferHandle PassBuilder::createBuffer(const std::string& name, const BufferDesc& desc) {
  if (desc.size == 0) throw Error("frame graph: buffer '" + name + "' has size 0");
  ResourceNode r;
  r.name = name;
  r.buffer = desc;
  graph_.impl_->resources.push_back(std::move(r));
  BufferHandle h;
  h.index = static_cast<std::uint32_t>(graph_.impl_->resources.size() - 1);
  return h;
}

ImageHandle PassBuilder::createImage(const std::string& name, const ImageDesc& desc) {
  if (desc.width == 0 || desc.height == 0) throw Error("frame graph: image '" + name + "' has a zero dimension");
  ResourceNode r;
  r.name = name;
  r.is_image = true;
  r.image = desc;
  graph_.impl_->resources.push_back(std::move(r));
  ImageHandle h;
  h.index = static_cast<std::uint32_t>(graph_.impl_->resources.size() - 1);
  return h;
}

namespace {

void addDependency(PassNode& pass, std::uint32_t self, std::int64_t on) {
  if (on < 0 || on == static_cast<std::int64_t>(self)) return;
  const auto p = static_cast<std::uint32_t>(on);
  for (auto d : pass.depends_on)
    if (d == p) return;
  pass.depends_on.push_back(p);
}

template <class Handle>
Handle doRead(FrameGraph::Impl& impl, std::uint32_t pass, Handle h, Access access, bool image) {
  PassNode& node = impl.passes[pass];
  impl.checkHandle(h, image, node.name);
  if (accessWrites(access))
    throw Error("frame graph pass '" + node.name + "': read() with the writing access " + accessName(access));
  ResourceNode& r = impl.resources[h.index];
  if (r.producer[h.version] < 0 && !r.imported)
    throw Error("frame graph pass '" + node.name + "' reads '" + r.name + "' before any pass writes it");
  if (r.producer[h.version] != static_cast<std::int64_t>(pass)) {
    addDependency(node, pass, r.producer[h.version]);
    r.readers[h.version].push_back(pass);
  }
  node.accesses.push_back({h.index, access});
  return h;
}

template <class Handle>
Handle doWrite(FrameGraph::Impl& impl, std::uint32_t pass, Handle h, Access access, bool image) {
  PassNode& node = impl.passes[pass];
  impl.checkHandle(h, image, node.name);
  if (!accessWrites(access))
    throw Error("frame graph pass '" + node.name + "': write() with the read-only access " + accessName(access));
  ResourceNode& r = impl.resources[h.index];
  // The new version must follow the previous writer and every reader of the old one.
  addDependency(node, pass, r.producer[h.version]);
  for (auto reader : r.readers[h.version])
    addDependency(node, pass, reader);
  r.producer.push_back(pass);
  r.readers.emplace_back();
  node.accesses.push_back({h.index, access});
  Handle next = h;
  next.version = r.version();
  return next;
}

}  // namespace

BufferHandle PassBuilder::read(BufferHandle h, Access a) { return doRead(*graph_.impl_, pass_, h, a, false); }
ImageHandle PassBuilder::read(ImageHandle h, Access a) { return doRead(*graph_.impl_, pass_, h, a, true); }
BufferHandle PassBuilder::write(BufferHandle h, Access a) { return doWrite(*graph_.impl_, pass_, h, a, false); }
ImageHandle PassBuilder::write(ImageHandle h, Access a) { return doWrite(*graph_.impl_, pass_, h, a, true); }
void PassBuilder::sideEffect() { graph_.impl_->passes[pass_].side_effect = true; }

const std::string& FrameGraph::passName(std::uint32_t pass) const { return impl_->passes.at(pass).name; }
const std::string& FrameGraph::resourceName(std::uint32_t r) const { return impl_->resources.at(r).name; }
std::size_t FrameGraph::passCount() const { return impl_->passes.size(); }
std::size_t FrameGraph::resourceCount() const { return impl_->resources.size(); }

}  // namespace sensable::graph
