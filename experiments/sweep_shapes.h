// The lines and grids a sweep's rows lie on, found from the weights alone (no summary needed),
// and where plausibility ends along each line (the report's limits table, html_report.h).
//
// Every curve and surface kind of the registry (weight_shape.h) is tried over every set of its
// number of gaits (ascending columns), and a row is on a shape when WeightShape::Locate places it:
//
//   lines (curves): at least `min_line_points` distinct t; a curve over two gaits (line A -> B)
//                   holds the same rows both ways and starts from the gait on more such curves
//                   (a limit search from O: O), else the first. Curves over fewer gaits come
//                   first (directions, then lines), then by kind and columns;
//   grids (surfaces): at least 3 distinct values of each parameter, filling at least half of
//                   their cross product (a line is not a grid).
//
// A `sweep --line/--direction/--grid` or `--limits` (from the average: directions; from a gait
// O: lines O -> G) thus comes back as what it swept. Halton samples lie on none.
//
// Along a line, each way from the origin (t > 0 "up", t < 0 "down") the limit is the last
// plausible t before the first implausible one, walking out from t = 0: the same bracket as
// the limit search's (limit_search.h) when the rows are its points.
#pragma once

#include <string>
#include <vector>

#include "experiments/results_csv.h"
#include "experiments/weight_shape.h"

namespace gaitspace::experiments {

enum class WayStatus {
  kLimit,                // plausible from the origin to last_plausible_t, implausible at first_implausible_t
  kPlausibleThroughout,  // every point this way is plausible (up to last_plausible_t)
  kImplausibleAtOrigin,  // the origin is implausible or not measured
  kNoPoints,             // nothing measured this way
};
const char* WayStatusName(WayStatus status);  // "limit", "plausible throughout", ...

struct WayLimit {
  WayStatus status = WayStatus::kNoPoints;
  double last_plausible_t = 0;     // signed t (kLimit, kPlausibleThroughout)
  double first_implausible_t = 0;  // signed t (kLimit)
  const PointResult* last_plausible = nullptr;     // its row (kLimit, kPlausibleThroughout)
  const PointResult* first_implausible = nullptr;  // its row (kLimit): reasons, key
  int points = 0;                  // rows this way (the origin not counted)
};

struct SweepLine {
  std::string name;     // "w_tired" (direction) or "normal -> tired": the shape's Labels().name
  WeightShape shape;    // a curve (dims 1): the plot's selection
  std::vector<const PointResult*> rows;  // by ascending t, one per t
  std::vector<double> t;                 // (rows.size())
  const PointResult* origin = nullptr;   // the row at t = 0, if measured
  WayLimit up, down;                     // t > 0, t < 0
};

struct SweepGrid {
  std::string name;     // "normal x tired"
  WeightShape shape;    // a surface (dims 2)
  int a = -1, b = -1;   // gait columns
  int points = 0;
};

struct SweepShapes {
  std::vector<SweepLine> lines;  // directions in column order, then one line per pair of gaits
  std::vector<SweepGrid> grids;  // by (A, B), A < B
};

// Lines with fewer than `min_line_points` distinct t are left out. The rows' pointers point
// into `csv`, which must outlive the result.
SweepShapes FindSweepShapes(const ResultsCsvContents& csv, int min_line_points = 3);

}  // namespace gaitspace::experiments
