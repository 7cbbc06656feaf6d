#pragma once
// The editor's document: one rig and everything the user edits on it.
//
// The rig (mesh, weights, rest frames, the file's clips) is shared and never
// changes. Everything else is split in two:
//   DocumentState  what commands change and undo restores exactly: pose
//                  angles and joint limits per bone, the editable keyframe
//                  tracks, the clip length, IK targets, pose overrides
//   the rest       view settings that are not edits: playhead, playback,
//                  camera, display toggles, selection, IK solver settings
//
// The shown pose is derived, never stored: a bone with keys takes its angles
// from its track at the playhead, unless the user has posed it since it was
// last keyed ("posed"); any other bone keeps its own angles. A glTF clip
// chosen for playback drives the transforms directly (read-only until baked).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "kinema/runtime/keyframes.h"
#include "kinema/runtime/model.h"
#include "kinema/runtime/skin_job.h"

namespace kinema::editor {

struct IkTarget {
  int bone = -1;                                      // bone whose tip is pulled
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // pose space
  bool pinned = false;  // pinned targets hold their bone while another is dragged
};

struct DocumentState {
  Skeleton skeleton;            // the rig's bones with the user's angles and limits
  std::vector<char> posed;      // #bones: 1 where the user's angles override the track
  std::vector<Track> tracks;    // editable keys, at most one track per bone, sorted by bone
  double clip_length = 1.0;     // seconds, > 0
  std::vector<IkTarget> targets;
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

struct Display {
  bool mesh = true;
  bool wireframe = false;
  bool bones = true;
  bool weight_colours = false;
  bool materials = true;  // the rig's base colours and textures (glTF); off: clay grey
  SkinningMethod skinning = SkinningMethod::Lbs;
};

struct KeyRef {
  int bone = -1;
  double time = 0.0;
  bool operator==(const KeyRef& o) const { return bone == o.bone && time == o.time; }
};

struct Document {
  std::shared_ptr<const Model> rig;
  std::string path;        // the .kinema file, empty until first saved
  DocumentState state;

  double time = 0.0;       // playhead, seconds
  bool playing = false;
  bool loop = true;
  double speed = 1.0;
  int playback_clip = -1;  // -1: the editable keys; else a glTF clip of the rig, played exactly
  Camera camera;
  Display display;
  int selected_bone = -1;
  std::vector<KeyRef> selected_keys;
  std::string ik_solver = "lm";
  int ik_iterations = 20;
};

// A fresh document for a rig: rest pose, the rig's limits, and the rig's
// keyframe clip (a course rig's fk_animation) as editable keys; the camera
// frames the whole rest mesh.
Document make_document(std::shared_ptr<const Model> rig);

// The track of a bone, or null.
const Track* find_track(const DocumentState& state, int bone);

// The animation step alone: the shown angles at the playhead. Returns false
// when a glTF clip drives the transforms instead (then T is filled and the
// angles are the state's); true means forward kinematics is still to run.
bool animate_skeleton(const Document& doc, Skeleton& skeleton, Transforms& T);

// The pose shown at the document's playhead (see the header comment).
//
// Outputs:
//   skeleton  #bones bones with the shown angles (unchanged for a glTF clip)
//   T         #bones pose transforms, rest space -> pose space
void shown_pose(const Document& doc, Skeleton& skeleton, Transforms& T);

// The editable keys as an engine clip, for pose_at and export.
Clip keys_as_clip(const DocumentState& state);

// Playhead after advancing by dt seconds of wall time at doc.speed, looping
// over [0, clip length] or stopping at its end.
double advance_playhead(const Document& doc, double dt, bool& still_playing);

// Length of the timeline: the clip length, or the glTF clip's end when one plays.
double timeline_length(const Document& doc);

}  // namespace kinema::editor
