#pragma once
// When a footstep search ends, after OMPL's PlannerTerminationCondition: at a wall-clock
// budget, after a count of expanded states, or at whichever of the two comes first.
// A robot plans against the clock. Tests and simulations count expansions, so that
// what they plan does not depend on how busy the machine is.
#include <limits>
#include <string>

namespace sensable::planners {

struct Termination {
  static constexpr double kNoClock = std::numeric_limits<double>::infinity();
  static constexpr long kNoCount = std::numeric_limits<long>::max();

  double seconds = 0.5;         // wall clock from the call, heuristic included; kNoClock: none
  long expansions = 5'000'000;  // states expanded, over every anytime round; kNoCount: none

  static Termination wallClock(double seconds) { return {seconds, kNoCount}; }
  static Termination expansionCount(long expansions) { return {kNoClock, expansions}; }
  static Termination either(double seconds, long expansions) { return {seconds, expansions}; }

  bool usesClock() const { return seconds != kNoClock; }
  // Throws InputError naming `source` unless seconds is positive (finite or kNoClock),
  // expansions positive, and at least one of them bounded.
  void validate(const std::string& source) const;
  // "0.5 s of wall clock", "20000 expansions" or both: for plans' reasons.
  std::string describe() const;
};

}  // namespace sensable::planners
