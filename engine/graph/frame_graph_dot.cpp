// Graphviz rendering of a compiled graph: passes as boxes (culled ones dashed),
// resources as ellipses (imported ones doubled), edges labelled with the access.
#include <sstream>

#include "engine/graph/frame_graph.h"
#include "engine/graph/frame_graph_impl.h"

namespace sensable::graph {
namespace {

const char* kindName(PassKind k) {
  switch (k) {
    case PassKind::Compute: return "compute";
    case PassKind::Graphics: return "graphics";
    case PassKind::Transfer: return "transfer";
    case PassKind::Host: return "host";
  }
  return "?";
}

}  // namespace

std::string FrameGraph::dot() const {
  const Impl& g = *impl_;
  std::ostringstream out;
  out << "digraph frame_graph {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
  std::vector<int> step_of(g.passes.size(), -1);
  for (std::size_t s = 0; s < plan_.steps.size(); ++s) step_of[plan_.steps[s].pass] = static_cast<int>(s);
  for (std::size_t p = 0; p < g.passes.size(); ++p) {
    const bool culled = plan_.culled.empty() || plan_.culled[p];
    out << "  p" << p << " [shape=box, label=\"" << g.passes[p].name << "\\n" << kindName(g.passes[p].kind);
    if (!culled) out << " #" << step_of[p] << ", " << plan_.steps[step_of[p]].barriers.size() << " barrier(s)";
    out << "\"" << (culled ? ", style=dashed, color=gray" : ", style=filled, fillcolor=lightblue") << "];\n";
  }
  for (std::size_t r = 0; r < g.resources.size(); ++r) {
    const ResourceNode& res = g.resources[r];
    out << "  r" << r << " [shape=ellipse" << (res.imported ? ", peripheries=2" : "") << ", label=\"" << res.name;
    if (res.is_image) out << "\\n" << res.image.width << "x" << res.image.height;
    else out << "\\n" << res.buffer.size << " B";
    if (!plan_.resources.empty() && plan_.resources[r].used && !res.imported)
      out << "\\n@" << plan_.resources[r].offset << " group " << plan_.resources[r].memory_group;
    out << "\"];\n";
  }
  for (std::size_t p = 0; p < g.passes.size(); ++p)
    for (const auto& a : g.passes[p].accesses) {
      if (accessWrites(a.access)) out << "  p" << p << " -> r" << a.resource;
      else out << "  r" << a.resource << " -> p" << p;
      out << " [label=\"" << accessName(a.access) << "\"];\n";
    }
  for (std::size_t r = 0; r < plan_.resources.size(); ++r)
    if (plan_.resources[r].aliases >= 0)
      out << "  r" << r << " -> r" << plan_.resources[r].aliases << " [style=dotted, label=\"aliases\"];\n";
  out << "}\n";
  return out.str();
}

}  // namespace sensable::graph
