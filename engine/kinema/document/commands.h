#pragma once
// Edits of a document, as commands, and the undo history that applies them:
// what the editor and the Python module (kinema.Document) change documents by.
//
// A command changes only the undoable DocumentState. Every one validates its
// arguments against the state first and throws kinema::Error (file "edit",
// place = the command) without touching anything when they do not fit.
// History keeps the state before and after each command, so undo and redo
// restore it exactly. A gesture (a slider or target drag) issues one command
// per frame with the same merge key; each replaces the previous one of the
// same gesture, applied afresh to the state before the gesture began, so the
// gesture is one undo step and its result does not depend on how many frames
// it took.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "kinema/document/document.h"

namespace kinema {

struct Command {
  std::string label;      // for menus and the history list
  std::string merge_key;  // empty: never merges
  std::function<void(DocumentState&)> apply;
};

class History {
 public:
  // Applies a command; on kinema::Error the state is left as it was and the error rethrown.
  void execute(DocumentState& state, const Command& command);
  // Ends the current gesture: the next command starts a new undo step.
  void end_gesture() { open_gesture_ = false; }
  bool undo(DocumentState& state);
  bool redo(DocumentState& state);
  std::size_t undo_depth() const { return done_.size(); }
  std::size_t redo_depth() const { return undone_.size(); }
  std::string undo_label() const { return done_.empty() ? "" : done_.back().command.label; }
  std::string redo_label() const { return undone_.empty() ? "" : undone_.back().command.label; }
  // Unsaved changes: the state differs (by history) from the last mark_saved().
  bool dirty() const { return state_id() != saved_id_; }
  void mark_saved() { saved_id_ = state_id(); }
  // Unsaved although nothing is undoable: a document recovered after a crash.
  void mark_unsaved() { saved_id_ = -1; }
  // Names the state the history holds: every edit gives a new id; undo and
  // redo give back the id of the state they return to.
  long state_id() const { return done_.empty() ? 0 : done_.back().id; }
  void clear() { done_.clear(); undone_.clear(); saved_id_ = 0; open_gesture_ = false; }

 private:
  struct Entry {
    Command command;
    DocumentState before, after;
    long id = 0;
  };
  std::vector<Entry> done_, undone_;
  long next_id_ = 1, saved_id_ = 0;
  bool open_gesture_ = false;
};

// Pose. Angles are clamped into the bone's limits (the projection every IK
// solver uses); a bone with keys is marked posed so its track stops driving it.
Command set_angles(int bone, const Eigen::Vector3d& xzx);
Command set_bones_angles(const std::vector<int>& bones, const std::vector<Eigen::Vector3d>& xzx,
                         const std::string& label, const std::string& merge_key = "");
Command reset_bone(int bone);   // to the rest angles (0, clamped into the limits)
Command reset_pose();           // every bone to rest
Command revert_to_keys();       // drops every pose override: tracks drive their bones (and morphs) again

// Limits. Changing them re-clamps the bone's angles and its keys.
Command set_limits(int bone, const Eigen::Vector3d& xzx_min, const Eigen::Vector3d& xzx_max);
Command lock_angle(int bone, int axis, double value);  // min = max = value
Command free_angle(int bone, int axis);                // ±infinity

// IK targets.
Command add_ik_target(int bone, const Eigen::Vector3d& position);
Command remove_ik_target(int index);
Command move_ik_target(int index, const Eigen::Vector3d& position);  // merges per target
Command set_target_pinned(int index, bool pinned);
// A target's goals beyond its position: orientation, pole, chain length and
// weights (IkTarget), taken from `goals` (its bone, position and pin are
// ignored). Drags and sliders pass a merge key so that one gesture is one step.
Command set_target_goals(int index, const IkTarget& goals, const std::string& label,
                         const std::string& merge_key = "");

// Keys, in the current clip. Times lie in [0, its length]; two keys of a
// track never share a time.
// insert_keys replaces a key already at that time and clears the bones' overrides.
Command insert_keys(const std::vector<int>& bones, const std::vector<Eigen::Vector3d>& xzx, double time,
                    const std::string& label = "Insert keys");
Command delete_keys(const std::vector<KeyRef>& keys);
Command move_keys(const std::vector<KeyRef>& keys, double dt);  // merges while dragging
Command set_interpolation(int bone, Interpolation interpolation);
// Sets single angles of keys (the curve view's edits). Each value is clamped
// into its bone's limits for that angle, as insert_keys clamps a key. Every
// key must exist and every value be finite; a drag passes a merge key.
struct KeyValue {
  CurveKeyRef point;
  double value = 0;  // degrees
};
Command set_key_values(const std::vector<KeyValue>& values, const std::string& label = "Set key values",
                       const std::string& merge_key = "");
Command set_clip_length(double seconds);
// Replaces every track of the current clip by the given ones (a baked clip).
Command replace_tracks(const std::vector<Track>& tracks, const std::string& label);

// Morphs, per (set, target) of the rig's morph targets (as
// DocumentState::morph_weights lists them; morph_commands.cpp). Weights must
// be finite; any value is allowed (0..1 is the usual range, glTF allows
// more). Setting a weight marks it posed, so it shows over the clip's morph
// keys and glTF channel until it is keyed; a slider drag merges per target.
struct MorphKeyRef {
  int set = -1, target = -1;
  double time = 0.0;
};
Command set_morph_weight(int set, int target, double weight);
// Keys a target in the current clip at `time` (replacing a key already
// there) with `weight`, which also becomes the document's weight; clears the
// target's override.
Command insert_morph_key(int set, int target, double weight, double time, const std::string& label = "Key morph");
// Every key must exist; a target whose last key goes keeps that key's weight.
Command delete_morph_keys(const std::vector<MorphKeyRef>& keys);
// Moves morph keys and sets their weights (the curve view's edits): each key
// must exist, its new time lie in [0, the clip's length] and its weight be
// finite, and no two keys of a track may end at one time; a drag passes a
// merge key.
struct MorphKeyEdit {
  MorphKeyRef key;  // the key as it is
  double time = 0.0, weight = 0.0;  // what it becomes
};
Command edit_morph_keys(const std::vector<MorphKeyEdit>& edits, const std::string& label,
                        const std::string& merge_key = "");
// Autokey for morphs: a weight edit followed by a key of the target at the
// weight it gave, at `time`, as one command with the edit's merge key.
Command autokeyed_morph(const Command& weight_edit, int set, int target, double time);

// Skeleton editing, in the rest pose (skeleton_commands.cpp). Positions are
// in rest space; a bone runs from its joint rest_T·0 to its tip
// rest_T·(length, 0, 0), and an edit turns its rest frame by the shortest arc
// to the new direction, so its roll stays. Angles, limits and keys stay as
// they were: they are relative to the rest frame, so a moved joint becomes
// the pivot and the skin's weights stay (the bind follows the rest). As in
// Blender's Edit Mode, moving a joint keeps the tip and moving a tip keeps
// the joint, and a bone's tip and its children's joints that lie at the same
// point (within 1e-6 of its length) move together. A bone keeps a length
// above zero. Names are unique and not empty. Bones added come after the
// rig's and skin nothing until bound. Any bone can be deleted but the last:
// its children go to its parent and keep where they are (a glTF clip moves
// them as the file does), its weights go to its parent (a root's to its
// first child; a bone with neither that holds weights is refused), and its
// keys and IK targets go with it (rig_bones.h keeps which of the rig's bones
// remain). Drags pass a merge key, so that one drag is one undo step.
Command move_joint(int bone, const Eigen::Vector3d& position, const std::string& merge_key = "");
Command move_tip(int bone, const Eigen::Vector3d& position, const std::string& merge_key = "");
Command rename_bone(int bone, const std::string& name);
// A bone from `joint` to `tip` under `parent` (-1 for a root), named `name`.
Command add_bone(int parent, const Eigen::Vector3d& joint, const Eigen::Vector3d& tip, const std::string& name);
Command delete_bone(int bone, std::shared_ptr<const Model> rig);
// Reparenting keeps the bone where it is (Blender's Keep Offset) and changes
// only the chain it follows when posed; a bone cannot go under itself or one
// of its descendants. Any bone, the rig's too: its weights and keys stay.
Command reparent_bone(int bone, int parent);
// Blender's Symmetrize: each of `bones` with a side in its name
// (mirror_names.h) gives the bone of the other side its mirror image across
// the plane x = 0 of rest space, adding that bone when there is none: joint,
// tip, roll, a parent on the other side where the parent has one, and
// limits, the bend's kept and the twists' turned round, so that angles
// (a, b, c) on one side mirror as (−a, b, −c) on the other. Bones on the
// plane are left; where both bones of a pair are chosen, the right one is
// mirrored onto the left (Blender's rule).
Command symmetrise_bones(const std::vector<int>& bones);
// A name for a new bone: "bone", "bone.001", ... the first none has (Blender's scheme).
std::string unused_bone_name(const Skeleton& skeleton, const std::string& wanted);

// Clips. Names are unique and not empty; a document keeps at least one clip.
// Adding, duplicating, deleting and choosing a clip make the resulting clip
// the current one and drop the pose overrides, which belonged to the old one.
Command add_clip(const std::string& name, double length);
// A clip made elsewhere (a retargeted one, retarget_clip.h) with its keys:
// every track's bone must exist and each key lie in [0, its length] with
// finite values, sorted, one track per bone; angles are kept as they come
// (unclamped: a motion is not cut at the target's limits without a word).
Command add_keyed_clip(const DocumentClip& clip);
Command rename_clip(int clip, const std::string& name);
Command duplicate_clip(int clip, const std::string& name);  // the copy follows the original
Command delete_clip(int clip);
Command choose_clip(int clip);
// A name for a new clip: `wanted` ("clip" when empty), or `wanted 2`,
// `wanted 3`... the first no clip of the document has.
std::string unused_clip_name(const DocumentState& state, const std::string& wanted);

// The current clip's timeline: its preview range and markers, times in
// [0, its length]. A range starts before it ends; marker names are unique
// within the clip and not empty. Dragging a range or a marker passes a merge
// key, so that one drag is one step.
Command set_preview_range(double start, double end, const std::string& merge_key = "");
Command clear_preview_range();
Command add_marker(const std::string& name, double time);
Command rename_marker(int marker, const std::string& name);
Command move_marker(int marker, double time, const std::string& merge_key = "");
Command delete_marker(int marker);

// Autokey: a pose edit followed by keys of `bones` at the angles it gave them,
// at `time`, as one command with the edit's merge key (one undo step, a
// slider drag included).
Command autokeyed(const Command& pose_edit, const std::vector<int>& bones, double time);

// Weight painting (weight_commands.cpp). A stroke is the dabs of one brush
// (weight_brush.h) along the path the user drew, centres in rest space; the
// editor issues the stroke so far each frame with one merge key, so that a
// stroke is one undo step. Its step holds the chunks of the weight table the
// stroke changed (painted_weights.h), not a copy of every weight. The bone
// must be one that skins (in a course rig, one with a weight column) and not
// locked; a stroke that changes no weight changes nothing.
struct WeightStroke {
  int bone = -1;
  std::vector<int> locked;
  BrushMode mode = BrushMode::Add;
  BrushFalloff falloff = BrushFalloff::Smooth;
  double radius = 0.0, strength = 0.5, value = 1.0;
  std::vector<Eigen::Vector3d> dabs;
  // X-mirror: each dab also paints, mirrored across the plane x = 0 of the
  // rest space, the bone of the other side (mirror_names.h; a bone with no
  // side paints itself there), with the other side's bones locked.
  bool mirror = false;
};
// What strokes on one rig share, built once: its weights as a table and its
// vertex neighbours (for smoothing) and a grid of its rest positions.
struct PaintSurface {
  std::shared_ptr<const Model> rig;
  std::shared_ptr<const PaintedWeights> rig_weights;
  VertexNeighbours neighbours;
  std::shared_ptr<const VertexGrid> grid;
};
std::shared_ptr<const PaintSurface> paint_surface(std::shared_ptr<const Model> rig);
Command paint_weights(std::shared_ptr<const PaintSurface> surface, const WeightStroke& stroke,
                      const std::string& merge_key = "");

// Several commands as one undo step, applied in order (a target drag moves the
// target and poses the bones IK solved for).
Command combine(const std::string& label, const std::string& merge_key, const std::vector<Command>& commands);

}  // namespace kinema
