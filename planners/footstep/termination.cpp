#include "planners/footstep/termination.h"

#include <sstream>

#include "engine/core/error.h"

namespace sensable::planners {

void Termination::validate(const std::string& source) const {
  if (!(seconds > 0)) throw InputError(source, "termination", "the wall-clock budget must be positive seconds");
  if (expansions <= 0) throw InputError(source, "termination", "the expansion count must be positive");
  if (!usesClock() && expansions == kNoCount) throw InputError(source, "termination", "needs a wall-clock budget, an expansion count or both");
}

std::string Termination::describe() const {
  std::ostringstream out;
  if (usesClock()) out << seconds << " s of wall clock";
  if (expansions != kNoCount) out << (usesClock() ? " or " : "") << expansions << " expansions";
  return out.str();
}

}  // namespace sensable::planners
