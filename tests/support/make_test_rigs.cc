// Writes the re-rigged walks (rerig.h) as BVH files for the CLI tests:
//   make_test_rigs DIR  ->  DIR/cmu_like_120fps.bvh, DIR/rig19_100fps.bvh
#include <iostream>

#include "gaitspace/motion/procedural_walker.h"
#include "rerig.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_test_rigs DIR\n";
    return 2;
  }
  using namespace gaitspace;
  const std::string dir = argv[1];
  motion::WalkOptions o;
  o.cycles = 5;
  o.fps = 120;
  const Status a = motion::WriteMotion(dir + "/cmu_like_120fps.bvh", testing::CmuLikeRig(*motion::SynthesizeWalk(o)));
  o.fps = 100;
  const Status b = motion::WriteMotion(dir + "/rig19_100fps.bvh", testing::NineteenJointRig(*motion::SynthesizeWalk(o)));
  if (!a.ok() || !b.ok()) {
    std::cerr << (a.ok() ? b.error() : a.error()) << "\n";
    return 2;
  }
  return 0;
}
