// BvhDocument: a BVH file's content exactly as written in it: lengths in the file's own unit,
// angles in degrees, axes as the file has them. Normalize() (motion.h) turns it into a Motion
// in SI units and gaitspace's world frame; Denormalize() turns it back.
#pragma once

#include "gaitspace/motion/clip.h"
#include "gaitspace/motion/skeleton.h"

namespace gaitspace::motion {

struct BvhDocument {
  Skeleton skeleton;
  Clip clip;  // clip.num_channels == skeleton.num_channels()
};

}  // namespace gaitspace::motion
