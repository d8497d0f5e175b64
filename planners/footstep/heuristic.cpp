#include "planners/footstep/heuristic.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>
#include <queue>
#include <stdexcept>

namespace sensable::planners {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

}  // namespace

int StepProgress::steps(double metres) const {
  if (!(metres > 0)) return 0;
  if (metres <= reach) return 1;
  const double even = 2 * std::ceil(metres / pair_reach), odd = 2 * std::ceil((metres - reach) / pair_reach) + 1;
  return int(std::min(even, odd));
}

double StepProgress::midpointCost(double metres, int action) const {
  const double head_start = action >= 0 && std::size_t(action) < head_starts.size()
                                ? head_starts[std::size_t(action)]
                                : *std::max_element(head_starts.begin(), head_starts.end());
  const double left = metres - head_start;
  if (!(left > 0)) return 0;
  const double k = std::ceil(left / (stride_max + stride_slack));
  return k * step_cost + stride_rate * std::max(0.0, left - k * stride_slack);
}

double StepProgress::obliqueRate(double angle) const {
  const double bin = 2 * std::numbers::pi / kAngleBins;
  const int i = int(std::lround(maps::wrapAngle(angle) / bin));
  return oblique[std::size_t(((i % kAngleBins) + kAngleBins) % kAngleBins)];
}

double StepProgress::headingCost(double angle, double metres) const {
  const double off = std::abs(maps::wrapAngle(angle));
  const double turn = turn_rate * std::max(0.0, off - yaw_slack);
  const double sideways = (obliqueRate(angle) - pair_rate) * std::max(0.0, metres - reach);
  return std::max(0.0, std::min(turn, sideways));
}

Heuristic::Heuristic(const maps::TimedMap& map, const Goal& goal, const StepProgress& progress, const TerrainLimits& limits,
                     const HeuristicOptions& options)
    : goal_(goal), progress_(progress), options_(options) {
  if (options.kind != HeuristicKind::Dijkstra) return;
  const maps::GridMap& terrain = map.terrain();
  const maps::GridGeometry& fine = terrain.geometry();
  const int k = std::max(1, int(std::lround(options.cell / fine.resolution)));
  grid_ = {fine.resolution * k, fine.origin, (fine.rows + k - 1) / k, (fine.cols + k - 1) / k};
  // Per coarse cell: blocked if most of it is too tall to step over; its length
  // factor is keepout_factor if most of it is keep-out, else 1; its level is its
  // highest ground that is not keep-out.
  const auto& height = terrain.layer(maps::kHeight);
  const auto& occupancy = terrain.layer(maps::kOccupancy);
  const float floor_height = map.at(0).heightAt(goal.position);
  Eigen::MatrixXf factor(grid_.rows, grid_.cols), level = Eigen::MatrixXf::Zero(grid_.rows, grid_.cols);
  for (int r = 0; r < grid_.rows; ++r)
    for (int c = 0; c < grid_.cols; ++c) {
      int cells = 0, tall = 0, keepout = 0;
      float ground = -kInfinity;
      for (int fr = r * k; fr < std::min(fine.rows, (r + 1) * k); ++fr)
        for (int fc = c * k; fc < std::min(fine.cols, (c + 1) * k); ++fc) {
          ++cells;
          const bool out = occupancy(fr, fc) > 0.5f;
          keepout += out;
          tall += out && height(fr, fc) - (std::isfinite(floor_height) ? floor_height : 0.0f) > limits.leg_clearance;
          if (!out) ground = std::max(ground, height(fr, fc));
        }
      factor(r, c) = 2 * tall > cells ? kInfinity : 2 * keepout > cells ? float(options.keepout_factor) : 1.0f;
      if (std::isfinite(ground)) level(r, c) = ground;
    }
  // Dijkstra from every cell within the goal's tolerance, 8-connected.
  // The goal region's cells, on the goal's own level (not the floor behind a stair's top).
  const maps::Cell goal_cell = grid_.cellOf(goal.position);
  const float goal_level = grid_.inside(goal_cell) ? level(goal_cell.row, goal_cell.col) : 0.0f;
  for (int r = 0; r < grid_.rows; ++r)
    for (int c = 0; c < grid_.cols; ++c)
      if ((grid_.centre({r, c}) - goal.position).norm() <= goal.tolerance + grid_.resolution * 0.71 &&
          std::abs(level(r, c) - goal_level) <= 0.02f)
        goal_cells_.push_back(r * grid_.cols + c);
  if (goal_cells_.empty() && grid_.inside(goal_cell))  // a goal region smaller than one cell: start from its cell
    goal_cells_.push_back(goal_cell.row * grid_.cols + goal_cell.col);
  factor_ = std::move(factor);
  level_ = std::move(level);
  limits_ = limits;
  std::vector<int> next;  // the cell a path moves on to
  distance_ = dijkstra(factor_, &next);

  // The path's direction from each cell: towards the cell `lookahead` further along
  // it (8-connected moves alone would give only eight headings).
  direction_.setConstant(grid_.rows, grid_.cols, std::numeric_limits<float>::quiet_NaN());
  const int hops = std::max(1, int(std::lround(options.lookahead / grid_.resolution)));
  for (int i = 0; i < grid_.rows * grid_.cols; ++i) {
    int ahead = i;
    for (int h = 0; h < hops && next[std::size_t(ahead)] >= 0; ++h) ahead = next[std::size_t(ahead)];
    if (ahead == i) continue;
    const Eigen::Vector2d d = grid_.centre({ahead / grid_.cols, ahead % grid_.cols}) - grid_.centre({i / grid_.cols, i % grid_.cols});
    direction_(i / grid_.cols, i % grid_.cols) = float(std::atan2(d.y(), d.x()));
  }
}

Eigen::MatrixXf Heuristic::dijkstra(const Eigen::MatrixXf& rate, std::vector<int>* next) const {
  Eigen::MatrixXf cost = Eigen::MatrixXf::Constant(grid_.rows, grid_.cols, kInfinity);
  if (next) next->assign(std::size_t(grid_.rows) * std::size_t(grid_.cols), -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (int index : goal_cells_) {
    cost(index / grid_.cols, index % grid_.cols) = 0;
    open.push({0.0f, index});
  }
  const float step = float(grid_.resolution), diagonal = float(grid_.resolution * std::sqrt(2.0));
  while (!open.empty()) {
    const auto [d, index] = open.top();
    open.pop();
    const int r = index / grid_.cols, c = index % grid_.cols;
    if (d > cost(r, c)) continue;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const int nr = r + dr, nc = c + dc;
        if ((dr == 0 && dc == 0) || nr < 0 || nc < 0 || nr >= grid_.rows || nc >= grid_.cols) continue;
        if (!std::isfinite(factor_(r, c)) || !std::isfinite(factor_(nr, nc))) continue;
        // The robot walks from (nr, nc) towards the goal through (r, c).
        const float climb = level_(r, c) - level_(nr, nc);
        if (climb > limits_.step_up || -climb > limits_.step_down) continue;
        const float nd = d + (rate(r, c) + rate(nr, nc)) / 2 * (dr != 0 && dc != 0 ? diagonal : step);
        if (nd < cost(nr, nc)) {
          cost(nr, nc) = nd, open.push({nd, nr * grid_.cols + nc});
          if (next) (*next)[std::size_t(nr * grid_.cols + nc)] = index;
        }
      }
  }
  return cost;
}

void Heuristic::addTermBounds(const TermBounds& bounds) {
  if (options_.kind != HeuristicKind::Dijkstra) return;
  if (bounds.per_cell.rows() != grid_.rows || bounds.per_cell.cols() != grid_.cols || !(bounds.torso_advance > 0))
    throw std::invalid_argument("Heuristic::addTermBounds: bounds off the heuristic's grid");
  // The least bound within one torso advance of each cell, then per metre.
  const int reach = int(std::ceil(bounds.torso_advance / grid_.resolution));
  Eigen::MatrixXf rate(grid_.rows, grid_.cols);
  for (int r = 0; r < grid_.rows; ++r)
    for (int c = 0; c < grid_.cols; ++c) {
      float least = kInfinity;
      for (int rr = std::max(0, r - reach); rr <= std::min(grid_.rows - 1, r + reach); ++rr)
        for (int cc = std::max(0, c - reach); cc <= std::min(grid_.cols - 1, c + reach); ++cc)
          least = std::min(least, std::max(0.0f, bounds.per_cell(rr, cc)));
      rate(r, c) = std::isfinite(least) ? least / float(bounds.torso_advance) : 0.0f;
    }
  // Apart: the terms' least cost-to-go, added to the step costs' estimate (the two
  // minima may lie on different routes; their sum still bounds any one route).
  Eigen::MatrixXf added = dijkstra(rate, nullptr);
  term_cost_ = term_cost_.size() ? Eigen::MatrixXf(term_cost_ + added) : added;
  // Together: one route paying both, the step costs at pair_rate per metre (less one
  // step's reach, which pair_rate does not bound). This is what steers the search
  // around a costly region with a gap in it, where the terms' own minimum is 0.
  term_rate_ = term_rate_.size() ? Eigen::MatrixXf(term_rate_ + rate) : rate;
  combined_ = dijkstra(factor_ * float(progress_.pair_rate) + term_rate_, nullptr);
}

double Heuristic::termCost(const Eigen::Vector2d& foot) const {
  if (term_cost_.size() == 0) return 0;
  double metres;
  const maps::Cell c = lookup(foot, metres);
  if (!grid_.inside(c)) return 0;
  const double cost = term_cost_(c.row, c.col);
  return std::isfinite(cost) ? cost : 0;  // unreachable cells are the distance's to refuse
}

double Heuristic::withTerms(const Eigen::Vector2d& foot, double steps_estimate) const {
  if (term_cost_.size() == 0) return steps_estimate;
  double metres;
  const maps::Cell c = lookup(foot, metres);
  if (!grid_.inside(c)) return steps_estimate;
  const double together = double(combined_(c.row, c.col)) - progress_.pair_rate * progress_.reach;
  return std::max(steps_estimate + termCost(foot), std::isfinite(together) ? together : 0.0);
}

maps::Cell Heuristic::lookup(const Eigen::Vector2d& foot, double& metres) const {
  metres = std::numeric_limits<double>::infinity();
  const maps::Cell c = grid_.cellOf(foot);
  if (!grid_.inside(c)) return c;
  metres = distance_(c.row, c.col);
  if (std::isfinite(metres)) return c;
  // A foothold beside a wall may fall in a coarse cell the wall blocks: go by its
  // free neighbours then.
  maps::Cell best = c;
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      const maps::Cell n{c.row + dr, c.col + dc};
      if (!grid_.inside(n)) continue;
      const double via = distance_(n.row, n.col) + grid_.resolution * std::numbers::sqrt2;
      if (via < metres) metres = via, best = n;
    }
  return best;
}

double Heuristic::distance(const Eigen::Vector2d& foot) const {
  const double straight = std::max(0.0, (foot - goal_.position).norm() - goal_.tolerance);
  if (options_.kind == HeuristicKind::Euclidean) return straight;
  double grid;
  lookup(foot, grid);
  // The grid measures from cell centres; never report less than the straight line.
  return std::max(straight, grid);
}

double Heuristic::operator()(const Foothold& foot) const {
  const Eigen::Vector2d at = foot.pose.position();
  if (options_.kind == HeuristicKind::Euclidean || !options_.heading) return withTerms(at, progress_.cost(distance(at)));
  double grid;
  const maps::Cell c = lookup(at, grid);
  if (!std::isfinite(grid)) return grid;
  const double metres = std::max(grid, std::max(0.0, (at - goal_.position).norm() - goal_.tolerance));
  const float heading = direction_(c.row, c.col);
  const double turn = std::isnan(heading) ? 0.0 : progress_.headingCost(foot.pose.yaw - heading, metres);
  return withTerms(at, progress_.cost(metres) + turn);
}

}  // namespace sensable::planners
