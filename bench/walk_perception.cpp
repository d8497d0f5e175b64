#include "bench/walk_perception.h"

#include <algorithm>
#include <cmath>

namespace sensable::bench {

void PerceptionAccuracy::merge(const PerceptionAccuracy& o) {
  for (auto [to, from] : {std::pair{&obstacle_errors, &o.obstacle_errors}, std::pair{&outline_shortfalls, &o.outline_shortfalls},
                          std::pair{&hidden_outline_shortfalls, &o.hidden_outline_shortfalls},
                          std::pair{&robot_errors, &o.robot_errors}, std::pair{&robot_yaw_errors, &o.robot_yaw_errors},
                          std::pair{&goal_errors, &o.goal_errors}, std::pair{&frame_seconds, &o.frame_seconds},
                          std::pair{&height_errors, &o.height_errors}})
    to->insert(to->end(), from->begin(), from->end());
  missed_obstacles += o.missed_obstacles, hidden_missed_obstacles += o.hidden_missed_obstacles;
  frames += o.frames, stray_tracks += o.stray_tracks, merged_tracks += o.merged_tracks, robot_unseen += o.robot_unseen;
  obstacle_cells += o.obstacle_cells, obstacle_cells_missed += o.obstacle_cells_missed;
  false_obstacle_cells += o.false_obstacle_cells, view_cells += o.view_cells;
}

double shortfall(const maps::Polygon& outline, const std::vector<const maps::Polygon*>& covers) {
  double worst = 0;
  for (const Eigen::Vector2d& p : outline) {
    double nearest = 1e300;
    for (const maps::Polygon* cover : covers) {
      double outside = -1e300;  // a convex polygon's signed distance: the largest over its edges' lines
      for (std::size_t i = 0; i < cover->size(); ++i) {
        const Eigen::Vector2d a = (*cover)[i], edge = ((*cover)[(i + 1) % cover->size()] - a).normalized();
        outside = std::max(outside, (p - a).x() * edge.y() - (p - a).y() * edge.x());  // positive right of a CCW edge
      }
      nearest = std::min(nearest, outside);
    }
    worst = std::max(worst, nearest);
  }
  return worst;
}

}  // namespace sensable::bench
