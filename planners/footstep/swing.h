#pragma once
// The swing leg between two footholds (thesis §6.10): four knots (lift-off, straight
// up to the clearance height, across at that height, down onto the landing) joined
// by a monotone cubic Hermite spline per coordinate over chord length. Monotone
// (Fritsch-Carlson) tangents never overshoot, so the sole stays within the knots'
// box: it is at the clearance height wherever it is not above a foothold.
#include <Eigen/Core>

#include <vector>

namespace sensable::planners {

std::vector<Eigen::Vector3d> swingKnots(const Eigen::Vector3d& lift_off, const Eigen::Vector3d& landing, double apex);
// The point at s in [0, 1] along the spline through `knots` (chord-length parameter).
Eigen::Vector3d swingPoint(const std::vector<Eigen::Vector3d>& knots, double s);
// How much of the sole's turn is done at s: the sole turns as it moves across at the
// apex, not while it lifts or lowers, so it never sweeps beside a foothold near the
// ground.
double swingTurn(const std::vector<Eigen::Vector3d>& knots, double s);

}  // namespace sensable::planners
