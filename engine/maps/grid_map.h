#pragma once
// A 2.5D grid map with named layers (grid_map's idea, without middleware): occupancy
// (0 free, 1 occupied), height (metres above the floor) and any number of cost layers,
// all over one geometry. Cell (row, col) covers [origin + col * resolution, + resolution)
// in x and the same in y by row; layers are Eigen matrices indexed (row, col).
#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sensable::maps {

inline constexpr const char* kOccupancy = "occupancy";
inline constexpr const char* kHeight = "height";

struct Cell {
  int row = 0, col = 0;
  bool operator==(const Cell&) const = default;
};

struct GridGeometry {
  double resolution = 0.01;         // metres per cell
  Eigen::Vector2d origin{0, 0};     // world (x, y) of the corner of cell (0, 0)
  int rows = 0, cols = 0;

  bool inside(Cell c) const { return c.row >= 0 && c.col >= 0 && c.row < rows && c.col < cols; }
  // The cell holding a world point; it may lie outside the map (check inside()).
  Cell cellOf(const Eigen::Vector2d& p) const;
  Eigen::Vector2d centre(Cell c) const;
  Eigen::Vector2d extentMax() const { return origin + resolution * Eigen::Vector2d(cols, rows); }
  bool contains(const Eigen::Vector2d& p) const { return inside(cellOf(p)); }
};

class GridMap {
 public:
  using Layer = Eigen::MatrixXf;

  GridMap() = default;
  // Refuses a resolution that is not positive and finite, and sizes under one cell.
  GridMap(double resolution, const Eigen::Vector2d& origin, int rows, int cols);
  // A map covering [min, max] (metres), rounded up to whole cells.
  static GridMap covering(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double resolution);

  const GridGeometry& geometry() const { return geometry_; }
  bool has(const std::string& layer) const { return layers_.count(layer) > 0; }
  // Adds a layer filled with `value`, or refills an existing one.
  Layer& add(const std::string& layer, float value = 0.0f);
  Layer& layer(const std::string& name);              // throws InputError if absent
  const Layer& layer(const std::string& name) const;
  std::vector<std::string> layerNames() const;
  // The value at a world point, or nullopt outside the map.
  std::optional<float> at(const std::string& layer, const Eigen::Vector2d& p) const;

  // Refuses NaN or infinite values in any layer, naming the layer and the cell.
  void validate(const std::string& source) const;

 private:
  GridGeometry geometry_;
  std::map<std::string, Layer> layers_;
};

}  // namespace sensable::maps
