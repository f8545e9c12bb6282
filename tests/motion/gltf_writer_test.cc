// gltf_writer.h: bad input first; then the .glb read back as an importer reads it (GLB chunks,
// the JSON's nodes, skin and accessors, the binary buffer), its animation evaluated down the
// node hierarchy, giving the joint positions of gaitspace's own FK in the glTF frame, for a
// Z-up clip (the walker) and a Y-up one (a shared take).
#include "gaitspace/motion/gltf_writer.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/motion.h"
#include "test_paths.h"
#include "walks.h"

namespace gaitspace::motion {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

std::uint32_t U32(const std::string& s, size_t at) {
  std::uint32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

// A .glb taken apart: its JSON and its binary chunk.
struct Glb {
  json doc;
  std::string bin;

  // Accessor i's floats (tightly packed, as the writer writes them).
  std::vector<float> Floats(int i) const {
    const json& a = doc["accessors"][i];
    const json& v = doc["bufferViews"][a["bufferView"].get<int>()];
    EXPECT_EQ(a["componentType"], 5126);
    std::vector<float> out(v["byteLength"].get<size_t>() / 4);
    std::memcpy(out.data(), bin.data() + v["byteOffset"].get<size_t>(), out.size() * 4);
    return out;
  }
};

Glb Parse(const std::string& glb) {
  Glb g;
  EXPECT_EQ(U32(glb, 0), 0x46546C67u);  // "glTF"
  EXPECT_EQ(U32(glb, 4), 2u);
  EXPECT_EQ(U32(glb, 8), glb.size());
  const std::uint32_t json_length = U32(glb, 12);
  EXPECT_EQ(U32(glb, 16), 0x4E4F534Au);  // JSON
  EXPECT_EQ(json_length % 4, 0u);
  g.doc = json::parse(glb.substr(20, json_length));
  const size_t bin_at = 20 + json_length;
  EXPECT_EQ(U32(glb, bin_at + 4), 0x004E4942u);  // BIN
  g.bin = glb.substr(bin_at + 8, U32(glb, bin_at));
  EXPECT_LE(g.doc["buffers"][0]["byteLength"].get<size_t>(), g.bin.size());
  return g;
}

// Joint positions an importer computes at frame f of animation a: each node's local transform
// (the animated translation and rotation, else the node's own) composed from the scene root.
std::vector<Eigen::Vector3d> Pose(const Glb& g, int a, int f) {
  const json& nodes = g.doc["nodes"];
  const size_t n = nodes.size();
  std::vector<Eigen::Vector3d> t(n, Eigen::Vector3d::Zero());
  std::vector<Eigen::Quaterniond> r(n, Eigen::Quaterniond::Identity());
  for (size_t i = 0; i < n; ++i) {
    if (nodes[i].contains("translation")) {
      const json& v = nodes[i]["translation"];
      t[i] = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    }
    if (nodes[i].contains("rotation")) {
      const json& q = nodes[i]["rotation"];
      r[i] = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
    }
  }
  const json& anim = g.doc["animations"][a];
  for (const json& c : anim["channels"]) {
    const json& sampler = anim["samplers"][c["sampler"].get<int>()];
    const std::vector<float> v = g.Floats(sampler["output"].get<int>());
    const size_t node = c["target"]["node"].get<size_t>();
    if (c["target"]["path"] == "rotation") {
      r[node] = Eigen::Quaterniond(v[4 * f + 3], v[4 * f], v[4 * f + 1], v[4 * f + 2]);
    } else {
      t[node] = Eigen::Vector3d(v[3 * f], v[3 * f + 1], v[3 * f + 2]);
    }
  }
  std::vector<Eigen::Isometry3d> X(n, Eigen::Isometry3d::Identity());
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i) {
    if (!nodes[i].contains("children")) continue;
    for (const json& c : nodes[i]["children"]) parent[c.get<size_t>()] = static_cast<int>(i);
  }
  std::vector<Eigen::Vector3d> p(n);
  for (size_t i = 0; i < n; ++i) {  // parents come first: the root, then joints in depth-first order
    EXPECT_LT(parent[i], static_cast<int>(i));
    const Eigen::Isometry3d local = Eigen::Translation3d(t[i]) * r[i];
    X[i] = parent[i] < 0 ? local : X[static_cast<size_t>(parent[i])] * local;
    p[i] = X[i].translation();
  }
  return p;
}

// Writes `m` and checks every joint of every 7th frame against FK in the glTF frame.
void ExpectImportedPosesAreFk(const Motion& m) {
  const GltfAnimation anim{"walk", &m.clip};
  Expected<std::string> glb = FormatGltf(m.skeleton, m.source.up, {&anim, 1});
  ASSERT_TRUE(glb.ok()) << glb.error();
  const Glb g = Parse(*glb);
  const int n = m.skeleton.num_joints();
  ASSERT_EQ(g.doc["nodes"].size(), static_cast<size_t>(n + 2));  // the root, the joints, the mesh
  EXPECT_EQ(g.doc["skins"][0]["joints"].size(), static_cast<size_t>(n));
  EXPECT_EQ(g.doc["animations"][0]["name"], "walk");
  const json& times = g.doc["accessors"][g.doc["animations"][0]["samplers"][0]["input"].get<int>()];
  EXPECT_EQ(times["count"], m.clip.num_frames);
  EXPECT_FLOAT_EQ(times["max"][0].get<float>(), static_cast<float>((m.clip.num_frames - 1) * m.clip.frame_time));
  const Eigen::Isometry3d X_GS = WorldFromSource(UpAxis::kY).inverse() * WorldFromSource(m.source.up);
  double worst = 0;
  for (int f = 0; f < m.clip.num_frames; f += 7) {
    Eigen::Matrix3Xd p_GJ;
    ComputeWorldPositions(m.skeleton, m.clip.frame(f), X_GS, &p_GJ);
    const std::vector<Eigen::Vector3d> p = Pose(g, 0, f);
    for (int j = 0; j < n; ++j) worst = std::max(worst, (p[static_cast<size_t>(1 + j)] - p_GJ.col(j)).norm());
  }
  std::printf("[ measured ] glTF joints vs FK: worst %.3g m over %d joints\n", worst, n);
  EXPECT_LT(worst, 1e-5);  // float storage, metre-sized bodies
  // Y up: the highest joint (the head's end) is up the glTF Y axis at frame 0.
  Eigen::Matrix3Xd p0;
  ComputeWorldPositions(m.skeleton, m.clip.frame(0), X_GS, &p0);
  EXPECT_GT(p0.row(1).maxCoeff() - p0.row(1).minCoeff(), 1.0);
}

TEST(GltfWriterTest, BadInputIsRefused) {
  const Motion m = testing::Walk(WalkStyle{}, 1, 30);
  Clip nan = m.clip;
  nan.values[5] = std::nan("");
  Clip narrow = m.clip;
  narrow.num_channels -= 1;
  auto error = [&](std::vector<GltfAnimation> a) {
    Expected<std::string> g = FormatGltf(m.skeleton, m.source.up, a);
    return g.ok() ? std::string("ok") : g.error();
  };
  EXPECT_THAT(error({}), HasSubstr("no animation"));
  EXPECT_THAT(error({{"a", &m.clip}, {"a", &m.clip}}), HasSubstr("unique ('a')"));
  EXPECT_THAT(error({{"", &m.clip}}), HasSubstr("non-empty"));
  EXPECT_THAT(error({{"a", &narrow}}), HasSubstr("not a clip of this skeleton"));
  EXPECT_THAT(error({{"a", &nan}}), HasSubstr("non-finite"));
  EXPECT_EQ(error({{"a", &m.clip}, {"b", &m.clip}}), "ok");
  EXPECT_FALSE(WriteGltfFile("/nonexistent/dir/x.glb", m.skeleton, m.source.up, std::vector<GltfAnimation>{{"a", &m.clip}}).ok());
}

TEST(GltfWriterTest, TheWalkerImportsAsItsForwardKinematics) {
  ExpectImportedPosesAreFk(testing::Walk(WalkStyle{}, 2, 30));
}

TEST(GltfWriterTest, ASharedTakeImportsAsItsForwardKinematics) {
  Expected<Motion> m = ReadMotion(testing::SharedDataDir() + "/bandai-namco-walk/dataset-2_walk_normal_001.bvh");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->source.up, UpAxis::kY);
  ExpectImportedPosesAreFk(*m);
}

TEST(GltfWriterTest, EveryAnimationSharesTheSkeletonAndTheBytesAreDeterministic) {
  const Motion a = testing::Walk(WalkStyle{}, 1, 30), b = testing::Walk(*WalkStyleByName("tired"), 1, 30);
  const std::vector<GltfAnimation> two = {{"normal", &a.clip}, {"tired", &b.clip}};
  Expected<std::string> g1 = FormatGltf(a.skeleton, a.source.up, two), g2 = FormatGltf(a.skeleton, a.source.up, two);
  ASSERT_TRUE(g1.ok() && g2.ok());
  EXPECT_EQ(*g1, *g2);
  const Glb g = Parse(*g1);
  ASSERT_EQ(g.doc["animations"].size(), 2u);
  EXPECT_EQ(g.doc["animations"][1]["name"], "tired");
  // Unit quaternions, as the validator requires of rotation outputs.
  for (const json& s : g.doc["animations"][1]["samplers"]) {
    const json& acc = g.doc["accessors"][s["output"].get<int>()];
    if (acc["type"] != "VEC4") continue;
    const std::vector<float> q = g.Floats(s["output"].get<int>());
    for (size_t i = 0; i < q.size(); i += 4) {
      EXPECT_NEAR(std::sqrt(q[i] * q[i] + q[i + 1] * q[i + 1] + q[i + 2] * q[i + 2] + q[i + 3] * q[i + 3]), 1.0, 1e-6);
    }
  }
}

}  // namespace
}  // namespace gaitspace::motion
