#include "gaitspace/motion/gltf_writer.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "gaitspace/base/text_file.h"
#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::motion {

namespace {

using nlohmann::json;

// glTF's enums.
constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr std::uint32_t kGlbMagic = 0x46546C67, kJsonChunk = 0x4E4F534A, kBinChunk = 0x004E4942;

// The binary buffer and the JSON's bufferViews and accessors, built side by side.
class Buffers {
 public:
  // A view of `data` (4-byte aligned) and an accessor over it; returns the accessor's index.
  template <typename T>
  int Add(const std::vector<T>& data, int component_type, const char* type, int count, int target = 0,
          const json& min = nullptr, const json& max = nullptr) {
    while (bin_.size() % 4 != 0) bin_.push_back('\0');
    json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", data.size() * sizeof(T)}};
    if (target) view["target"] = target;
    bin_.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
    views_.push_back(view);
    json accessor = {{"bufferView", views_.size() - 1}, {"componentType", component_type}, {"count", count}, {"type", type}};
    if (!min.is_null()) accessor["min"] = min, accessor["max"] = max;
    accessors_.push_back(accessor);
    return static_cast<int>(accessors_.size()) - 1;
  }
  const std::string& bin() const { return bin_; }
  json views() const { return views_; }
  json accessors() const { return accessors_; }

 private:
  std::string bin_;
  json views_ = json::array(), accessors_ = json::array();
};

// Per-component min and max of n-vectors stored flat, as the float values written.
std::pair<json, json> Bounds(const std::vector<float>& v, int n) {
  json lo = json::array(), hi = json::array();
  for (int c = 0; c < n; ++c) {
    float a = v[static_cast<size_t>(c)], b = a;
    for (size_t i = static_cast<size_t>(c); i < v.size(); i += static_cast<size_t>(n)) a = std::min(a, v[i]), b = std::max(b, v[i]);
    lo.push_back(static_cast<double>(a));
    hi.push_back(static_cast<double>(b));
  }
  return {lo, hi};
}

// The thin spindle along each bone (joint -> child) at rest, in the glTF frame, bound to the
// joint the bone leaves.
struct BoneMesh {
  std::vector<float> positions;           // (vertices x 3)
  std::vector<std::uint16_t> joints;      // (vertices x 4)
  std::vector<float> weights;             // (vertices x 4)
  std::vector<std::uint32_t> indices;     // (triangles x 3)
};

BoneMesh MakeBoneMesh(const Skeleton& s, const std::vector<Eigen::Isometry3d>& X_GJ) {
  BoneMesh mesh;
  for (int j = 0; j < s.num_joints(); ++j) {
    const int parent = s.joint(j).parent;
    if (parent < 0) continue;
    const Eigen::Vector3d a = X_GJ[static_cast<size_t>(parent)].translation(), b = X_GJ[static_cast<size_t>(j)].translation();
    const Eigen::Vector3d d = b - a;
    const double length = d.norm();
    if (length < 1e-6) continue;
    const Eigen::Vector3d axis = d / length;
    const Eigen::Vector3d u = axis.unitOrthogonal() * (0.08 * length), v = axis.cross(u);
    const Eigen::Vector3d ring = a + 0.2 * d;
    const Eigen::Vector3d points[6] = {a, b, ring + u, ring + v, ring - u, ring - v};
    const std::uint32_t first = static_cast<std::uint32_t>(mesh.positions.size() / 3);
    for (const Eigen::Vector3d& p : points) {
      for (int i = 0; i < 3; ++i) mesh.positions.push_back(static_cast<float>(p[i]));
      mesh.joints.insert(mesh.joints.end(), {static_cast<std::uint16_t>(parent), 0, 0, 0});
      mesh.weights.insert(mesh.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
    for (std::uint32_t k = 0; k < 4; ++k) {
      const std::uint32_t r0 = first + 2 + k, r1 = first + 2 + (k + 1) % 4;
      mesh.indices.insert(mesh.indices.end(), {first, r1, r0, first + 1, r0, r1});
    }
  }
  return mesh;
}

void AppendU32(std::string* out, std::uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);  // glTF is little-endian, as every machine this builds on
  out->append(b, 4);
}

}  // namespace

Expected<std::string> FormatGltf(const Skeleton& skeleton, UpAxis source_up, std::span<const GltfAnimation> animations) {
  if (animations.empty()) return Error{"glTF: no animation to write"};
  if (skeleton.num_joints() < 1 || skeleton.num_joints() >= 65535) return Error{"glTF: the skeleton has no joints or too many"};
  std::set<std::string> names;
  for (const GltfAnimation& a : animations) {
    if (a.name.empty() || !names.insert(a.name).second) return Error{"glTF: animation names must be non-empty and unique ('" + a.name + "')"};
    if (!a.clip || a.clip->num_channels != skeleton.num_channels() || a.clip->num_frames < 1 || !(a.clip->frame_time > 0)) {
      return Error{"glTF: animation '" + a.name + "' is not a clip of this skeleton"};
    }
    for (double v : a.clip->values) {
      if (!std::isfinite(v)) return Error{"glTF: animation '" + a.name + "' holds a non-finite value"};
    }
  }
  const int n = skeleton.num_joints();
  // The glTF frame G from the source frame S: Y up either way (see the header).
  const Eigen::Isometry3d X_GS = WorldFromSource(UpAxis::kY).inverse() * WorldFromSource(source_up);

  // Nodes: 0 the root, 1 + j joint j, n + 1 the mesh.
  json nodes = json::array();
  json root = {{"name", "gaitspace"}};
  const Eigen::Quaterniond q_GS(X_GS.rotation());
  if (!X_GS.rotation().isIdentity(1e-12)) root["rotation"] = {q_GS.x(), q_GS.y(), q_GS.z(), q_GS.w()};
  std::vector<json> children(static_cast<size_t>(n), json::array());
  json roots = json::array();
  for (int j = 0; j < n; ++j) {
    const int p = skeleton.joint(j).parent;
    (p < 0 ? roots : children[static_cast<size_t>(p)]).push_back(1 + j);
  }
  root["children"] = roots;
  nodes.push_back(root);
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joint(j);
    json node = {{"name", joint.name}};
    if (!joint.offset.isZero(0)) node["translation"] = {joint.offset.x(), joint.offset.y(), joint.offset.z()};
    if (!children[static_cast<size_t>(j)].empty()) node["children"] = children[static_cast<size_t>(j)];
    nodes.push_back(node);
  }

  // The rest pose (offsets, no rotation) in G: inverse bind matrices and the bone mesh.
  std::vector<Eigen::Isometry3d> X_GJ(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const int p = skeleton.joint(j).parent;
    X_GJ[static_cast<size_t>(j)] = (p < 0 ? X_GS : X_GJ[static_cast<size_t>(p)]) * Eigen::Translation3d(skeleton.joint(j).offset);
  }
  Buffers buffers;
  std::vector<float> ibm;
  for (int j = 0; j < n; ++j) {
    const Eigen::Matrix4d m = X_GJ[static_cast<size_t>(j)].inverse().matrix();
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) ibm.push_back(static_cast<float>(m(r, c)));  // column-major
    }
  }
  const int ibm_accessor = buffers.Add(ibm, kFloat, "MAT4", n);
  const BoneMesh mesh = MakeBoneMesh(skeleton, X_GJ);
  json meshes = json::array();
  json skin = {{"name", "skeleton"}, {"inverseBindMatrices", ibm_accessor}, {"skeleton", 0}, {"joints", json::array()}};
  for (int j = 0; j < n; ++j) skin["joints"].push_back(1 + j);
  json scene_nodes = json::array({0});
  if (!mesh.indices.empty()) {
    const int vertices = static_cast<int>(mesh.positions.size() / 3);
    const auto [lo, hi] = Bounds(mesh.positions, 3);
    const int pos = buffers.Add(mesh.positions, kFloat, "VEC3", vertices, kArrayBuffer, lo, hi);
    const int jnt = buffers.Add(mesh.joints, kUnsignedShort, "VEC4", vertices, kArrayBuffer);
    const int wgt = buffers.Add(mesh.weights, kFloat, "VEC4", vertices, kArrayBuffer);
    const int idx = buffers.Add(mesh.indices, kUnsignedInt, "SCALAR", static_cast<int>(mesh.indices.size()), kElementArrayBuffer);
    json primitive = json::object();
    primitive["attributes"] = {{"POSITION", pos}, {"JOINTS_0", jnt}, {"WEIGHTS_0", wgt}};
    primitive["indices"] = idx;
    json mesh_json = json::object();
    mesh_json["name"] = "bones";
    mesh_json["primitives"] = json::array({primitive});
    meshes.push_back(mesh_json);
    nodes.push_back({{"name", "bones"}, {"mesh", 0}, {"skin", 0}});
    scene_nodes.push_back(n + 1);
  }

  // One animation per clip: rotation of every joint with channels, translation where it has
  // position channels.
  json anims = json::array();
  for (const GltfAnimation& a : animations) {
    const Clip& clip = *a.clip;
    std::vector<float> times;
    for (int f = 0; f < clip.num_frames; ++f) times.push_back(static_cast<float>(f * clip.frame_time));
    const int input = buffers.Add(times, kFloat, "SCALAR", clip.num_frames, 0, json::array({static_cast<double>(times.front())}), json::array({static_cast<double>(times.back())}));
    json samplers = json::array(), channels = json::array();
    for (int j = 0; j < n; ++j) {
      const Joint& joint = skeleton.joint(j);
      if (joint.channels.empty()) continue;
      bool moves = false;
      for (Channel c : joint.channels) moves = moves || !IsRotation(c);
      std::vector<float> rotations, translations;
      Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
      for (int f = 0; f < clip.num_frames; ++f) {
        const Eigen::Isometry3d X = LocalTransform(joint, clip.frame(f));
        Eigen::Quaterniond q(X.rotation());
        q.normalize();
        if (q.dot(previous) < 0) q.coeffs() = -q.coeffs();  // sign-continuous for LINEAR
        previous = q;
        rotations.insert(rotations.end(), {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()),
                                           static_cast<float>(q.w())});
        for (int i = 0; i < 3 && moves; ++i) translations.push_back(static_cast<float>(X.translation()[i]));
      }
      auto channel = [&](const std::vector<float>& values, const char* type, const char* path) {
        samplers.push_back({{"input", input}, {"output", buffers.Add(values, kFloat, type, clip.num_frames)},
                            {"interpolation", "LINEAR"}});
        channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", 1 + j}, {"path", path}}}});
      };
      channel(rotations, "VEC4", "rotation");
      if (moves) channel(translations, "VEC3", "translation");
    }
    anims.push_back({{"name", a.name}, {"samplers", samplers}, {"channels", channels}});
  }

  json doc = json::object();
  doc["asset"] = {{"version", "2.0"}, {"generator", "gaitspace"}};
  doc["scene"] = 0;
  doc["scenes"] = json::array({json{{"name", "gaitspace"}, {"nodes", scene_nodes}}});
  doc["nodes"] = nodes;
  doc["skins"] = json::array({skin});
  doc["animations"] = anims;
  doc["buffers"] = json::array({json{{"byteLength", buffers.bin().size()}}});
  doc["bufferViews"] = buffers.views();
  doc["accessors"] = buffers.accessors();
  if (!meshes.empty()) doc["meshes"] = meshes;
  std::string text = doc.dump();
  while (text.size() % 4 != 0) text.push_back(' ');
  std::string bin = buffers.bin();
  while (bin.size() % 4 != 0) bin.push_back('\0');
  std::string glb;
  AppendU32(&glb, kGlbMagic);
  AppendU32(&glb, 2);
  AppendU32(&glb, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  AppendU32(&glb, static_cast<std::uint32_t>(text.size()));
  AppendU32(&glb, kJsonChunk);
  glb += text;
  AppendU32(&glb, static_cast<std::uint32_t>(bin.size()));
  AppendU32(&glb, kBinChunk);
  glb += bin;
  return glb;
}

Status WriteGltfFile(const std::string& path, const Skeleton& skeleton, UpAxis source_up,
                     std::span<const GltfAnimation> animations) {
  Expected<std::string> glb = FormatGltf(skeleton, source_up, animations);
  if (!glb) return Error{path + ": " + glb.error()};
  return base::WriteTextFile(path, *glb);
}

}  // namespace gaitspace::motion
