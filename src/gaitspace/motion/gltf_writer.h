// glTF 2.0 writer (issue 17): one skeleton and any number of its clips as a binary .glb that
// game engines and DCC tools import (Unity, Unreal, Godot, three.js, Blender).
//
// What is written (glTF's conventions: metres, Y up, right-handed; quaternions x, y, z, w):
//  - a node per joint and end site, named as in the skeleton, its rest translation the joint's
//    OFFSET and its rest rotation the identity (the BVH rest pose), under one root node
//    "gaitspace" whose rotation turns the clip's source frame into Y up (identity for Y-up
//    sources, -90 deg about X for Z-up ones: the same frame WorldFromSource makes Z up);
//  - a skinned mesh "bones": a thin four-sided spindle along every bone (joint to child),
//    bound rigidly to the joint it leaves, with the inverse bind matrices of the rest pose, so
//    that importers that build armatures from skins see the whole skeleton;
//  - an animation per clip, named: per joint, its rotation at every frame (LINEAR, sign-
//    continuous) and, for joints with position channels, its translation; input times k dt.
// Joint positions an importer computes equal WorldFromSource(kY)^-1 X_WS FK to float precision.
#pragma once

#include <span>
#include <string>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/clip.h"
#include "gaitspace/motion/conventions.h"
#include "gaitspace/motion/skeleton.h"

namespace gaitspace::motion {

struct GltfAnimation {
  std::string name;          // unique among the file's animations, non-empty
  const Clip* clip = nullptr;  // frames of the skeleton's channels (metres, radians), >= 1 frame
};

// The .glb bytes. Errors: no animation, an unnamed or repeated name, a clip of another channel
// count, a non-finite value.
Expected<std::string> FormatGltf(const Skeleton& skeleton, UpAxis source_up, std::span<const GltfAnimation> animations);

// Writes atomically (temporary file, then rename).
Status WriteGltfFile(const std::string& path, const Skeleton& skeleton, UpAxis source_up,
                     std::span<const GltfAnimation> animations);

}  // namespace gaitspace::motion
