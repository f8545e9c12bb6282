#include "gaitspace/render/instanced_bones.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

namespace gaitspace::render {

namespace {

constexpr int kSides = 8;

// Unit prism along z in [0, 1], radius 1 at z = 0 (scaled per instance); the vertex shader
// tapers it. Per vertex: position (3), normal (3).
std::vector<float> PrismMesh() {
  std::vector<float> v;
  auto push = [&](float x, float y, float z, float nx, float ny, float nz) {
    for (float f : {x, y, z, nx, ny, nz}) v.push_back(f);
  };
  for (int i = 0; i < kSides; ++i) {
    const float a0 = 2.0f * std::numbers::pi_v<float> * static_cast<float>(i) / kSides;
    const float a1 = 2.0f * std::numbers::pi_v<float> * static_cast<float>(i + 1) / kSides;
    const float c0 = std::cos(a0), s0 = std::sin(a0), c1 = std::cos(a1), s1 = std::sin(a1);
    // Side: two triangles, normals radial.
    push(c0, s0, 0, c0, s0, 0);
    push(c1, s1, 0, c1, s1, 0);
    push(c1, s1, 1, c1, s1, 0);
    push(c0, s0, 0, c0, s0, 0);
    push(c1, s1, 1, c1, s1, 0);
    push(c0, s0, 1, c0, s0, 0);
    // Caps.
    push(0, 0, 0, 0, 0, -1);
    push(c1, s1, 0, 0, 0, -1);
    push(c0, s0, 0, 0, 0, -1);
    push(0, 0, 1, 0, 0, 1);
    push(c0, s0, 1, 0, 0, 1);
    push(c1, s1, 1, 0, 0, 1);
  }
  return v;
}

constexpr const char* kVertexShader = R"(#version 330
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 a_radius;
layout(location = 3) in vec4 b_unused;
layout(location = 4) in vec4 colour;
uniform mat4 view_projection;
out vec3 world_normal;
out vec4 bone_colour;
void main() {
  vec3 axis = b_unused.xyz - a_radius.xyz;
  float len = length(axis);
  vec3 z = len > 1e-6 ? axis / len : vec3(0.0, 0.0, 1.0);
  vec3 helper = abs(z.z) < 0.9 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
  vec3 x = normalize(cross(helper, z));
  vec3 y = cross(z, x);
  float r = a_radius.w * mix(1.0, 0.7, position.z);  // kTipScale
  vec3 world = a_radius.xyz + (x * position.x + y * position.y) * r + z * (position.z * len);
  world_normal = x * normal.x + y * normal.y + z * normal.z;
  bone_colour = colour;
  gl_Position = view_projection * vec4(world, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 330
in vec3 world_normal;
in vec4 bone_colour;
out vec4 fragment;
void main() {
  vec3 n = normalize(world_normal);
  float light = 0.35 + 0.5 * max(dot(n, normalize(vec3(0.3, -0.4, 0.85))), 0.0) + 0.15 * max(n.z, 0.0);
  fragment = vec4(bone_colour.rgb * light, bone_colour.a);
}
)";

Expected<GLuint> Compile(GLenum kind, const char* source, const char* what) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return shader;
  char log[1024] = {0};
  glGetShaderInfoLog(shader, sizeof log, nullptr, log);
  glDeleteShader(shader);
  std::string message = log;
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  for (char& c : message) c = c == '\n' ? ' ' : c;
  return Error{std::string("instanced bones: the ") + what + " shader does not compile: " + message};
}

}  // namespace

Eigen::Matrix4f InstancedBones::ViewProjection(const mjvGLCamera& camera, double aspect) {
  const float n = camera.frustum_near, f = camera.frustum_far;
  const float b = camera.frustum_bottom, t = camera.frustum_top;
  const float half_width = 0.5f * static_cast<float>(aspect) * (t - b);
  const float l = camera.frustum_center - half_width, r = camera.frustum_center + half_width;
  Eigen::Matrix4f projection = Eigen::Matrix4f::Zero();  // glFrustum
  projection(0, 0) = 2 * n / (r - l);
  projection(0, 2) = (r + l) / (r - l);
  projection(1, 1) = 2 * n / (t - b);
  projection(1, 2) = (t + b) / (t - b);
  projection(2, 2) = -(f + n) / (f - n);
  projection(2, 3) = -2 * f * n / (f - n);
  projection(3, 2) = -1;
  const Eigen::Vector3f pos(camera.pos[0], camera.pos[1], camera.pos[2]);
  const Eigen::Vector3f forward = Eigen::Vector3f(camera.forward[0], camera.forward[1], camera.forward[2]).normalized();
  const Eigen::Vector3f side = forward.cross(Eigen::Vector3f(camera.up[0], camera.up[1], camera.up[2])).normalized();
  const Eigen::Vector3f up = side.cross(forward);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();  // gluLookAt(pos, pos + forward, up)
  view.block<1, 3>(0, 0) = side.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = -forward.transpose();
  view.block<3, 1>(0, 3) = -view.block<3, 3>(0, 0) * pos;
  return projection * view;
}

Expected<std::unique_ptr<InstancedBones>> InstancedBones::Create() {
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (version == nullptr) return Error{"instanced bones: no current OpenGL context"};
  int major = 0, minor = 0;
  if (std::sscanf(version, "%d.%d", &major, &minor) != 2 || major * 10 + minor < 33) {
    return Error{std::string("instanced bones: need OpenGL 3.3, the context has ") + version};
  }
  Expected<GLuint> vs = Compile(GL_VERTEX_SHADER, kVertexShader, "vertex");
  if (!vs) return std::move(vs).take_error();
  Expected<GLuint> fs = Compile(GL_FRAGMENT_SHADER, kFragmentShader, "fragment");
  if (!fs) {
    glDeleteShader(*vs);
    return std::move(fs).take_error();
  }
  std::unique_ptr<InstancedBones> out(new InstancedBones);
  out->program_ = glCreateProgram();
  glAttachShader(out->program_, *vs);
  glAttachShader(out->program_, *fs);
  glLinkProgram(out->program_);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint linked = GL_FALSE;
  glGetProgramiv(out->program_, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) {
    char log[1024] = {0};
    glGetProgramInfoLog(out->program_, sizeof log, nullptr, log);
    return Error{std::string("instanced bones: the shaders do not link: ") + log};
  }
  out->view_projection_location_ = glGetUniformLocation(out->program_, "view_projection");

  const std::vector<float> mesh = PrismMesh();
  out->mesh_vertices_ = static_cast<int>(mesh.size() / 6);
  glGenVertexArrays(1, &out->vertex_array_);
  glBindVertexArray(out->vertex_array_);
  glGenBuffers(1, &out->mesh_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, out->mesh_buffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.size() * sizeof(float)), mesh.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glGenBuffers(1, &out->instance_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, out->instance_buffer_);
  for (GLuint k = 0; k < 3; ++k) {
    glEnableVertexAttribArray(2 + k);
    glVertexAttribPointer(2 + k, 4, GL_FLOAT, GL_FALSE, sizeof(BoneInstance), reinterpret_cast<void*>(16 * k));
    glVertexAttribDivisor(2 + k, 1);
  }
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  return out;
}

InstancedBones::~InstancedBones() {
  if (instance_buffer_) glDeleteBuffers(1, &instance_buffer_);
  if (mesh_buffer_) glDeleteBuffers(1, &mesh_buffer_);
  if (vertex_array_) glDeleteVertexArrays(1, &vertex_array_);
  if (program_) glDeleteProgram(program_);
}

void InstancedBones::Draw(const mjvGLCamera& camera, const mjrRect& viewport, std::span<const BoneInstance> bones) {
  if (bones.empty() || viewport.width <= 0 || viewport.height <= 0) return;
  static_assert(sizeof(BoneInstance) == 48);
  // The state changed here, put back after (MuJoCo's overlays and ImGui draw next).
  GLint old_viewport[4], old_depth_func = GL_LESS;
  GLboolean old_depth_mask = GL_TRUE;
  glGetIntegerv(GL_VIEWPORT, old_viewport);
  glGetIntegerv(GL_DEPTH_FUNC, &old_depth_func);
  glGetBooleanv(GL_DEPTH_WRITEMASK, &old_depth_mask);
  const GLboolean old_depth_test = glIsEnabled(GL_DEPTH_TEST), old_cull = glIsEnabled(GL_CULL_FACE);
  const GLboolean old_blend = glIsEnabled(GL_BLEND);
  glViewport(viewport.left, viewport.bottom, viewport.width, viewport.height);
  glUseProgram(program_);
  const Eigen::Matrix4f vp = ViewProjection(camera, static_cast<double>(viewport.width) / viewport.height);
  glUniformMatrix4fv(view_projection_location_, 1, GL_FALSE, vp.data());  // column-major, as Eigen's
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, instance_buffer_);
  const size_t bytes = bones.size() * sizeof(BoneInstance);
  if (bones.size() > instance_capacity_) {
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), bones.data(), GL_STREAM_DRAW);
    instance_capacity_ = bones.size();
  } else {
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), bones.data());
  }
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDrawArraysInstanced(GL_TRIANGLES, 0, mesh_vertices_, static_cast<GLsizei>(bones.size()));
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindVertexArray(0);
  glUseProgram(0);
  glViewport(old_viewport[0], old_viewport[1], old_viewport[2], old_viewport[3]);
  glDepthFunc(static_cast<GLenum>(old_depth_func));
  glDepthMask(old_depth_mask);
  auto set = [](GLenum cap, GLboolean on) { on ? glEnable(cap) : glDisable(cap); };
  set(GL_DEPTH_TEST, old_depth_test);
  set(GL_CULL_FACE, old_cull);
  set(GL_BLEND, old_blend);
}

}  // namespace gaitspace::render
