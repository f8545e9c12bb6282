#include "panel.h"

#include <array>
#include <cstdio>

#include <imgui.h>

namespace gaitspace::viewer {

namespace {

// The metrics worth a glance (every metric is in the check's output).
constexpr std::array<const char*, 8> kMainMetrics = {
    "penetration_m",      "float_m",           "airborne_frac",           "skate_m_per_m", "id_residual_mean_bw",
    "id_residual_p95_bw", "id_loaded_slide_m_per_m", "id_torque_rms_nm_per_kg"};

// A titled separator (ImGui 1.86 has no SeparatorText).
void Section(const char* title) {
  ImGui::Separator();
  ImGui::TextDisabled("%s", title);
}

void WeightSliders(ViewerState& s) {
  if (s.gait_names.empty()) {
    ImGui::TextUnformatted("clip input: no weights");
    return;
  }
  for (size_t i = 0; i < s.gait_names.size(); ++i) {
    float w = static_cast<float>(s.weights[i]);
    if (ImGui::SliderFloat(s.gait_names[i].c_str(), &w, static_cast<float>(kWeightMin), static_cast<float>(kWeightMax),
                           "%.2f")) {
      s.weights[i] = w;
    }
    // Rebuild when the slider is let go (the reference and its feet clean-up take a moment).
    if (ImGui::IsItemDeactivatedAfterEdit()) s.weights_changed = true;
  }
  if (ImGui::Button("reset to average")) {
    for (double& w : s.weights) w = 0;
    s.weights_changed = true;
  }
  double sum = 0;
  for (double w : s.weights) sum += w;
  ImGui::SameLine();
  ImGui::Text("average weight %.2f", 1.0 - sum);
}

void Verdict(const PanelInfo& info) {
  if (!info.verdict) {
    ImGui::TextUnformatted(info.verdict_busy ? "checking..." : "no verdict yet");
    return;
  }
  const VerdictView& v = *info.verdict;
  if (!v.ok) {
    ImGui::TextWrapped("check failed: %s", v.error.c_str());
    return;
  }
  const ImVec4 colour = v.plausible ? ImVec4(0.3f, 0.9f, 0.3f, 1) : ImVec4(1.0f, 0.4f, 0.3f, 1);
  ImGui::TextColored(colour, "%s%s", v.verdict.c_str(),
                     info.verdict_busy || !info.verdict_current ? "  (updating...)" : "");
  for (const std::string& why : v.reasons) ImGui::BulletText("%s", why.c_str());
  if (ImGui::BeginTable("metrics", 2)) {
    for (const auto& [name, value] : v.metrics) {
      bool main = false;
      for (const char* m : kMainMetrics) main = main || name == m;
      if (!main) continue;
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(name.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%.4g", value);
    }
    ImGui::EndTable();
  }
}

}  // namespace

void DrawPanel(ViewerState& s, const PanelInfo& info) {
  if (!s.show_panel) return;
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(400, 600), ImGuiCond_FirstUseEver);
  ImGui::Begin("gaitspace", &s.show_panel);

  Section("weights");
  WeightSliders(s);

  Section("playback");
  if (ImGui::Button(s.playing ? "pause" : "play")) s.playing = !s.playing;
  ImGui::SameLine();
  if (ImGui::Button("step")) {
    s.playing = false;
    s.step_once = true;
  }
  ImGui::SameLine();
  ImGui::Text("t = %.2f s  (%.0f fps)", info.time_s, info.fps);
  float speed = static_cast<float>(s.speed);
  if (ImGui::SliderFloat("speed", &speed, 0.05f, 4.0f, "%.2fx", ImGuiSliderFlags_Logarithmic)) s.speed = speed;

  Section("mode");
  int mode = static_cast<int>(s.mode);
  ImGui::RadioButton("kinematic", &mode, 0);
  ImGui::BeginDisabled(!info.physics_available);
  ImGui::SameLine();
  ImGui::RadioButton("physics", &mode, 1);
  ImGui::SameLine();
  ImGui::RadioButton("side by side", &mode, 2);
  ImGui::EndDisabled();
  if (mode != static_cast<int>(s.mode)) {
    s.mode = static_cast<ViewMode>(mode);
    s.mode_changed = true;
  }
  if (s.mode != ViewMode::kKinematic) ImGui::TextWrapped("physics: %s", info.physics_status.c_str());
  if (!info.note.empty()) ImGui::TextWrapped("%s", info.note.c_str());

  Section("overlays");
  ImGui::Checkbox("CoM", &s.overlays.com);
  ImGui::SameLine();
  ImGui::Checkbox("support polygon", &s.overlays.support_polygon);
  ImGui::SameLine();
  ImGui::Checkbox("contact forces", &s.overlays.contact_forces);
  ImGui::SameLine();
  ImGui::Checkbox("ZMP", &s.overlays.zmp);

  if (!info.crowd.empty()) {
    Section("crowd");
    ImGui::TextWrapped("%s", info.crowd.c_str());
  }

  Section("verdict (gaitspace check)");
  Verdict(info);

  if (!s.gait_names.empty()) {
    Section("export");
    char path[512];
    std::snprintf(path, sizeof path, "%s", s.export_path.c_str());
    if (ImGui::InputText("##bvh", path, sizeof path)) s.export_path = path;
    ImGui::SameLine();
    if (ImGui::Button("export BVH")) s.export_requested = true;
  }
  if (!s.message.empty()) ImGui::TextWrapped("%s", s.message.c_str());
  ImGui::End();
}

}  // namespace gaitspace::viewer
