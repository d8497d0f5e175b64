#pragma once
// Named handles shared between the functions that each build part of a graph (front
// end, tracker, planners), so they compose without knowing each other.
#include <map>
#include <string>

#include "engine/core/error.h"
#include "engine/graph/resource.h"

namespace sensable::graph {

class Blackboard {
 public:
  void put(const std::string& name, ResourceHandle handle) { entries_[name] = handle; }
  bool has(const std::string& name) const { return entries_.count(name) != 0; }
  template <class Handle>
  Handle get(const std::string& name) const {
    const auto it = entries_.find(name);
    if (it == entries_.end()) throw Error("frame graph blackboard has no entry '" + name + "'");
    Handle h;
    static_cast<ResourceHandle&>(h) = it->second;
    return h;
  }

 private:
  std::map<std::string, ResourceHandle> entries_;
};

}  // namespace sensable::graph
