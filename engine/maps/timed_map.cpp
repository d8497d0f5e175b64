#include "engine/maps/timed_map.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "engine/core/error.h"

namespace sensable::maps {
namespace {

PlacedPiece place(const ObstaclePiece& piece, const Pose2& pose, int index) {
  PlacedPiece p;
  p.outline = transformed(piece.outline, pose);
  p.box = bounds(p.outline);
  p.top = piece.top;
  p.obstacle = index;
  return p;
}

bool overlaps(const PlacedPiece& piece, const Eigen::AlignedBox2d& box, const Polygon& region) {
  return piece.box.intersects(box) && intersects(piece.outline, region);
}

}  // namespace

void burnPiece(GridMap& map, const Polygon& outline, double top, bool keepout) {
  GridMap::Layer& height = map.layer(kHeight);
  GridMap::Layer* occupancy = keepout ? &map.layer(kOccupancy) : nullptr;
  for (const CellRun& run : coveredCells(outline, map.geometry()).runs)
    for (int c = run.col_begin; c <= run.col_end; ++c) {
      height(run.row, c) = std::max(height(run.row, c), float(top));
      if (occupancy) (*occupancy)(run.row, c) = 1.0f;
    }
}

TimedMap::TimedMap(GridMap terrain, std::vector<Obstacle> obstacles) : terrain_(std::move(terrain)), obstacles_(std::move(obstacles)) {
  if (!terrain_.has(kHeight)) throw InputError("map", "layers", "needs a 'height' layer");
  if (!terrain_.has(kOccupancy)) terrain_.add(kOccupancy, 0.0f);
  terrain_.validate("map");
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const Obstacle& o = obstacles_[i];
    if (o.pieces.empty()) throw InputError("obstacle '" + o.name + "'", "pieces", "none");
    if (!o.velocity.allFinite() || !std::isfinite(o.angular_velocity))
      throw InputError("obstacle '" + o.name + "'", "velocity", "must be finite");
    if (o.moving())
      moving_.push_back(int(i));
    else
      burn(o);
  }
  buildTables();
}

void TimedMap::burn(const Obstacle& o) {
  for (const ObstaclePiece& piece : o.pieces)
    burnPiece(terrain_, transformed(piece.outline, o.pose), piece.top, o.kind == ObstacleKind::Keepout);
}

void TimedMap::buildTables() {
  const GridGeometry& g = terrain_.geometry();
  auto prefix = [&](auto value) {
    RowSums s;
    s.sums.setZero(g.rows, g.cols + 1);
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c) s.sums(r, c + 1) = s.sums(r, c) + value(r, c);
    return s;
  };
  for (const std::string& name : terrain_.layerNames()) {
    const GridMap::Layer& l = terrain_.layer(name);
    sums_[name] = prefix([&](int r, int c) { return double(l(r, c)); });
  }
  const GridMap::Layer& h = terrain_.layer(kHeight);
  height_squares_ = prefix([&](int r, int c) { return double(h(r, c)) * h(r, c); });
  occupancy_sums_ = &sums_.at(kOccupancy), height_sums_ = &sums_.at(kHeight);
  auto sparse = [&](auto pick) {
    std::vector<RowMajorF> levels(1, RowMajorF(h));
    for (int span = 2; span <= g.cols; span *= 2) {
      const RowMajorF& prev = levels.back();
      RowMajorF next = prev;
      for (int c = 0; c + span <= g.cols; ++c) next.col(c) = pick(prev.col(c), prev.col(c + span / 2));
      levels.push_back(std::move(next));
    }
    return levels;
  };
  height_max_ = sparse([](const auto& a, const auto& b) { return a.cwiseMax(b); });
  height_min_ = sparse([](const auto& a, const auto& b) { return a.cwiseMin(b); });
  buildBlocks();
}

void TimedMap::buildBlocks() {
  const GridGeometry& g = terrain_.geometry();
  const GridMap::Layer& h = terrain_.layer(kHeight);
  const GridMap::Layer& occupancy = terrain_.layer(kOccupancy);
  block_rows_ = (g.rows + kBlock - 1) / kBlock, block_cols_ = (g.cols + kBlock - 1) / kBlock;
  blocks_.assign(std::size_t(block_rows_) * std::size_t(block_cols_),
                 {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(), 0});
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      Block& b = blocks_[std::size_t(r / kBlock * block_cols_ + c / kBlock)];
      b.min_height = std::min(b.min_height, h(r, c)), b.max_height = std::max(b.max_height, h(r, c));
      b.occupied += occupancy(r, c) > 0.5f;
    }
}

bool TimedMap::uniformBlocks(const Cell& lo, const Cell& hi, double& height) const {
  const Block& first = blocks_[std::size_t(lo.row / kBlock * block_cols_ + lo.col / kBlock)];
  for (int br = lo.row / kBlock; br <= hi.row / kBlock; ++br)
    for (int bc = lo.col / kBlock; bc <= hi.col / kBlock; ++bc) {
      const Block& b = blocks_[std::size_t(br * block_cols_ + bc)];
      if (b.occupied != 0 || b.min_height != first.max_height || b.max_height != first.max_height) return false;
    }
  height = first.max_height;
  return true;
}

double TimedMap::sumIn(const std::string& layer, const CellRun& run) const {
  const auto it = sums_.find(layer);
  if (it == sums_.end()) throw InputError("map", layer, "no such layer");
  return it->second.in(run);
}

double TimedMap::maxHeightIn(const CellRun& run) const {
  const int level = std::bit_width(unsigned(run.col_end - run.col_begin + 1)) - 1;
  const RowMajorF& t = height_max_[std::size_t(level)];
  return std::max(t(run.row, run.col_begin), t(run.row, run.col_end + 1 - (1 << level)));
}

double TimedMap::minHeightIn(const CellRun& run) const {
  const int level = std::bit_width(unsigned(run.col_end - run.col_begin + 1)) - 1;
  const RowMajorF& t = height_min_[std::size_t(level)];
  return std::min(t(run.row, run.col_begin), t(run.row, run.col_end + 1 - (1 << level)));
}

MapAtTime::MapAtTime(const TimedMap& map, double t) : map_(&map), time_(t) {
  for (int index : map.movingObstacles()) {
    const Obstacle& o = map.obstacles()[std::size_t(index)];
    const Pose2 pose = o.poseAt(t);
    for (const ObstaclePiece& piece : o.pieces) pieces_.push_back(place(piece, pose, index));
  }
}

bool MapAtTime::movingContact(const Polygon& region, double above) const {
  const Eigen::AlignedBox2d box = bounds(region);
  return std::any_of(pieces_.begin(), pieces_.end(), [&](const PlacedPiece& p) { return p.top > above && overlaps(p, box, region); });
}

bool TimedMap::openFloor(const Eigen::AlignedBox2d& box, double& height) const {
  const GridGeometry& g = terrain_.geometry();
  if ((box.min().array() < g.origin.array()).any() || (box.max().array() > g.extentMax().array()).any()) return false;
  const Cell lo = g.cellOf(box.min()), hi = g.cellOf(box.max());
  return uniformBlocks({std::max(lo.row, 0), std::max(lo.col, 0)}, {std::min(hi.row, g.rows - 1), std::min(hi.col, g.cols - 1)}, height);
}

TimedMap::BoxStats TimedMap::boxStats(const Eigen::AlignedBox2d& box) const {
  const GridGeometry& g = terrain_.geometry();
  BoxStats s;
  s.off_map = (box.min().array() < g.origin.array()).any() || (box.max().array() > g.extentMax().array()).any();
  const Cell lo = g.cellOf(box.min()), hi = g.cellOf(box.max());
  const int c0 = std::max(lo.col, 0), c1 = std::min(hi.col, g.cols - 1);
  s.min_height = std::numeric_limits<double>::infinity(), s.max_height = -s.min_height;
  const int r0 = std::max(lo.row, 0), r1 = std::min(hi.row, g.rows - 1);
  if (c0 > c1 || r0 > r1) return s;
  // Open floor: every cell of the blocks is free at one height, so are the box's.
  if (double height; uniformBlocks({r0, c0}, {r1, c1}, height)) return s.min_height = s.max_height = height, s;
  for (int r = r0; r <= r1; ++r) {
    const CellRun run{r, c0, c1};
    s.occupied += occupiedIn(run);
    s.min_height = std::min(s.min_height, minHeightIn(run));
    s.max_height = std::max(s.max_height, maxHeightIn(run));
  }
  return s;
}

FootprintStats TimedMap::terrainFootprint(const Polygon& foot) const {
  FootprintStats s;
  const Coverage cover = coveredCells(foot, terrain_.geometry());
  s.off_map = cover.off_map;
  double sum = 0, squares = 0;
  s.min_height = std::numeric_limits<double>::infinity(), s.max_height = -s.min_height;
  for (const CellRun& run : cover.runs) {
    s.cells += run.col_end - run.col_begin + 1;
    s.occupied += occupiedIn(run);
    sum += heightSumIn(run);
    squares += heightSquaresIn(run);
    s.min_height = std::min(s.min_height, minHeightIn(run));
    s.max_height = std::max(s.max_height, maxHeightIn(run));
  }
  if (s.cells > 0) {
    s.mean_height = sum / s.cells;
    s.height_variance = std::max(0.0, squares / s.cells - s.mean_height * s.mean_height);
  }
  return s;
}

double TimedMap::terrainMaxHeight(const Polygon& region) const {
  const Coverage cover = coveredCells(region, terrain_.geometry());
  if (cover.off_map) return std::numeric_limits<double>::infinity();
  double top = -std::numeric_limits<double>::infinity();
  for (const CellRun& run : cover.runs) top = std::max(top, maxHeightIn(run));
  return top;
}

int TimedMap::terrainOccupied(const Polygon& region) const {
  int occupied = 0;
  for (const CellRun& run : coveredCells(region, terrain_.geometry()).runs) occupied += occupiedIn(run);
  return occupied;
}

FootprintStats MapAtTime::footprint(const Polygon& foot) const {
  FootprintStats s = map_->terrainFootprint(foot);
  s.moving_contact = movingContact(foot);
  return s;
}

double MapAtTime::maxHeight(const Polygon& region) const {
  double top = map_->terrainMaxHeight(region);
  const Eigen::AlignedBox2d box = bounds(region);
  for (const PlacedPiece& p : pieces_)
    if (overlaps(p, box, region)) top = std::max(top, p.top);
  return top;
}

double MapAtTime::meanOf(const std::string& layer, const Polygon& region) const {
  const Coverage cover = coveredCells(region, map_->terrain().geometry());
  double sum = 0;
  int cells = 0;
  for (const CellRun& run : cover.runs) {
    sum += map_->sumIn(layer, run);
    cells += run.col_end - run.col_begin + 1;
  }
  return cells > 0 ? sum / cells : 0.0;
}

double MapAtTime::heightAt(const Eigen::Vector2d& p) const {
  const auto h = map_->terrain().at(kHeight, p);
  double top = h ? double(*h) : std::numeric_limits<double>::infinity();
  for (const PlacedPiece& piece : pieces_)
    if (piece.box.contains(p) && contains(piece.outline, p)) top = std::max(top, piece.top);
  return top;
}

GridMap MapAtTime::rasterised() const {
  GridMap out = map_->terrain();
  for (const PlacedPiece& p : pieces_) burnPiece(out, p.outline, p.top, true);
  return out;
}

}  // namespace sensable::maps
