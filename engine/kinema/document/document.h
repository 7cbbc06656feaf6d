#pragma once
// A Kinema document: one rig and everything the user authors on it. The
// editor edits it, every command reads it (`kinema pose doc.kinema`), and the
// glTF export writes it; this layer knows no window and no GPU.
//
// The rig (mesh, weights, rest frames, the file's clips) is shared and never
// changes. Everything else is split in two:
//   DocumentState  what edits change and undo restores exactly: pose angles
//                  and joint limits per bone, morph weights, the named clips
//                  with their tracks (bone and morph) and lengths, which clip
//                  is being edited, IK targets, pose overrides, the skin
//                  weights once painted (painted_weights.h), and which of the
//                  rig's bones were deleted (rig_bones.h)
//   the rest       view settings that are not edits: playhead, playback,
//                  camera, display toggles, selection, IK solver settings
//
// A clip of a glTF rig keeps the rig's clip it came from as its source: the
// source's motion plays exactly (every rotation, translation and scale), and
// the clip's xzx tracks turn bones on top of it (Bone::motion, SPEC §4), so
// an edit changes only the bones it keys. A course rig's clips have no source
// and their tracks are SPEC §1-2 exactly.
//
// The shown pose is derived, never stored: a bone with keys takes its angles
// from its track at the playhead, unless the user has posed it since it was
// last keyed ("posed"); any other bone keeps its own angles. Morph weights
// follow the same rule per target: the user's weight when posed, else the
// clip's morph track when keyed, else the source clip's glTF channel, else
// the document's own weight (the rig's default until the user sets one).
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kinema/document/painted_weights.h"
#include "kinema/document/rig_bones.h"
#include "kinema/runtime/ik_target.h"
#include "kinema/runtime/keyframes.h"
#include "kinema/runtime/model.h"
#include "kinema/runtime/skin_job.h"

namespace kinema {

constexpr double kFrameRate = 30.0;  // timeline frames per second (stepping, snapping, playblasts)

// A named moment of a clip (a contact, a passing pose), drawn on the ruler.
struct Marker {
  std::string name;  // not empty, unique within its clip
  double time = 0;   // seconds, in [0, clip length]
};

// The part of a clip that playback loops over while the animator works on it.
struct PreviewRange {
  bool on = false;
  double start = 0, end = 0;  // when on: 0 <= start < end <= clip length
};

// Where a retargeted clip came from (retarget_clip.h), so that it can be made
// again with an edited bone map.
struct RetargetRecord {
  std::string source;  // the source file, as opened (relative to the document's folder in the file)
  std::string clip;    // the source clip's name
  std::vector<std::pair<std::string, std::string>> bones;  // (target bone, source bone) names: the map used
};

struct DocumentClip {
  std::string name;
  double length = 1.0;        // seconds, > 0; keys lie in [0, length]
  std::vector<Track> tracks;  // at most one track per bone, sorted by bone
  int source = -1;            // index of the rig's glTF clip whose motion it edits, or -1
  // Per clip, not per document: each clip's range and markers belong to its
  // motion (a walk's contacts are not a jump's), as Blender keeps pose
  // markers with their action.
  PreviewRange preview;
  std::vector<Marker> markers;  // in the order they were added
  // At most one per (set, target) of the rig's morphs, sorted by set then
  // target, each with at least one key in [0, length].
  std::vector<MorphTrack> morph_tracks = {};  // "= {}": brace lists that end before it stay complete
  // At most one per bone, sorted by bone, each with at least one key in
  // [0, length]: joint offsets (clip.h), a retargeted clip's root motion. A
  // bone's offset key at the time of one of its angle keys is part of that
  // key: it moves and goes with it.
  std::vector<Track> translation_tracks = {};
  std::optional<RetargetRecord> retargeted = {};  // set for a retargeted clip
};

struct DocumentState {
  Skeleton skeleton;               // the rig's bones with the user's angles and limits
  std::vector<char> posed;         // #bones: 1 where the user's angles override the track
  MorphWeights morph_weights;      // #sets lists of #targets: the user's weights (the rig's defaults at first)
  std::vector<std::vector<char>> morph_posed;  // as morph_weights: 1 where the user's weight overrides the clip
  std::vector<DocumentClip> clips;  // at least one
  int current = 0;                 // the clip being edited and played
  std::vector<IkTarget> targets;
  std::shared_ptr<const PaintedWeights> weights;  // null: the rig's own weights, never painted
  std::shared_ptr<const RigBones> rig_bones;       // null: none of the rig's bones deleted (rig_bones.h)

  DocumentClip& clip() { return clips[current]; }
  const DocumentClip& clip() const { return clips[current]; }
};

// Exact comparison: every double compared bit for bit (NaN never appears).
bool operator==(const DocumentState& a, const DocumentState& b);
inline bool operator!=(const DocumentState& a, const DocumentState& b) { return !(a == b); }

// Orbit camera: looks at `target` from `distance` away, yaw about +y, pitch up.
struct Camera {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double yaw = 30.0;     // degrees
  double pitch = 20.0;   // degrees, within (-90, 90)
  double distance = 5.0; // model units, > 0
  double fov = 45.0;     // vertical, degrees
};

// Points the camera at the centre of the box [lo, hi] from far enough to see all of it.
void frame_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Camera& camera);

// Ghosts of the mesh around the playhead (onion_skins.h picks their times).
struct OnionSkins {
  bool on = false;
  int count = 2;          // ghosts before and as many after the playhead, 1..8
  int step = 5;           // frames (or keys) from one ghost to the next, 1..100
  bool by_keys = false;   // step over the clip's key times instead of frames
  double opacity = 0.35;  // of each ghost, in (0, 1]
};

struct Display {
  bool mesh = true;
  bool wireframe = false;
  bool bones = true;
  bool weight_colours = false;
  bool materials = true;  // the rig's base colours and textures (glTF); off: clay grey
  SkinningMethod skinning = SkinningMethod::Lbs;
  bool motion_paths = false;  // the selected bone's tip over the clip (motion_paths.h)
  OnionSkins onion;
};

struct KeyRef {
  int bone = -1;
  double time = 0.0;
  bool operator==(const KeyRef& o) const { return bone == o.bone && time == o.time; }
};

// One angle of one key: what the curve view selects (editor/session/curve_selection.h).
struct CurveKeyRef {
  KeyRef key;
  int channel = 0;  // 0..2: twist 1, bend, twist 2
  bool operator==(const CurveKeyRef& o) const { return key == o.key && channel == o.channel; }
};

struct Document {
  std::shared_ptr<const Model> rig;
  std::string path;        // the .kinema file, empty until first saved
  DocumentState state;

  double time = 0.0;       // playhead, seconds
  bool playing = false;
  bool loop = true;
  double speed = 1.0;
  Camera camera;
  Display display;
  int selected_bone = -1;
  std::vector<KeyRef> selected_keys;
  std::vector<CurveKeyRef> selected_curve_keys;  // narrows selected_keys to some angles
  std::string ik_solver = "lm";
  int ik_iterations = 20;
  bool autokey = false;    // every pose edit also keys its bones at the playhead
};

// A fresh document for a rig: rest pose, the rig's limits and saved IK
// targets, and every clip of the rig as an editable clip (a course rig's
// keyframe clip as keys; each glTF clip as a clip with that source and no
// keys); a rig without clips gets one empty clip. The camera frames the rest mesh.
Document make_document(std::shared_ptr<const Model> rig);

// The track of a bone in the current clip, or null.
const Track* find_track(const DocumentState& state, int bone);

// The morph track of a (set, target) in the current clip, or null.
const MorphTrack* find_morph_track(const DocumentState& state, int set, int target);

// Clip k of the document as an engine clip (its source's animation and morph
// channels, its tracks and morph tracks, its length), for pose_at, the
// commands and export.
Clip engine_clip(const Document& doc, int k);

// The animation step alone: the shown angles and motions at the playhead;
// forward kinematics of `skeleton` then gives the shown pose.
void animate_skeleton(const Document& doc, Skeleton& skeleton);

// The same at any time t, with clip = engine_clip(doc, doc.state.current)
// built once by a caller that samples many times (motion paths, onion skins).
void animate_skeleton_at(const Document& doc, const Clip& clip, double t, Skeleton& skeleton);

// The morph weights shown at time t of clip (engine_clip of the current
// clip): the document's weights, then the clip's morph channels and tracks,
// then the user's posed weights (see the header comment).
MorphWeights animate_morphs_at(const Document& doc, const Clip& clip, double t);

// The same at the document's playhead.
MorphWeights shown_morph_weights(const Document& doc);

// The pose shown at the document's playhead (see the header comment).
//
// Outputs:
//   skeleton  #bones bones with the shown angles and motions
//   T         #bones pose transforms, rest space -> pose space
void shown_pose(const Document& doc, Skeleton& skeleton, Transforms& T);

// Playhead after advancing by dt seconds of wall time at doc.speed, looping
// over the playback range or stopping at its end (its start when playing
// backwards). A playhead outside the range (one set while playing) goes to
// the range's start (its end when playing backwards).
double advance_playhead(const Document& doc, double dt, bool& still_playing);

// The part of the current clip that playback covers: its preview range when
// on, else [0, clip length].
void playback_range(const Document& doc, double& start, double& end);

// Length of the timeline: the current clip's length.
double timeline_length(const Document& doc);

}  // namespace kinema
