#include "engine/maps/grid_map.h"

#include <cmath>

#include "engine/core/error.h"

namespace sensable::maps {

Cell GridGeometry::cellOf(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = (p - origin) / resolution;
  return {int(std::floor(q.y())), int(std::floor(q.x()))};
}

Eigen::Vector2d GridGeometry::centre(Cell c) const {
  return origin + resolution * Eigen::Vector2d(c.col + 0.5, c.row + 0.5);
}

GridMap::GridMap(double resolution, const Eigen::Vector2d& origin, int rows, int cols) {
  if (!(resolution > 0) || !std::isfinite(resolution)) throw InputError("grid map", "resolution", "must be positive and finite");
  if (!origin.allFinite()) throw InputError("grid map", "origin", "must be finite");
  if (rows < 1 || cols < 1) throw InputError("grid map", "size", "needs at least one cell");
  if (double(rows) * cols > 1e8) throw InputError("grid map", "size", "more than 10^8 cells");
  geometry_ = {resolution, origin, rows, cols};
}

GridMap GridMap::covering(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double resolution) {
  if (!min.allFinite() || !max.allFinite() || (max.array() <= min.array()).any())
    throw InputError("grid map", "extent", "max must exceed min in x and y");
  const Eigen::Vector2d cells = ((max - min) / resolution).array().ceil();
  return GridMap(resolution, min, int(cells.y()), int(cells.x()));
}

GridMap::Layer& GridMap::add(const std::string& name, float value) {
  Layer& l = layers_[name];
  l.setConstant(geometry_.rows, geometry_.cols, value);
  return l;
}

GridMap::Layer& GridMap::layer(const std::string& name) {
  auto it = layers_.find(name);
  if (it == layers_.end()) throw InputError("grid map", name, "no such layer");
  return it->second;
}

const GridMap::Layer& GridMap::layer(const std::string& name) const { return const_cast<GridMap*>(this)->layer(name); }

std::vector<std::string> GridMap::layerNames() const {
  std::vector<std::string> names;
  for (const auto& [name, l] : layers_) names.push_back(name);
  return names;
}

std::optional<float> GridMap::at(const std::string& name, const Eigen::Vector2d& p) const {
  const Cell c = geometry_.cellOf(p);
  if (!geometry_.inside(c)) return std::nullopt;
  return layer(name)(c.row, c.col);
}

void GridMap::validate(const std::string& source) const {
  for (const auto& [name, l] : layers_)
    for (int c = 0; c < l.cols(); ++c)
      for (int r = 0; r < l.rows(); ++r)
        if (!std::isfinite(l(r, c)))
          throw InputError(source, "layer '" + name + "'",
                           "not finite at row " + std::to_string(r) + ", column " + std::to_string(c));
}

}  // namespace sensable::maps
