// Is the plausible part of a 2-D weight grid one region, and does it hold the inputs' hull?
// (issue 5, "done when": the 2-D map shows one connected plausible region containing the convex
// hull of the inputs.)
//
// Cells are the grid points; two plausible cells are connected when they are neighbours in x or
// y (4-connectivity, so a diagonal touch does not join regions). A region contains a set of
// weight points when every grid point inside it is plausible and in that one region. On a grid
// over gaits A and B (every other weight 0) the inputs in the plane are A = (1, 0) and B =
// (0, 1), their hull the segment between them; with the average (0, 0), the starting point of
// every blend, the triangle. Both are reported: grid points with |s + t - 1| <= eps and s, t in
// [0, 1], and those with s, t >= 0, s + t <= 1.
#pragma once

#include <string>
#include <vector>

#include "experiments/results_csv.h"

namespace gaitspace::experiments {

struct HullCheck {
  int points = 0;       // grid points in the hull
  int plausible = 0;    // of those
  bool in_one_region = false;  // every one plausible and all in the same region
};

struct RegionReport {
  int cells = 0, plausible = 0;
  int regions = 0;              // 4-connected regions of plausible cells
  std::vector<int> region_sizes;  // descending
  HullCheck segment;            // A-B
  HullCheck triangle;           // average, A, B
};

// Rows of a grid over columns a and b (others 0; other rows are ignored). Errors: no grid rows.
Expected<RegionReport> AnalyseGridRegion(const ResultsCsvContents& csv, int a, int b);

}  // namespace gaitspace::experiments
