#pragma once
// Height maps from scenes (thesis §6.10): the scene's models drawn by an orthographic
// depth pass looking straight down, depth turned into height between the near and far
// planes. Objects may be moved to a future time first, by a velocity and a yaw rate
// each (the EKF's twist, or a script). The interface is free of Vulkan.
#include <Eigen/Core>

#include <map>
#include <set>
#include <string>

#include "engine/maps/grid_map.h"

namespace sensable::gpu {
class Context;
}
namespace sensable::render {
struct Scene;
}

namespace sensable::maps {

struct ObjectMotion {
  Eigen::Vector3d velocity{0, 0, 0};  // m/s, world frame
  double yaw_rate = 0;                // rad/s about the world z axis through the object's origin
};

struct SceneHeightOptions {
  Eigen::Vector2d min{0, 0}, max{1, 1};  // the map's extent on the floor, metres
  double cell = 0.01;
  double z_min = -0.5, z_max = 3.0;      // the depth pass's near and far planes as heights
  double time = 0;                       // seconds ahead: objects with a motion move this far
  std::map<std::string, ObjectMotion> motions;
  std::set<std::string> keepout;         // objects whose cells are keep-out (not stood on)
  std::set<std::string> ignore;          // objects left out (the floor plane, say)
};

// A map with `height` (0 where nothing was drawn) and `occupancy` layers. Refuses an
// extent, cell or plane pair that makes no map, and names unknown objects.
GridMap renderHeightMap(gpu::Context& context, const render::Scene& scene, const SceneHeightOptions& options);

}  // namespace sensable::maps
