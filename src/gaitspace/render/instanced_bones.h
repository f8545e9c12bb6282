// InstancedBones: draws thousands of bones (tapered eight-sided prisms, one per instance) in one
// instanced OpenGL call over a scene MuJoCo's renderer has drawn, with the same camera, so the
// bones are depth-tested against the floor and the humanoid. For crowds (crowd_walk.h): MuJoCo's
// mjr_render draws each geom with its own calls (~20 per walker), which a crowd of thousands
// cannot afford.
//
// Needs a current OpenGL >= 3.3 context (GLSL 3.30, instanced arrays) for its whole life: the
// viewer's GLFW window or OffscreenContext (Mesa llvmpipe offers 4.5 on Debian 12).
#pragma once

#include <memory>
#include <span>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "gaitspace/base/expected.h"

namespace gaitspace::render {

// One bone, 48 bytes as uploaded: from a (radius) to b (radius x kTipScale), world frame (m).
struct BoneInstance {
  float a[3] = {0, 0, 0};
  float radius = 0.03f;
  float b[3] = {0, 0, 0};
  float unused = 0.0f;
  float rgba[4] = {1, 1, 1, 1};
};

class InstancedBones {
 public:
  static constexpr float kTipScale = 0.7f;

  // Errors: no current context, OpenGL older than 3.3, a shader that does not compile or link
  // (the message holds the driver's log). Leaves no vertex array or buffer bound.
  static Expected<std::unique_ptr<InstancedBones>> Create();
  ~InstancedBones();
  InstancedBones(const InstancedBones&) = delete;
  InstancedBones& operator=(const InstancedBones&) = delete;

  // Draws `bones` into the bound framebuffer's `viewport` as `camera` sees them (the camera
  // mjr_render used: mjv_averageCamera of the scene's two), depth-tested. Leaves no program,
  // vertex array or buffer bound, as MuJoCo's and ImGui's fixed-function drawing expect, and puts
  // back the viewport, depth test, function and mask, face culling and blending it changes.
  void Draw(const mjvGLCamera& camera, const mjrRect& viewport, std::span<const BoneInstance> bones);

  // The projection x view matrix mjr_render sets for `camera` at this width / height: a frustum
  // centred at frustum_center whose width follows the aspect, looking along `forward`.
  static Eigen::Matrix4f ViewProjection(const mjvGLCamera& camera, double aspect);

 private:
  InstancedBones() = default;
  unsigned program_ = 0, vertex_array_ = 0, mesh_buffer_ = 0, instance_buffer_ = 0;
  int view_projection_location_ = -1;
  int mesh_vertices_ = 0;
  size_t instance_capacity_ = 0;  // bones the instance buffer holds
};

}  // namespace gaitspace::render
