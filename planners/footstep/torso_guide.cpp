#include "planners/footstep/torso_guide.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

namespace sensable::planners {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr float kLevelTolerance = 0.02f;             // metres: ground this close is one level
constexpr double kClimbAngle = 30 * std::numbers::pi / 180;  // how far off facing a step the torso may climb it

}  // namespace

double TorsoMotion::advanceAt(double angle) const {
  const double bin = 2 * std::numbers::pi / kAngleBins;
  const int i = int(std::lround(maps::wrapAngle(angle) / bin));
  return advance[std::size_t(((i % kAngleBins) + kAngleBins) % kAngleBins)];
}

TorsoGuide::TorsoGuide(const Heuristic& base, const Goal& goal, const StepProgress& progress, const TorsoMotion& motion,
                       const TerrainLimits& limits, const CostTerms& terms, const maps::GridMap& terrain, const TorsoGuideOptions& options)
    : bins_(std::max(4, options.heading_bins)) {
  const maps::GridGeometry& fine = terrain.geometry();
  const Eigen::Vector2d extent = fine.extentMax() - fine.origin;
  grid_ = {options.cell, fine.origin, int(std::ceil(extent.y() / options.cell)), int(std::ceil(extent.x() / options.cell))};
  const int cells = grid_.rows * grid_.cols;
  const double bin_angle = 2 * std::numbers::pi / bins_;

  // Per cell: reachable, its ground, the heading-free bounds; per (cell, bin): what a
  // step leaving the torso there costs.
  std::vector<char> open_cell(std::size_t(cells), 0);
  std::vector<float> level(std::size_t(cells), 0.0f);
  Eigen::MatrixXf bounds = Eigen::MatrixXf::Zero(grid_.rows, grid_.cols);
  for (const auto& term : terms)
    if (auto b = term->torsoCostBounds(grid_, terrain)) bounds += *b;
  std::vector<float> view(std::size_t(cells) * std::size_t(bins_), 0.0f);
  for (int r = 0; r < grid_.rows; ++r)
    for (int c = 0; c < grid_.cols; ++c) {
      const Eigen::Vector2d at = grid_.centre({r, c});
      const int i = r * grid_.cols + c;
      open_cell[std::size_t(i)] = std::isfinite(base.distance(at));
      level[std::size_t(i)] = terrain.at(maps::kHeight, at).value_or(0.0f);
      if (!open_cell[std::size_t(i)]) continue;
      for (int b = 0; b < bins_; ++b) {
        double v = bounds(r, c);
        for (const auto& term : terms)
          if (const auto pose_cost = term->torsoPoseCost({at.x(), at.y(), b * bin_angle}, level[std::size_t(i)])) v += *pose_cost;
        view[std::size_t(index(r, c, b))] = float(v);
      }
    }

  // Where the torso may turn in place: level ground all round, a foot's length out
  // (a 30 cm tread leaves no room to turn on it).
  const int room = int(std::ceil(options.turn_room / grid_.resolution));
  std::vector<char> turn_ok(std::size_t(cells), 0);
  for (int r = 0; r < grid_.rows; ++r)
    for (int c = 0; c < grid_.cols; ++c) {
      bool level_round = true;
      for (int rr = std::max(0, r - room); level_round && rr <= std::min(grid_.rows - 1, r + room); ++rr)
        for (int cc = std::max(0, c - room); cc <= std::min(grid_.cols - 1, c + room); ++cc)
          if (std::abs(level[std::size_t(rr * grid_.cols + cc)] - level[std::size_t(r * grid_.cols + c)]) > kLevelTolerance) {
            level_round = false;
            break;
          }
      turn_ok[std::size_t(r * grid_.cols + c)] = level_round;
    }

  // Backward Dijkstra from the goal region at every heading.
  cost_.assign(std::size_t(cells) * std::size_t(bins_), kInfinity);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int r = 0; r < grid_.rows; ++r)
    for (int c = 0; c < grid_.cols; ++c) {
      const Eigen::Vector2d at = grid_.centre({r, c});
      if (!open_cell[std::size_t(r * grid_.cols + c)] || (at - goal.position).norm() > goal.tolerance + grid_.resolution * 0.71) continue;
      for (int b = 0; b < bins_; ++b) cost_[std::size_t(index(r, c, b))] = 0, queue.push({0.0f, index(r, c, b)});
    }
  const float turn_steps = float(bin_angle / std::max(1e-3, motion.max_turn));
  const float turn_cost = float(motion.turn_rate * bin_angle);
  while (!queue.empty()) {
    // Not a structured binding: clang 14 will not capture one in the lambda below.
    const float g = queue.top().first;
    const int id = queue.top().second;
    queue.pop();
    if (g > cost_[std::size_t(id)]) continue;
    const int b = id % bins_, cell = id / bins_, r = cell / grid_.cols, c = cell % grid_.cols;
    auto relax = [&](int from, float add) {
      const float ng = g + add;
      if (ng < cost_[std::size_t(from)]) cost_[std::size_t(from)] = ng, queue.push({ng, from});
    };
    // Turning in place into this heading, from either neighbour bin.
    if (turn_ok[std::size_t(cell)])
      for (int db : {-1, 1}) relax(index(r, c, (b + db + bins_) % bins_), turn_cost + turn_steps * view[std::size_t(id)]);
    // Walking into this cell with this heading, from a neighbour.
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const int pr = r - dr, pc = c - dc;
        if ((dr == 0 && dc == 0) || pr < 0 || pc < 0 || pr >= grid_.rows || pc >= grid_.cols) continue;
        const int from_cell = pr * grid_.cols + pc;
        if (!open_cell[std::size_t(from_cell)]) continue;
        const float climb = level[std::size_t(cell)] - level[std::size_t(from_cell)];
        if (climb > limits.step_up || -climb > limits.step_down) continue;
        const double metres = grid_.resolution * std::hypot(dr, dc);
        const double angle = std::atan2(dr, dc) - b * bin_angle;
        // Steps up and down are taken facing them: a sole across a tread's edge finds
        // no flat foothold.
        if (std::abs(climb) > kLevelTolerance && std::abs(maps::wrapAngle(angle)) > kClimbAngle) continue;
        const double steps = metres / std::max(1e-3, motion.advanceAt(angle));
        relax(from_cell * bins_ + b, float(metres * progress.obliqueRate(angle) + steps * view[std::size_t(id)]));
      }
  }
  for (float g : cost_)
    if (std::isfinite(g)) worst_ = std::max(worst_, double(g));
}

TorsoGuide::~TorsoGuide() = default;

double TorsoGuide::operator()(const maps::Pose2& torso) const {
  const maps::Cell c = grid_.cellOf(torso.position());
  if (!grid_.inside(c)) return 0;
  const double bin_angle = 2 * std::numbers::pi / bins_;
  const double at = maps::wrapAngle(torso.yaw) / bin_angle;
  const int lo = int(std::floor(at)), hi = lo + 1;
  // The cheaper of the two nearest headings.
  const float a = cost_[std::size_t(index(c.row, c.col, ((lo % bins_) + bins_) % bins_))];
  const float b = cost_[std::size_t(index(c.row, c.col, ((hi % bins_) + bins_) % bins_))];
  const float best = std::min(a, b);
  return std::isfinite(best) ? best : worst_;
}

}  // namespace sensable::planners
