#include "experiments/point_result.h"

namespace gaitspace::experiments {

std::string_view PointVerdictName(PointVerdict verdict) {
  switch (verdict) {
    case PointVerdict::kPlausible: return physics::VerdictName(physics::VerdictKind::kPlausible);
    case PointVerdict::kImplausible: return physics::VerdictName(physics::VerdictKind::kImplausible);
    case PointVerdict::kUnstable: return physics::VerdictName(physics::VerdictKind::kUnstable);
    case PointVerdict::kError: return "error";
  }
  return "?";
}

std::optional<PointVerdict> ParsePointVerdict(std::string_view name) {
  for (PointVerdict v : {PointVerdict::kPlausible, PointVerdict::kImplausible, PointVerdict::kUnstable,
                         PointVerdict::kError}) {
    if (PointVerdictName(v) == name) return v;
  }
  return std::nullopt;
}

PointVerdict ToPointVerdict(physics::VerdictKind kind) {
  switch (kind) {
    case physics::VerdictKind::kPlausible: return PointVerdict::kPlausible;
    case physics::VerdictKind::kImplausible: return PointVerdict::kImplausible;
    case physics::VerdictKind::kUnstable: return PointVerdict::kUnstable;
  }
  return PointVerdict::kError;
}

}  // namespace gaitspace::experiments
