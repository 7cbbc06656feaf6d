#pragma once
// What the editor's panels share: layout constants, the widget-rectangle
// note the state dump reports, and each panel's drawing function (one panel
// per file; panels.cpp lays them out on the window). Internal to the editor.
#include <Eigen/Core>
#include <glm/vec3.hpp>
#include <string>

#include "editor/panels/panels.h"

namespace kinema::editor {

constexpr float kInspectorWidth = 330.0f;
constexpr float kTimelineHeight = 250.0f;
constexpr float kStatusHeight = 24.0f;
constexpr float kNamesWidth = 110.0f;
constexpr float kRowHeight = 18.0f;
constexpr float kRulerHeight = 20.0f;
extern const char* const kAngleNames[3];

// Records the last ImGui item's rectangle under `name` for the state dump.
void note(UiState& ui, const std::string& name);
// The bone's name, or "bone i" when it has none.
std::string bone_label(const Document& doc, int bone);
// True while a text field has the keyboard: shortcuts stay quiet.
bool typing();
// t rounded to the nearest frame.
double snap(double t);
// The direction xzx angles turn the bone's x axis to.
Eigen::Vector3d direction_of(const Eigen::Vector3d& xzx);
glm::vec3 to_glm(const Eigen::Vector3d& v);

enum class PathAction { Open, Save, Export, Playblast, Retarget };

void shortcuts(Session& s, UiState& ui);
void menu_bar(Session& s, UiState& ui);
void path_prompt(Session& s, UiState& ui, bool& open_flag, PathAction action);
void messages(Session& s);
void viewport(Session& s, UiState& ui, float width, float height);
void inspector(Session& s, UiState& ui, float height);
void morph_panel(Session& s, UiState& ui);  // morph_panel.cpp, in the inspector when the rig has morph targets
void weight_paint_panel(Session& s, UiState& ui);  // weight_paint_panel.cpp
void skeleton_panel(Session& s, UiState& ui);      // skeleton_panel.cpp
void retarget_window(Session& s, UiState& ui);     // retarget_window.cpp, while a source is loaded
void timeline(Session& s, UiState& ui, float width, float height);
void transport(Session& s, UiState& ui);
void clip_controls(Session& s, UiState& ui);
void dope_sheet(Session& s, UiState& ui, ImVec2 size);
void curve_view(Session& s, UiState& ui, ImVec2 size);
void morph_curves(Session& s, UiState& ui);  // morph_curves.cpp, the curve view's weights of ui.curves.morph_set
void status_bar(Session& s, UiState& ui, float width, float height);

// The dope sheet's time axis: time t at x = x0 + (t / length)·(x1 − x0).
struct TimeAxis {
  float x0 = 0, x1 = 1;
  double length = 1;
  float x(double t) const;
  double time(float x) const;  // clamped into [0, length]
};
// The timeline's habits (timeline_tools.cpp): the transport's autokey and
// preview fields; the markers on the ruler whose top is at `top` (before the
// ruler's own button, so that they get the mouse); a Ctrl-drag on the ruler
// (its button the last item) setting the preview range, true while it does;
// the preview shading and marker lines over the rows from top to bottom.
void timeline_tools(Session& s, UiState& ui);
void ruler_markers(Session& s, UiState& ui, const TimeAxis& axis, float top);
bool ruler_preview_drag(Session& s, UiState& ui, const TimeAxis& axis);
void draw_timeline_overlays(const Session& s, const TimeAxis& axis, float top, float bottom);

}  // namespace kinema::editor
