#include "bench/walk_perception.h"

#include <algorithm>
#include <cmath>

namespace sensable::bench {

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
