#include "engine/perception/blobs.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "engine/core/error.h"
#include "engine/maps/planar.h"

namespace sensable::perception {
namespace {

// Union-find over provisional labels, with path halving.
int findRoot(std::vector<int>& parent, int a) {
  while (parent[std::size_t(a)] != a) a = parent[std::size_t(a)] = parent[std::size_t(parent[std::size_t(a)])];
  return a;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = findRoot(parent, a), b = findRoot(parent, b);
  if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);  // the earlier label wins: raster order survives
}

}  // namespace

std::vector<Blob> findBlobs(const MaskView& mask, std::uint8_t bits, int min_area, std::vector<int>* labels_out) {
  if (!mask.data || mask.width <= 0 || mask.height <= 0 || mask.stride < std::size_t(mask.width))
    throw InputError("blobs", "mask", "is empty or its stride is shorter than a row");
  const int w = mask.width, h = mask.height;
  // Runs of set pixels, row by row: markers cover little of the floor, so the work is
  // the scan (eight pixels at a time over empty floor) and the runs, not the pixels.
  struct Run {
    int y, x0, x1, label;
  };
  std::vector<Run> runs;
  std::vector<int> row_start(std::size_t(h) + 1, 0);
  std::uint64_t broadcast = 0;
  for (int i = 0; i < 8; ++i) broadcast |= std::uint64_t(bits) << (8 * i);
  for (int y = 0; y < h; ++y) {
    row_start[std::size_t(y)] = int(runs.size());
    const std::uint8_t* row = mask.data + std::size_t(y) * mask.stride;
    int x = 0;
    while (x < w) {
      if (x + 8 <= w) {
        std::uint64_t eight;
        std::memcpy(&eight, row + x, 8);
        if (!(eight & broadcast)) {
          x += 8;
          continue;
        }
      }
      if (!(row[x] & bits)) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < w && (row[x] & bits)) ++x;
      runs.push_back({y, x0, x - 1, int(runs.size())});
    }
  }
  row_start[std::size_t(h)] = int(runs.size());
  // Union runs that touch a run of the row above, diagonals included (8-connected).
  std::vector<int> parent(runs.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (int y = 1; y < h; ++y) {
    int above = row_start[std::size_t(y) - 1];
    const int above_end = row_start[std::size_t(y)];
    for (int r = row_start[std::size_t(y)]; r < row_start[std::size_t(y) + 1]; ++r) {
      const Run& run = runs[std::size_t(r)];
      while (above < above_end && runs[std::size_t(above)].x1 < run.x0 - 1) ++above;
      for (int a = above; a < above_end && runs[std::size_t(a)].x0 <= run.x1 + 1; ++a) unite(parent, r, a);
    }
  }
  // Final labels in order of first appearance, and moments summed in closed form per run.
  struct Sums {
    double m00 = 0, m10 = 0, m01 = 0, m20 = 0, m11 = 0, m02 = 0;
    int left = 1 << 30, top = 1 << 30, right = -1, bottom = -1;
    std::vector<Eigen::Vector2d> corners;  // of each run's end pixels: the hull's candidates
  };
  std::vector<Sums> sums;
  std::vector<int> final_label(runs.size(), 0);
  const auto squares = [](double k) { return k * (k + 1) * (2 * k + 1) / 6; };  // 0^2 + ... + k^2
  for (Run& run : runs) {
    const int root = findRoot(parent, run.label);
    if (!final_label[std::size_t(root)]) {
      sums.emplace_back();
      final_label[std::size_t(root)] = int(sums.size());
    }
    run.label = final_label[std::size_t(root)];
    Sums& s = sums[std::size_t(run.label - 1)];
    const double n = run.x1 - run.x0 + 1, sx = n * (run.x0 + run.x1) / 2, y = run.y;
    s.m00 += n, s.m10 += sx, s.m01 += n * y;
    s.m20 += squares(run.x1) - squares(run.x0 - 1), s.m11 += sx * y, s.m02 += n * y * y;
    s.left = std::min(s.left, run.x0), s.right = std::max(s.right, run.x1);
    s.top = std::min(s.top, run.y), s.bottom = std::max(s.bottom, run.y);
    const double x0 = run.x0 - 0.5, x1 = run.x1 + 0.5;
    s.corners.insert(s.corners.end(), {{x0, y - 0.5}, {x0, y + 0.5}, {x1, y - 0.5}, {x1, y + 0.5}});
  }
  std::vector<Blob> blobs;
  std::vector<int> kept(sums.size() + 1, 0);
  for (std::size_t i = 0; i < sums.size(); ++i) {
    Sums& s = sums[i];
    if (s.m00 < min_area) continue;
    Blob b;
    b.label = int(i) + 1;
    b.area = int(s.m00);
    b.left = s.left, b.top = s.top, b.width = s.right - s.left + 1, b.height = s.bottom - s.top + 1;
    b.centroid = {s.m10 / s.m00, s.m01 / s.m00};
    b.mu20 = s.m20 - s.m10 * b.centroid.x();
    b.mu11 = s.m11 - s.m10 * b.centroid.y();
    b.mu02 = s.m02 - s.m01 * b.centroid.y();
    const double a = b.mu20 / s.m00, c = b.mu02 / s.m00, bb = b.mu11 / s.m00;
    b.orientation = 0.5 * std::atan2(2 * bb, a - c);
    const double spread = std::sqrt(4 * bb * bb + (a - c) * (a - c));
    b.major = std::sqrt(2 * (a + c + spread));  // semi-axes of the ellipse with the same moments
    b.minor = std::sqrt(std::max(0.0, 2 * (a + c - spread)));
    b.hull = maps::convexHull(std::move(sums[i].corners));
    kept[i + 1] = b.label;
    blobs.push_back(b);
  }
  if (labels_out) {
    labels_out->assign(std::size_t(w) * std::size_t(h), 0);
    for (const Run& run : runs)
      std::fill_n(labels_out->begin() + std::ptrdiff_t(std::size_t(run.y) * std::size_t(w) + std::size_t(run.x0)),
                  run.x1 - run.x0 + 1, kept[std::size_t(run.label)]);
  }
  return blobs;
}

}  // namespace sensable::perception
