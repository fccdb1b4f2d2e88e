// The viewer's panel (overlay.h).
#include "overlay.h"

#include <imgui.h>

#include <cstdio>
#include <string>

#include "camera_control.h"

namespace penumbra::viewer {

namespace {

// A combo over every value of a settings enum, from its table (penumbra/settings.h): a new
// value appears here without an edit.
template <SettingsEnum E> bool enumCombo(const char* label, E& value) {
    bool changed = false;
    const std::string current(toString(value));
    if (ImGui::BeginCombo(label, current.c_str())) {
        for (const NamedValue<E>& n : namedValues<E>()) {
            const std::string name(n.name);
            if (ImGui::Selectable(name.c_str(), n.value == value) && n.value != value) value = n.value, changed = true;
        }
        ImGui::EndCombo();
    }
    return changed;
}

bool sliderU32(const char* label, uint32_t& v, int lo, int hi) {
    int i = int(v);
    if (!ImGui::SliderInt(label, &i, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp)) return false;
    v = uint32_t(i);
    return true;
}

void features(const FeatureSet& f) {
    for (bool active : {true, false}) {
        ImGui::TextDisabled(active ? "simulated" : "skipped");
        for (const EffectDecision& e : f.effects) {
            if (e.active != active) continue;
            const std::string name(toString(e.effect));
            ImGui::BulletText("%s%s%s%s%s", name.c_str(), e.mode.empty() ? "" : " (", e.mode.c_str(),
                              e.mode.empty() ? "" : ")", e.forced ? " forced" : "");
            ImGui::Indent();
            ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
            ImGui::TextWrapped("%s", e.reason.c_str());
            ImGui::PopStyleColor();
            ImGui::Unindent();
        }
    }
}

} // namespace

OverlayActions drawOverlay(OverlayState& st) {
    OverlayActions act;
    RenderSettings& s = *st.settings;
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(340, 0), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.85f);
    ImGui::Begin("Penumbra");
    ImGui::PushItemWidth(-ImGui::GetFontSize() * 9.0f); // room for the labels

    ImGui::Text("%s", st.sceneName.c_str());
    ImGui::Text("%ux%u  %u spp accumulated", st.width, st.height, st.last ? st.last->spp : 0u);
    ImGui::Text("frame %.1f ms  render %.1f ms", st.frameMs, st.renderMs);
    if (!st.lastError.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", st.lastError.c_str());

    if (ImGui::CollapsingHeader("Rendering", ImGuiTreeNodeFlags_DefaultOpen)) {
        enumCombo("quality", s.quality);
        sliderU32("spp per frame", s.spp, 1, 64);
        sliderU32("max depth", s.maxDepth, 1, 16);
        enumCombo("light sampling", s.sampling);
        enumCombo("BRDF", s.brdf);
        enumCombo("normal strategy", s.normalStrategy);
        ImGui::Checkbox("energy compensation", &s.energyCompensation);
        enumCombo("debug view", s.debugView);
        if (!showsDebugView(s.quality, s.debugView)) { // the viewer renders it at a quality that shows it
            const std::string why = explainDebugViewQuality(s.debugView, s.quality) + "; shown in " +
                                    std::string(toString(qualityForDebugView(s.debugView, s.quality))) + " quality";
            ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
            ImGui::TextWrapped("%s", why.c_str());
            ImGui::PopStyleColor();
        }
    }
    if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::Checkbox("auto exposure", &st.adaptExposure);
        if (st.adaptExposure) {
            ImGui::SliderFloat("adapt (s)", &st.adaptSeconds, 0.05f, 5.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
            if (st.last && st.last->exposure.metered)
                ImGui::TextDisabled("metered %.2f EV (Lavg %.3g)", st.last->exposure.meteredEv,
                                    st.last->exposure.logAverage);
        }
        ImGui::BeginDisabled(st.adaptExposure); // the adaptation sets it
        ImGui::SliderFloat("exposure (EV)", &s.exposure, -16.0f, 16.0f, "%.2f");
        ImGui::EndDisabled();
        enumCombo("tone mapping", s.tonemap);
        enumCombo("output encoding", s.encoding);
        ImGui::TextDisabled("swapchain %s, %s", st.swapchainFormat.c_str(), st.presentMode.c_str());
        if (ImGui::Checkbox("vsync", &st.vsync)) act.vsyncChanged = true;
    }
    if (ImGui::CollapsingHeader("Depth of field", ImGuiTreeNodeFlags_DefaultOpen)) {
        Camera& lens = st.camera->lens();
        float aperture = s.apertureRadius.value_or(lens.apertureRadius);
        if (ImGui::SliderFloat("aperture (m)", &aperture, 0.0f, 0.5f, "%.3f", ImGuiSliderFlags_Logarithmic))
            s.apertureRadius = aperture;
        float focus = s.focusDistance.value_or(lens.focusDistance);
        if (ImGui::SliderFloat("focus (m)", &focus, 0.05f, 100.0f, "%.2f", ImGuiSliderFlags_Logarithmic))
            s.focusDistance = focus, s.focusAt.reset();
        int blades = int(s.apertureBlades);
        if (ImGui::SliderInt("blades", &blades, 0, 12)) s.apertureBlades = blades < 3 ? 0u : uint32_t(blades);
        enumCombo("method", s.depthOfField);
        ImGui::TextDisabled("ctrl+click: focus on the surface under the cursor");
    }
    if (st.hasEnvironment && ImGui::CollapsingHeader("Environment", ImGuiTreeNodeFlags_DefaultOpen)) {
        act.environmentChanged |=
            ImGui::SliderFloat("intensity", &st.envIntensity, 0.0f, 16.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
        act.environmentChanged |= ImGui::SliderFloat("rotation (deg)", &st.envRotation, -180.0f, 180.0f, "%.0f");
    }
    if (ImGui::CollapsingHeader("Camera")) {
        const bool fly = st.camera->mode() == CameraControl::Mode::Fly;
        ImGui::Text("%s (F toggles)",
                    fly ? "fly: WASD, E/Q, right-drag looks" : "orbit: drag, middle-drag pans, scroll");
        act.frameScene = ImGui::Button("frame the scene (Home)");
        ImGui::SameLine();
        act.screenshot = ImGui::Button("screenshot (F12)");
    }
    if (st.last && ImGui::CollapsingHeader("Timings (GPU)")) {
        for (const PassTiming& p : st.last->timings.passes)
            ImGui::Text("%-10s %8.2f ms  x%u", p.name.c_str(), p.gpuMs, p.count);
        ImGui::Text("%-10s %8.2f ms", "total", st.last->timings.gpuTotalMs);
        if (st.last->paths.paths)
            ImGui::Text("mean path length %.2f", double(st.last->paths.interactions) / double(st.last->paths.paths));
    }
    if (st.last && ImGui::CollapsingHeader("Features")) features(st.last->features);
    if (st.messages && !st.messages->empty() && ImGui::CollapsingHeader("Messages", ImGuiTreeNodeFlags_DefaultOpen)) {
        for (const std::string& m : *st.messages)
            ImGui::TextWrapped("%s", m.c_str());
        if (ImGui::SmallButton("clear")) st.messages->clear();
    }
    ImGui::TextDisabled("%s", st.device.c_str());
    ImGui::PopItemWidth();
    ImGui::End();
    return act;
}

} // namespace penumbra::viewer
