#include "gaitspace/render/scene_renderer.h"

namespace gaitspace::render {

SceneRenderer::SceneRenderer(const mjModel* m, bool offscreen) : offscreen_(offscreen) {
  mjr_defaultContext(&context_);
  mjr_makeContext(m, &context_, mjFONTSCALE_150);
  mjr_setBuffer(offscreen ? mjFB_OFFSCREEN : mjFB_WINDOW, &context_);
}

SceneRenderer::~SceneRenderer() { mjr_freeContext(&context_); }

void SceneRenderer::Render(const mjrRect& viewport, WalkScene& scene) {
  mjr_setBuffer(offscreen_ ? mjFB_OFFSCREEN : mjFB_WINDOW, &context_);
  mjr_render(viewport, scene.scene(), &context_);
}

void SceneRenderer::Text(const mjrRect& viewport, const std::string& left, const std::string& right) {
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, left.c_str(), right.c_str(), &context_);
}

void SceneRenderer::ReadPixels(const mjrRect& viewport, std::vector<unsigned char>* rgb) {
  rgb->resize(static_cast<size_t>(3) * static_cast<size_t>(viewport.width) * static_cast<size_t>(viewport.height));
  mjr_readPixels(rgb->data(), nullptr, viewport, &context_);
}

}  // namespace gaitspace::render
