// Where tests find their inputs. The shared real clips are required: a missing folder fails
// the tests that need it (never skips them).
#pragma once

#include <string>
#include <vector>

namespace gaitspace::testing {

// Folder of the shared Bandai Namco walk clips (../shared/data/bandai-namco-walk).
std::string SharedClipsDir();
// Every *.bvh in SharedClipsDir(), sorted; empty if the folder is missing.
std::vector<std::string> SharedClipPaths();
// ../shared/data: its three folders (bandai-namco-walk, bandai-namco-walk-dataset-1, cmu-142).
std::string SharedDataDir();
// Every *.bvh in `dir`, sorted; empty if the folder is missing.
std::vector<std::string> BvhFilesIn(const std::string& dir);
// The repository root.
std::string SourceDir();
// A fresh temporary directory for this test process.
std::string TempDir();

}  // namespace gaitspace::testing
