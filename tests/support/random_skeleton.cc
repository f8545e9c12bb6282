#include "random_skeleton.h"

#include <cassert>

namespace gaitspace::testing {

motion::BvhDocument RandomDocument(const RandomDocumentOptions& o) {
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  using motion::Channel;
  auto rot = [](int axis) { return static_cast<Channel>(static_cast<int>(Channel::kXrotation) + axis); };
  auto pos = [](int axis) { return static_cast<Channel>(static_cast<int>(Channel::kXposition) + axis); };

  // Random tree in depth-first order: each joint's parent is one of the open chain's joints.
  std::vector<motion::Joint> joints;
  std::vector<int> chain;
  std::vector<bool> has_child;
  // Pops the chain's last joint; a joint left without children gets an End Site, every third
  // one of zero length.
  auto close_leaf = [&] {
    const int leaf = chain.back();
    chain.pop_back();
    if (has_child[static_cast<size_t>(leaf)]) return;
    motion::Joint site;
    site.end_site = true;
    site.parent = leaf;
    site.name = joints[static_cast<size_t>(leaf)].name + "_End";
    if (leaf % 3 != 0) site.offset = o.length_scale * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    joints.push_back(site);
    has_child.push_back(false);
    has_child[static_cast<size_t>(leaf)] = true;
  };
  for (int i = 0; i < o.joints; ++i) {
    motion::Joint j;
    j.name = "joint" + std::to_string(i);
    if (i == 0) {
      j.parent = -1;
    } else {
      const size_t keep = 1 + std::uniform_int_distribution<size_t>(0, chain.size() - 1)(rng);
      // Close the chain above the chosen parent (adding end sites to finished leaves).
      while (chain.size() > keep) close_leaf();
      j.parent = chain.back();
    }
    j.offset = o.length_scale * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    if (i == 0 || o.six_channel_joints) {
      for (int a = 0; a < 3; ++a) j.channels.push_back(pos(a));
    }
    for (int a : o.order) j.channels.push_back(rot(a));
    if (j.parent >= 0) has_child[static_cast<size_t>(j.parent)] = true;
    chain.push_back(static_cast<int>(joints.size()));
    joints.push_back(j);
    has_child.push_back(false);
  }
  while (!chain.empty()) close_leaf();
  Expected<motion::Skeleton> sk = motion::Skeleton::Create(std::move(joints));
  assert(sk.ok());
  motion::BvhDocument doc;
  doc.skeleton = std::move(sk).value();
  doc.clip.frame_time = o.frame_time;
  doc.clip.num_frames = o.frames;
  doc.clip.num_channels = doc.skeleton.num_channels();
  doc.clip.values.resize(static_cast<size_t>(o.frames) * static_cast<size_t>(doc.clip.num_channels));
  for (const motion::Joint& j : doc.skeleton.joints()) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      for (int f = 0; f < o.frames; ++f) {
        doc.clip.at(f, j.first_channel + static_cast<int>(k)) =
            motion::IsRotation(j.channels[k]) ? 180.0 * unit(rng) : o.length_scale * unit(rng);
      }
    }
  }
  return doc;
}

}  // namespace gaitspace::testing
