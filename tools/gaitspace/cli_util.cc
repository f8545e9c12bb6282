#include "cli_util.h"

namespace gaitspace::cli {

void ConventionFlags::Add(CLI::App* app, const std::string& what) {
  app->add_option("--units", units, "Length unit of the " + what + ": m, cm, mm, inch, cmu (default: detect)")
      ->check(CLI::IsMember({"m", "cm", "mm", "inch", "in", "cmu"}, CLI::ignore_case));
  app->add_option("--up", up, "Up axis of the " + what + ": y or z (default: detect)")
      ->check(CLI::IsMember({"y", "z"}, CLI::ignore_case));
}

bool ConventionFlags::ToOptions(motion::ConventionOptions* options, std::string* error) const {
  if (!units.empty()) {
    motion::LengthUnit u;
    if (!motion::ParseLengthUnit(units, &u)) {
      *error = "--units: unknown unit '" + units + "'";
      return false;
    }
    options->unit = u;
  }
  if (!up.empty()) {
    motion::UpAxis a;
    if (!motion::ParseUpAxis(up, &a)) {
      *error = "--up: unknown axis '" + up + "'";
      return false;
    }
    options->up = a;
  }
  return true;
}

}  // namespace gaitspace::cli
