#pragma once
// The editor's Dear ImGui panels: functions of the session that draw the
// document and turn gestures into commands. None keeps document data between
// frames; UiState holds only what a gesture in progress needs (where a drag
// began, the text of a path prompt) and where widgets were drawn (which the
// state dump reports so that tests can aim real mouse events at them).
#include <imgui.h>

#include <map>
#include <string>
#include <vector>

#include "editor/viewport/camera.h"
#include "editor/session/session.h"
#include "kinema/gpu/scene_renderer.h"

namespace kinema::editor {

struct Rect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The curve view's axes and its gestures (curve_view.cpp). Time t and angle v
// are at x = plot.x0 + (t − t0)/(t1 − t0)·(plot.x1 − plot.x0) and
// y = plot.y1 − (v − v0)/(v1 − v0)·(plot.y1 − plot.y0).
struct CurveViewState {
  double t0 = 0, t1 = 1, v0 = -1, v1 = 1;
  Rect plot;
  int channel = -1;  // the one angle shown, or -1 for all three
  int framed_bone = -1, framed_clip = -1;  // what t0..v1 were framed for; another reframes
  bool hovered = false;  // Home frames the curves instead of the 3D view
  // Gestures: a box selection, a key drag, a middle-button pan.
  bool boxing = false, dragging = false;
  float press_x = 0, press_y = 0;
  double grab_time = 0;                   // the key under the mouse when the drag began
  std::vector<KeyValue> drag_origin;      // the dragged angles and the values they showed then
  std::vector<Keyframe> drag_key_angles;  // each dragged key's own angles then (ShownAngles::key_angles' near)
  std::map<double, Eigen::Vector3d> drag_shown;  // and the angles it showed then
  std::vector<KeyRef> drag_keys;          // their keys, each once
  std::vector<KeyRef> origin_keys;        // the key selection then
  std::vector<CurveKeyRef> origin_points; // and the curve selection
  double applied_dt = 0, applied_dv = 0;  // the drag the history holds
  std::map<double, Eigen::Vector3d> drawn_keys;  // the bone's keys as drawn: the angles shown at each key time
  // A morph set's weights instead of the bone's angles (morph_curves.cpp).
  int morph_set = -1;                        // the set shown, or -1 for the angles
  int framed_morph = -1;                     // the set t0..v1 were framed for
  std::vector<MorphKeyRef> morph_selected;   // its selected weight keys
  bool morph_dragging = false;
  std::vector<MorphKeyEdit> morph_drag_origin;  // the dragged keys as they were (time, weight)
};

enum class RecoveryAnswer { None, Recover, Discard };

struct UiState {
  // Gestures in progress.
  bool orbiting = false, panning = false, scrubbing = false;
  bool dragging_keys = false;
  bool mouse_drag = false;  // the dragged IK target follows the mouse
  bool painting_stroke = false;  // a weight-paint stroke follows the mouse
  int gizmo = -1;           // while mouse_drag: -1 the target, 0..2 its rotation ring, 3 its pole
  double grab_x = 0, grab_y = 0;  // where the ring was grabbed
  IkTarget grab_start;            // the target when its ring or pole was grabbed
  float key_drag_origin_x = 0;
  double key_drag_applied = 0;  // the shift the history holds for this drag
  std::vector<KeyRef> key_drag_origin;  // the selection when the drag began
  std::vector<CurveKeyRef> key_drag_origin_points;  // and the curve view's narrowing of it
  // The timeline's habits: a Ctrl-drag on the ruler sets the preview range
  // from where it began; a marker being dragged, renamed or deleted.
  bool setting_preview = false, rename_marker_next = false;
  double preview_anchor = 0;
  int dragged_marker = -1, renamed_marker = -1;
  char marker_name[256] = {0};
  // Prompts.
  bool open_prompt = false, save_prompt = false, export_prompt = false, quit_prompt = false;
  char path_buffer[1024] = {0};
  bool playblast_prompt = false;
  bool retarget_prompt = false;  // File > Retarget from...: the source's path
  std::string playblast_path;  // asked for by File > Playblast; the app renders it after the panels
  char clip_name[256] = {0};  // the rename prompt's text
  char bone_name[256] = {0};  // the Skeleton panel's name field, for bone_name_of
  int bone_name_of = -1;
  bool handle_drag = false;  // a skeleton handle follows the mouse
  Eigen::Vector3d handle_anchor = Eigen::Vector3d::Zero();  // the handle's point when grabbed
  Eigen::Vector3d handle_offset = Eigen::Vector3d::Zero();  // from the mouse's point on the view plane to it
  bool quit_confirmed = false;  // the user chose to quit (saved or discarded)
  // Crash recovery (recovery.h), set by the app each frame: the document's
  // recovery file, and one on offer (empty: none) with its description. The
  // prompt's answer is carried out by the app after the panels.
  std::string recovery_file, recovery_offer, recovery_summary;
  RecoveryAnswer recovery_answer = RecoveryAnswer::None;
  // Files dropped on the window, opened at the next frame.
  std::vector<std::string> dropped;
  // What this frame saw of the mouse, for the state dump (tests wait for it):
  // its position in window pixels (NaN off the window) and buttons left, right, middle.
  float mouse_x = 0, mouse_y = 0;
  bool mouse_buttons[3] = {false, false, false};
  // Layout, for the state dump: named widget rectangles in window pixels.
  std::map<std::string, Rect> rects;
  // Timeline mapping: time t is at x = ruler_x0 + (t / length)·(ruler_x1 − ruler_x0).
  float ruler_x0 = 0, ruler_x1 = 1;
  std::map<int, float> row_y;  // bone -> centre y of its dope sheet row
  std::map<int, float> morph_row_y;  // morph set -> centre y of its dope sheet row (below the bones')
  CurveViewState curves;
  std::string device_name;
  std::size_t vertices = 0;
  // Set by the app: the first frame drawn with the document's textures, -1
  // while they decode (its faces drawn in their materials' colours meanwhile).
  long textures_from_frame = -1;
};

// The part of a width × height window that the panels leave to the 3D view.
ViewRect view_rect(float width, float height);

// Every panel for one frame, with keyboard shortcuts, on a width × height window.
void draw_panels(Session& session, UiState& ui, float width, float height);

// The 3D view's overlays (IK targets, unreachable-target lines, the selected
// bone's limit arcs) and display settings for the scene renderer.
void scene_overlays(const Session& session, gpu::SceneView& view);

// Shown while ui.recovery_offer names a recovery file; sets ui.recovery_answer.
void draw_recovery_prompt(Session& session, UiState& ui);

// Shown when the user asks to quit with unsaved changes; sets ui.quit_confirmed.
void draw_quit_prompt(Session& session, UiState& ui);

}  // namespace kinema::editor
