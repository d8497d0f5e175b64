#include "planners/perception/view_terms.h"

namespace sensable::planners {

std::optional<ViewTerm> viewTermNamed(const std::string& name) {
  if (name == "visibility") return ViewTerm::Visibility;
  if (name == "occlusion") return ViewTerm::Occlusion;
  if (name == "covariance") return ViewTerm::Covariance;
  return std::nullopt;
}

const char* name(ViewTerm term) {
  switch (term) {
    case ViewTerm::Visibility: return "visibility";
    case ViewTerm::Occlusion: return "occlusion";
    case ViewTerm::Covariance: return "covariance";
  }
  return "?";
}

}  // namespace sensable::planners
