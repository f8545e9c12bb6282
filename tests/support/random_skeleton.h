// Test data generator: random BVH documents (tree, channel layouts, offsets, frames) for
// round-trip and property tests. Deterministic for a given seed.
#pragma once

#include <random>

#include "gaitspace/motion/bvh_document.h"
#include "gaitspace/motion/euler.h"

namespace gaitspace::testing {

struct RandomDocumentOptions {
  int joints = 20;                      // joints excluding end sites
  motion::EulerOrder order = {2, 0, 1};  // rotation order of every joint
  bool six_channel_joints = false;      // every joint gets position channels too
  int frames = 30;
  double frame_time = 1.0 / 30.0;
  double length_scale = 10.0;           // offsets and positions up to this size
  unsigned seed = 1;
};

// A document as read from a file: lengths in file units, angles in degrees. End sites are
// added under every leaf joint, every third one of zero length.
motion::BvhDocument RandomDocument(const RandomDocumentOptions& options);

}  // namespace gaitspace::testing
