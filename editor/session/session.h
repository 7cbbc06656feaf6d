#pragma once
// One editing session: the document, its undo history, and the actions that
// panels, keyboard shortcuts and scripts share. Every edit goes through
// execute(), which turns a kinema::Error into a message for the user instead
// of a crash. No window here: tests drive a session directly.
//
// The frame steps, in order (the app times each one):
//   animate(dt)   advance the playhead when playing, sample the keys
//   solve_ik()    while a target is dragged: IkJob from the shown pose
//   forward()     forward kinematics of the shown pose; the motion paths
//                 (resampled only when their inputs changed) and the onion
//                 skins' times
#include <Eigen/Core>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "editor/viewport/motion_path_cache.h"
#include "kinema/document/commands.h"
#include "kinema/document/document.h"
#include "kinema/document/onion_skins.h"

namespace kinema::editor {


constexpr double kExportRate = 60.0;  // glTF samples per second at least, as `kinema export` defaults

struct FrameTimings {
  double animation_ms = 0, ik_ms = 0, fk_ms = 0, upload_ms = 0;  // CPU, this frame
  double gpu_skinning_ms = -1;                                   // GPU timestamps, last completed
  double ghost_skinning_ms = -1;  // the onion skins' dispatches, summed, when there are ghosts
  double frame_ms = 0, fps = 0;
};

class Session {
 public:
  Document doc;
  History history;
  std::vector<std::string> messages;  // errors and notices not yet dismissed

  // Derived each frame by animate() / solve_ik() / forward().
  Skeleton shown;
  Transforms T;
  MotionPathCache motion_paths;     // the Display::motion_paths of the selected bone
  std::vector<OnionGhost> ghosts;   // onion skins' times, when Display::onion is on

  // IK drag in progress.
  int dragged_target = -1;
  IkTarget drag_goal;  // the dragged target as the gesture has moved it so far (position, frame, pole)
  // Bones the drag's IK has moved in any frame of the gesture: each frame's
  // command replaces the last one on the state before the gesture, so it must
  // carry all of them, not only those that moved this frame.
  std::set<int> drag_moved_bones;
  double ik_objective = 0;  // E at the last solve
  int ik_iterations = 0;
  bool ik_converged = false;

  std::vector<int> clipboard_bones;
  std::vector<Eigen::Vector3d> clipboard_angles;
  FrameTimings timings;
  // Every frame's timings (the app appends them; capped), and the frames in
  // which a target was dragged, for the state dump's medians.
  std::vector<FrameTimings> frame_log, drag_log;

  explicit Session(Document document);

  // Applies an edit; an Error becomes a message and false.
  bool execute(const Command& command);
  void report(const std::string& message) { messages.push_back(message); }
  void undo();
  void redo();

  // Frame steps.
  void animate(double dt);
  void solve_ik();
  void forward();
  // All three at once, for tests and scripts that need the pose now.
  void evaluate() { animate(0); solve_ik(); forward(); }

  // Derived queries (valid after forward()).
  Eigen::Vector3d tip(int bone) const;
  Eigen::Vector3d tail(int bone) const;

  // Playback.
  void scrub(double t);  // clamps into the timeline
  void toggle_play();
  void step_frames(int frames);
  // To the start or end of the playback range (the preview range when on), as Blender's Shift+Left / Shift+Right.
  void jump_to_start();
  void jump_to_end();
  // To the nearest key time after (direction +1) or before (-1) the playhead:
  // the selected bone's keys when it has any, else every track's. False,
  // with the playhead left where it was, when there is none.
  bool jump_to_key(int direction);

  // Keys.
  void key_bones(const std::vector<int>& bones);
  void key_selected();  // the selected bone, or every bone when none is
  void key_all();
  std::vector<int> every_bone() const;  // 0 .. #bones - 1
  void delete_selected_keys();
  void select_key(const KeyRef& key, bool add);
  // The bones of the selected keys' tracks, at each one's shown angles.
  void copy_pose();
  void paste_pose();

  // A pose edit of `bones` (sliders, resets, paste, an IK drag's result):
  // with autokey on, it keys them at the playhead in the same undo step.
  bool edit_pose(const Command& edit, const std::vector<int>& bones);

  // Morphs: (set, target) index the rig's morph sets (Model::morphs). A
  // slider gesture is one undo step (set_morph_weight merges per target);
  // with autokey on, each change also keys the target at the playhead in the
  // same step, as edit_pose does for bones.
  bool set_morph(int set, int target, double weight);
  void key_morph(int set, int target);  // at the playhead, with the weight shown there
  // Deletes the target's key at the playhead; false (with a message) when it has none there.
  bool unkey_morph(int set, int target);

  // Markers of the current clip. A new one lies at the playhead, named after
  // its frame as Blender names them ("F_12", "F_12.2" when that is taken).
  void add_marker_at_playhead();
  int marker_index(const std::string& name) const;  // -1 for none

  // IK.
  void add_target_at_tip(int bone);
  void begin_drag(int target);
  void drag_to(const Eigen::Vector3d& position);
  void drag_orientation_to(const Eigen::Vector4d& orientation);  // a rotation ring's drag (w, x, y, z)
  void drag_pole_to(const Eigen::Vector3d& pole);                // a pole marker's drag
  void end_drag();
  // A target's orientation goal on (at its bone's current frame) or off, and
  // its pole on (beside the chain's middle joint, on the side it bends to) or
  // off: undo steps, as every other target edit (set_target_goals).
  void orient_target(int target, bool on);
  void pole_target(int target, bool on);
  // Keys the bones that the targets' chains move, at the playhead.
  void key_ik_pose();
  std::vector<int> ik_chain_bones() const;
  // The top joint of a target's chain and the joint of its middle bone (the one
  // its pole turns), as IkJob picks them, and a bone's frame rotation
  // T_b · rest_T_b as w, x, y, z (valid after forward()).
  void chain_joints(const IkTarget& target, Eigen::Vector3d& root, Eigen::Vector3d& middle) const;
  Eigen::Vector4d frame_orientation(int bone) const;

  // Weight painting, a mode as Blender's Weight Paint (weight_paint.cpp): a
  // left drag over the mesh paints the selected bone with `brush`, each
  // stroke one undo step (paint_weights). The brush's radius is a fraction
  // of the model's size; dabs fall a quarter of it apart along the drag.
  struct Brush {
    BrushMode mode = BrushMode::Add;
    BrushFalloff falloff = BrushFalloff::Smooth;
    double radius = 0.05, strength = 0.5, value = 1.0;
    std::vector<int> locked;  // bones whose weights strokes keep
    bool mirror = false;      // X-mirror: the other side's bone too (WeightStroke::mirror)
  };
  bool painting = false;
  Brush brush;
  WeightStroke stroke;  // the stroke being drawn (rest space); no dabs between strokes
  WeightStroke last_stroke;  // the last one drawn, for the state dump
  // The skin the document poses with: the rig's, or its painted weights' (built once per change).
  const CompactSkin& skin();
  // The bones skin() was built for; the palette's trailing identity follows them.
  std::size_t skin_bones();
  // Where the ray meets the mesh as shown (the nearest hit), as the point of
  // the rest mesh at the same place on its triangle; false when it misses.
  bool surface_point(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, Eigen::Vector3d& rest_point);
  // False, with a message, when no bone that skins is selected.
  bool begin_stroke(const Eigen::Vector3d& rest_point);
  void stroke_to(const Eigen::Vector3d& rest_point);
  void end_stroke();

  // Skeleton editing (skeleton_edit.cpp), a mode like Blender's Edit Mode:
  // the view shows the rest pose, the selected bone's joint and tip are
  // handles dragged on the view plane (one undo step a drag), and a
  // Shift+click on the mesh picks the point inside the mesh under the mouse,
  // the middle of the ray's first two hits on the surface: with a bone
  // selected, a bone from its tip to there is added; with none, the first
  // point is the new root bone's joint and the second its tip. The new bone
  // is selected, so clicks draw a chain (skeleton commands, commands.h).
  bool editing_skeleton = false;
  std::optional<Eigen::Vector3d> pending_joint;  // the first point of a root bone
  int dragged_handle = -1;  // while a handle drag: 0 the selected bone's joint, 1 its tip
  // The middle of the first two surface hits of a ray on the rest mesh; false
  // (with a message) when it meets the surface fewer than twice.
  bool inside_point(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, Eigen::Vector3d& point);
  // A Shift+click's inside point (see above).
  void add_bone_at(const Eigen::Vector3d& point);
  void extrude_selected();  // a bone at the selected bone's tip, along it, half as long
  void delete_selected_bone();
  // Blender's Symmetrize on the selected bone and the bones under it (commands.h).
  void symmetrise_selected();
  // The selected bone's joint and tip (rest space) while the skeleton is edited; false otherwise.
  bool skeleton_handles(Eigen::Vector3d handles[2]) const;
  void begin_handle_drag(int handle);
  void drag_handle_to(const Eigen::Vector3d& position);
  void end_handle_drag();

  // Retargeting (retarget.cpp): a clip of another file played on this rig,
  // added as a new keyed clip (retarget_clip.h) in one undo step. The source
  // is loaded once; its map starts from the bones' names (find_bone_map) or
  // from the record of the retargeted clip being made again, and the
  // Retarget window edits it.
  struct RetargetSource {
    std::string path;
    std::shared_ptr<const Model> model;  // null: none loaded
    int clip = 0;
    std::vector<int> map;  // #bones of the rig: the source bone driving each, or -1
  };
  RetargetSource retarget_source;
  // Loads `path` as the source (any file Kinema reads); with `record`, its
  // clip and map as the record keeps them. False, with a message, when it
  // cannot be read or has no clip.
  bool load_retarget_source(const std::string& path, const RetargetRecord* record = nullptr);
  // Adds the retargeted clip and makes it current; false, with a message, on failure.
  bool retarget();

  // Camera.
  void frame_selected();
  void frame_all();

  // Clips.
  void choose_clip(int clip);  // an undo step, like every clip edit
  int clip_index(const std::string& text) const;  // a clip by name or index, -1 for none
  void after_clip_change();    // keeps the playhead and selection valid after a clip edit
  // Keys for every bone that the current clip's glTF motion moves (bake_clip).
  void bake_current_clip();

  // Files. Return false (with a message) on failure; nothing is lost.
  bool save(const std::string& path);
  // Every clip as glTF (.glb or .gltf), through kinema export's writer; a
  // message names the file.
  bool export_gltf(const std::string& path);
  bool open(const std::string& path);
  // Shows `document` instead, with no undo history; `saved` says whether it
  // matches its file (an opened one) or not (one recovered after a crash).
  void replace_document(Document document, bool saved);

 private:
  std::shared_ptr<const PaintSurface> paint_surface_;     // for doc.rig, built at the first stroke
  std::shared_ptr<const PaintedWeights> skin_weights_;    // the weights painted_skin_ was built from
  CompactSkin painted_skin_;
  std::size_t painted_bones_ = 0;  // the bones painted_skin_ was built for
};

// The pose a skin built for `bones` bones reads: T cut to them (bones added
// since skin nothing), or filled out with the identity. Allocates nothing
// once `out` has the size.
void pose_for_skin(const Transforms& T, std::size_t bones, Transforms& out);

}  // namespace kinema::editor
