#pragma once
// A time-parameterised map: static terrain (a grid map with the standing obstacles
// burned in) plus moving obstacles extrapolated to any time t. at(t) places only the
// moving obstacles' few convex pieces, so it is cheap per footstep; static cells are
// answered from per-row prefix sums and range-max tables.
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "engine/maps/cell_runs.h"
#include "engine/maps/grid_map.h"
#include "engine/maps/obstacle.h"

namespace sensable::maps {

struct PlacedPiece {
  Polygon outline;  // world frame
  Eigen::AlignedBox2d box;
  double top = 0;
  int obstacle = 0;  // index into TimedMap::obstacles()
};

// What lies under a foot.
struct FootprintStats {
  bool off_map = false;
  int cells = 0;
  int occupied = 0;             // keep-out cells of the terrain
  bool moving_contact = false;  // a moving obstacle overlaps it
  double mean_height = 0;
  double height_variance = 0;
  double min_height = 0, max_height = 0;
};

class TimedMap;

// The map at one instant.
class MapAtTime {
 public:
  double time() const { return time_; }
  const TimedMap& map() const { return *map_; }
  const std::vector<PlacedPiece>& movingPieces() const { return pieces_; }

  FootprintStats footprint(const Polygon& foot) const;
  // The highest point under a region (terrain and moving obstacles); off-map parts
  // count as +infinity.
  double maxHeight(const Polygon& region) const;
  // The mean of a terrain layer over the cells a polygon covers (0 if none).
  double meanOf(const std::string& layer, const Polygon& region) const;
  // Whether a moving piece whose top is over `above` meets the region (by default any).
  bool movingContact(const Polygon& region, double above = -std::numeric_limits<double>::infinity()) const;
  // Terrain height at a point, raised by any moving obstacle covering it.
  double heightAt(const Eigen::Vector2d& p) const;
  // The terrain with the moving obstacles burned in, for pictures and heuristics.
  GridMap rasterised() const;

 private:
  friend class TimedMap;
  MapAtTime(const TimedMap& map, double t);
  const TimedMap* map_;
  double time_;
  std::vector<PlacedPiece> pieces_;
};

class TimedMap {
 public:
  // `terrain` needs a height layer; an occupancy layer is added (all free) if absent.
  // Standing obstacles are burned into both layers (Keepout: occupancy 1; both kinds
  // raise the height to their top). Refuses non-finite layers.
  TimedMap(GridMap terrain, std::vector<Obstacle> obstacles);
  // Movable, not copyable: the tables point into their own layers.
  TimedMap(const TimedMap&) = delete;
  TimedMap& operator=(const TimedMap&) = delete;
  TimedMap(TimedMap&&) = default;
  TimedMap& operator=(TimedMap&&) = default;

  const GridMap& terrain() const { return terrain_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  const std::vector<int>& movingObstacles() const { return moving_; }
  MapAtTime at(double t) const { return MapAtTime(*this, t); }

  // Over the cells of an axis-aligned box (clipped to the map): quick bounds for the
  // exact polygon queries below, which cover a subset of them.
  struct BoxStats {
    bool off_map = false;
    int occupied = 0;
    double min_height = 0, max_height = 0;
  };
  BoxStats boxStats(const Eigen::AlignedBox2d& box) const;
  // Whether the box lies on the map over free ground of one height (then set): the
  // quick answer for open floor, from block summaries; false may still be flat.
  bool openFloor(const Eigen::AlignedBox2d& box, double& height) const;

  // The terrain alone (no moving obstacles) under a polygon.
  FootprintStats terrainFootprint(const Polygon& region) const;
  double terrainMaxHeight(const Polygon& region) const;  // +inf if partly off the map
  int terrainOccupied(const Polygon& region) const;

  // Constant-time run queries on the terrain.
  int occupiedIn(const CellRun& run) const { return int(std::lround(occupancy_sums_->in(run))); }
  double sumIn(const std::string& layer, const CellRun& run) const;
  double heightSumIn(const CellRun& run) const { return height_sums_->in(run); }
  double heightSquaresIn(const CellRun& run) const { return height_squares_.in(run); }
  double maxHeightIn(const CellRun& run) const;
  double minHeightIn(const CellRun& run) const;

 private:
  // Row-major: the queries walk along rows.
  using RowMajorD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using RowMajorF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  struct RowSums {
    RowMajorD sums;  // (rows, cols + 1): sums(r, c) = sum of the row's first c cells
    double in(const CellRun& run) const { return sums(run.row, run.col_end + 1) - sums(run.row, run.col_begin); }
  };
  // A square of kBlock x kBlock cells: boxes over open floor are settled from these
  // few summaries instead of a scan of every row.
  static constexpr int kBlock = 8;
  struct Block {
    float min_height, max_height;
    int occupied;
  };
  void burn(const Obstacle& obstacle);
  void buildTables();
  void buildBlocks();
  // Whether every block touching cells [lo, hi] is free and flat at one height (set).
  bool uniformBlocks(const Cell& lo, const Cell& hi, double& height) const;

  GridMap terrain_;
  std::vector<Obstacle> obstacles_;
  std::vector<int> moving_;
  std::map<std::string, RowSums> sums_;  // every layer
  RowSums height_squares_;
  const RowSums* occupancy_sums_ = nullptr;  // the hot layers, without a lookup by name
  const RowSums* height_sums_ = nullptr;
  std::vector<RowMajorF> height_max_, height_min_;  // level k: max (min) of 2^k cells from (r, c)
  std::vector<Block> blocks_;  // row-major, block_cols_ per row
  int block_rows_ = 0, block_cols_ = 0;
};

// Burns a placed piece into occupancy and height layers (cells it overlaps).
void burnPiece(GridMap& map, const Polygon& outline, double top, bool keepout);

}  // namespace sensable::maps
