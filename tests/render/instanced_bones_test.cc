// instanced_bones.h on an offscreen context (Mesa llvmpipe, EGL): the view-projection matrix
// is the one MuJoCo's renderer draws with (read back from its fixed-function state), a bone at
// the point the camera looks at lands in the middle of the image in its colour, and a bone
// under the floor is hidden by MuJoCo's depth (the bones are depth-tested against the scene).
#include "gaitspace/render/instanced_bones.h"

#include <cstdio>
#include <vector>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <gtest/gtest.h>

#include "controllers/subject.h"
#include "gaitspace/render/offscreen_context.h"
#include "gaitspace/render/scene_renderer.h"
#include "gaitspace/render/walk_scene.h"
#include "test_paths.h"

namespace gaitspace::render {
namespace {

class InstancedBonesTest : public ::testing::Test {
 protected:
  static constexpr int kWidth = 320, kHeight = 240;
  void SetUp() override {
    Expected<std::unique_ptr<OffscreenContext>> gl = OffscreenContext::Create();
    ASSERT_TRUE(gl.ok()) << gl.error();
    gl_ = std::move(gl).value();
    Expected<controllers::Subject> s = controllers::Subject::Load(testing::SourceDir() + "/data/walk_normal.bvh", {});
    ASSERT_TRUE(s.ok()) << s.error();
    subject_.emplace(std::move(s).value());
    display_ = MakeDisplayModel(subject_->model(), kWidth, kHeight);
    ASSERT_TRUE(display_);
    scene_ = std::make_unique<WalkScene>(display_.get());
    renderer_ = std::make_unique<SceneRenderer>(display_.get(), true);
    data_.reset(mj_makeData(display_.get()));
    mj_forward(display_.get(), data_.get());
    // The humanoid out of view: only the floor is drawn.
    data_->qpos[0] = 100;
    mj_forward(display_.get(), data_.get());
    const Figure figure{data_.get(), false, false};
    scene_->Update(display_.get(), subject_->humanoid(), std::span(&figure, 1), OverlayOptions{false, false, false, false},
                   look_at_);
    renderer_->Render(viewport_, *scene_);
  }
  mjvGLCamera Camera() { return mjv_averageCamera(scene_->scene()->camera, scene_->scene()->camera + 1); }
  // RGB of pixel (x, y), y from the bottom.
  std::array<int, 3> Pixel(const std::vector<unsigned char>& rgb, int x, int y) const {
    const size_t k = 3 * (static_cast<size_t>(y) * kWidth + static_cast<size_t>(x));
    return {rgb[k], rgb[k + 1], rgb[k + 2]};
  }

  std::unique_ptr<OffscreenContext> gl_;
  std::optional<controllers::Subject> subject_;
  physics::MjModelPtr display_;
  std::unique_ptr<WalkScene> scene_;
  std::unique_ptr<SceneRenderer> renderer_;
  physics::MjDataPtr data_;
  const mjrRect viewport_{0, 0, kWidth, kHeight};
  const Eigen::Vector3d look_at_{0.0, 0.0, 0.9};
};

TEST_F(InstancedBonesTest, ViewProjectionIsTheMatrixMuJoCoDrawsWith) {
  Eigen::Matrix4f projection, modelview;
  glGetFloatv(GL_PROJECTION_MATRIX, projection.data());
  glGetFloatv(GL_MODELVIEW_MATRIX, modelview.data());
  const Eigen::Matrix4f ours = InstancedBones::ViewProjection(Camera(), static_cast<double>(kWidth) / kHeight);
  const Eigen::Matrix4f theirs = projection * modelview;
  std::printf("[ bones    ] |ours - mjr_render's| = %.3g (of |mjr_render's| = %.3g)\n", (ours - theirs).norm(),
              theirs.norm());
  EXPECT_LT((ours - theirs).norm(), 1e-4f * theirs.norm());
}

TEST_F(InstancedBonesTest, BonesAreDrawnWhereTheCameraLooksAndHiddenUnderTheFloor) {
  Expected<std::unique_ptr<InstancedBones>> bones = InstancedBones::Create();
  ASSERT_TRUE(bones.ok()) << bones.error();
  std::vector<unsigned char> before;
  renderer_->ReadPixels(viewport_, &before);
  glEnable(GL_BLEND);  // state Draw must put back
  glViewport(1, 2, 30, 40);
  // A red bone through the look-at point, across the view; a green one 0.3 m under the floor.
  std::vector<BoneInstance> list(2);
  const float x = static_cast<float>(look_at_.x()), z = static_cast<float>(look_at_.z());
  list[0] = {{x - 0.5f, 0.0f, z}, 0.08f, {x + 0.5f, 0.0f, z}, 0.0f, {1.0f, 0.0f, 0.0f, 1.0f}};
  const float under = static_cast<float>(subject_->humanoid().floor_height_m) - 0.3f;
  list[1] = {{x - 3.0f, 1.5f, under}, 0.2f, {x + 3.0f, 1.5f, under}, 0.0f, {0.0f, 1.0f, 0.0f, 1.0f}};
  (*bones)->Draw(Camera(), viewport_, list);
  std::vector<unsigned char> after;
  renderer_->ReadPixels(viewport_, &after);
  const std::array<int, 3> centre = Pixel(after, kWidth / 2, kHeight / 2);
  EXPECT_GT(centre[0], 100) << "centre " << centre[0] << " " << centre[1] << " " << centre[2];
  EXPECT_LT(centre[1], 30);
  EXPECT_LT(centre[2], 30);
  int greener = 0, changed = 0;
  for (int py = 0; py < kHeight; ++py) {
    for (int px = 0; px < kWidth; ++px) {
      const std::array<int, 3> a = Pixel(before, px, py), b = Pixel(after, px, py);
      changed += a != b;
      greener += b[1] > b[0] + 40 && b[1] > b[2] + 40;
    }
  }
  EXPECT_GT(changed, 200);  // the red bone, ~1 m across a 4 m wide view
  EXPECT_EQ(greener, 0) << "the bone under the floor shows through it";
  // The state MuJoCo's and ImGui's fixed-function drawing expect.
  GLint program = -1, vertex_array = -1, buffer = -1;
  glGetIntegerv(GL_CURRENT_PROGRAM, &program);
  glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vertex_array);
  glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &buffer);
  EXPECT_EQ(program, 0);
  EXPECT_EQ(vertex_array, 0);
  EXPECT_EQ(buffer, 0);
  GLint viewport[4];
  glGetIntegerv(GL_VIEWPORT, viewport);
  EXPECT_EQ(viewport[2], 30);
  EXPECT_EQ(glIsEnabled(GL_BLEND), GL_TRUE);
}

}  // namespace
}  // namespace gaitspace::render
