// kinema.Document: a .kinema document, edited through the same commands (and
// undo history) as the editor's, saved and exported as the command line does.
#include <algorithm>
#include <cmath>

#include "bindings.h"
#include "kinema/document/commands.h"
#include "kinema/document/document_file.h"
#include "kinema/document/document_model.h"
#include "kinema/document/opened_file.h"
#include "kinema/document/retarget_clip.h"
#include "kinema/retargeting/bone_map.h"
#include "kinema/offline/export_gltf.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/error.h"

namespace kinema::python {
namespace {

struct PyDocument {
  Document doc;
  History history;
  std::shared_ptr<const PaintSurface> surface;  // built at the first paint() or weights()

  const Model& rig() const { return *doc.rig; }
  void execute(const Command& command) { history.execute(doc.state, command), history.end_gesture(); }
};

Eigen::Vector3d vector3(const py::handle& value, const char* what) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array || array.size() != 3) throw py::value_error(std::string(what) + " must be 3 numbers");
  return Eigen::Vector3d(array.data()[0], array.data()[1], array.data()[2]);
}

py::array row(const Eigen::Vector3d& v) { return owning_array(Eigen::MatrixXd(v.transpose())).attr("reshape")(3); }

int clip_of(const PyDocument& d, const py::handle& clip) {
  std::vector<std::string> names;
  for (const DocumentClip& c : d.doc.state.clips) names.push_back(c.name);
  return name_or_index(clip, names, "clip", d.doc.path.empty() ? "the document" : d.doc.path);
}

// A bone by name or index among the document's bones, the ones added in Kinema too.
int bone_of(const PyDocument& d, const py::handle& bone) {
  std::vector<std::string> names;
  for (const Bone& b : d.doc.state.skeleton) names.push_back(b.name);
  return name_or_index(bone, names, "bone", d.doc.path.empty() ? d.rig().path : d.doc.path);
}

py::dict target_dict(const IkTarget& target) {
  py::dict d;
  d["bone"] = target.bone;
  d["position"] = row(target.position);
  d["pinned"] = target.pinned;
  return d;
}

}  // namespace

void bind_document(py::module_& m) {
  py::class_<PyDocument, std::shared_ptr<PyDocument>>(m, "Document", R"(A Kinema document: a rig and what the user authors on it.

Every edit goes through the editor's own commands: it is checked first (a bad
argument raises kinema.Error and changes nothing) and is one undo step.)")
      .def_static("open", [](const std::string& path) {
        auto d = std::make_shared<PyDocument>();
        py::gil_scoped_release unlocked;
        d->doc = open_document(path);
        return d;
      }, py::arg("path"), "Opens a .kinema file and the rig it names.")
      .def_static("new", [](const std::string& rig) {
        auto d = std::make_shared<PyDocument>();
        py::gil_scoped_release unlocked;
        d->doc = make_document(std::make_shared<const Model>(load_model(rig)));
        return d;
      }, py::arg("rig"), "A fresh document on a rig file: rest pose, the rig's clips and limits.")
      .def_property_readonly("path", [](const PyDocument& d) { return d.doc.path; }, "the .kinema file; empty until saved")
      .def_property_readonly("rig_path", [](const PyDocument& d) { return d.rig().path; })
      .def_property_readonly("bone_names", [](const PyDocument& d) {
        std::vector<std::string> names;
        for (const Bone& b : d.doc.state.skeleton) names.push_back(b.name);
        return names;
      })
      .def_property_readonly("clips", [](const PyDocument& d) {
        std::vector<std::string> names;
        for (const DocumentClip& c : d.doc.state.clips) names.push_back(c.name);
        return names;
      }, "the clips' names")
      .def_property("current_clip", [](const PyDocument& d) { return d.doc.state.current; },
                    [](PyDocument& d, const py::object& clip) { d.execute(choose_clip(clip_of(d, clip))); },
                    "index of the clip being edited; set it by name or index")
      .def_property("clip_length", [](const PyDocument& d) { return d.doc.state.clip().length; },
                    [](PyDocument& d, double seconds) { d.execute(set_clip_length(seconds)); },
                    "seconds, of the current clip")
      .def("add_clip", [](PyDocument& d, const std::string& name, double length) { d.execute(add_clip(name, length)); },
           py::arg("name"), py::arg("length") = 1.0, "adds an empty clip and makes it current")
      .def("rename_clip", [](PyDocument& d, const py::object& clip, const std::string& name) {
        d.execute(rename_clip(clip_of(d, clip), name));
      }, py::arg("clip"), py::arg("name"))
      .def("delete_clip", [](PyDocument& d, const py::object& clip) { d.execute(delete_clip(clip_of(d, clip))); },
           py::arg("clip"))
      .def_property("time", [](const PyDocument& d) { return d.doc.time; },
                    [](PyDocument& d, double t) {
                      if (!(t >= 0.0 && t <= d.doc.state.clip().length))
                        throw py::value_error("time must lie in [0, the clip's length]");
                      d.doc.time = t;
                    }, "the playhead, seconds")
      .def_property_readonly("angles", [](const PyDocument& d) {
        Eigen::MatrixXd out(d.doc.state.skeleton.size(), 3);
        for (std::size_t i = 0; i < d.doc.state.skeleton.size(); ++i) out.row(i) = d.doc.state.skeleton[i].xzx.transpose();
        return owning_array(std::move(out));
      }, "(#bones, 3) the user's angles, degrees (a keyed bone not posed since shows its track instead)")
      .def("set_angles", [](PyDocument& d, const py::object& bone, const py::object& xzx) {
        d.execute(set_angles(bone_of(d, bone), vector3(xzx, "angles")));
      }, py::arg("bone"), py::arg("angles"), "poses one bone (clamped into its limits)")
      .def("limits", [](const PyDocument& d, const py::object& bone) {
        const Bone& b = d.doc.state.skeleton[bone_of(d, bone)];
        return py::make_tuple(row(b.xzx_min), row(b.xzx_max));
      }, py::arg("bone"), "(min, max) degrees, ±inf where free")
      .def("set_limits", [](PyDocument& d, const py::object& bone, const py::object& lo, const py::object& hi) {
        d.execute(set_limits(bone_of(d, bone), vector3(lo, "min"), vector3(hi, "max")));
      }, py::arg("bone"), py::arg("min"), py::arg("max"))
      .def("keys", [](const PyDocument& d, const py::object& bone) {
        py::list out;
        if (const Track* track = find_track(d.doc.state, bone_of(d, bone)))
          for (const Keyframe& key : track->keys) out.append(py::make_tuple(key.first, row(key.second)));
        return out;
      }, py::arg("bone"), "the bone's keys in the current clip: [(time, angles (3,))]")
      .def("insert_key", [](PyDocument& d, const py::object& bone, double time, const py::object& xzx) {
        const int b = bone_of(d, bone);
        const Eigen::Vector3d angles = xzx.is_none() ? d.doc.state.skeleton[b].xzx : vector3(xzx, "angles");
        d.execute(insert_keys({b}, {angles}, time));
      }, py::arg("bone"), py::arg("time"), py::arg("angles") = py::none(),
         "keys the bone at time (its current angles unless given), replacing a key there")
      .def("delete_key", [](PyDocument& d, const py::object& bone, double time) {
        d.execute(delete_keys({KeyRef{bone_of(d, bone), time}}));
      }, py::arg("bone"), py::arg("time"))
      .def_property_readonly("morph_weights", [](const PyDocument& d) { return d.doc.state.morph_weights; },
                             "the user's morph weights: one list per mesh with targets, one weight per target")
      .def("set_morph_weight", [](PyDocument& d, const py::object& mesh, const py::object& target, double weight) {
        const auto [s, t] = morph_target_of(d.rig(), mesh, target);
        d.execute(set_morph_weight(s, t, weight));
      }, py::arg("mesh"), py::arg("target"), py::arg("weight"))
      .def("morph_keys", [](const PyDocument& d, const py::object& mesh, const py::object& target) {
        const auto [s, t] = morph_target_of(d.rig(), mesh, target);
        std::vector<std::pair<double, double>> keys;
        if (const MorphTrack* track = find_morph_track(d.doc.state, s, t))
          for (const WeightKey& key : track->keys) keys.emplace_back(key.first, key.second);
        return keys;
      }, py::arg("mesh"), py::arg("target"), "the target's keys in the current clip: [(time, weight)]")
      .def("insert_morph_key", [](PyDocument& d, const py::object& mesh, const py::object& target, double time,
                                  double weight) {
        const auto [s, t] = morph_target_of(d.rig(), mesh, target);
        d.execute(insert_morph_key(s, t, weight, time));
      }, py::arg("mesh"), py::arg("target"), py::arg("time"), py::arg("weight"))
      .def("delete_morph_key", [](PyDocument& d, const py::object& mesh, const py::object& target, double time) {
        const auto [s, t] = morph_target_of(d.rig(), mesh, target);
        d.execute(delete_morph_keys({MorphKeyRef{s, t, time}}));
      }, py::arg("mesh"), py::arg("target"), py::arg("time"))
      .def_property_readonly("targets", [](const PyDocument& d) {
        py::list out;
        for (const IkTarget& target : d.doc.state.targets) out.append(target_dict(target));
        return out;
      }, "IK targets: [{bone, position, pinned}]")
      .def("add_target", [](PyDocument& d, const py::object& bone, const py::object& position) {
        d.execute(add_ik_target(bone_of(d, bone), vector3(position, "position")));
      }, py::arg("bone"), py::arg("position"))
      .def("move_target", [](PyDocument& d, int index, const py::object& position) {
        d.execute(move_ik_target(index, vector3(position, "position")));
      }, py::arg("index"), py::arg("position"))
      .def("remove_target", [](PyDocument& d, int index) { d.execute(remove_ik_target(index)); }, py::arg("index"))
      .def("paint", [](PyDocument& d, const py::object& bone, const py::object& dabs, double radius, double strength,
                       const std::string& mode, const std::string& falloff, double value, const py::object& locked,
                       bool mirror) {
        const char* modes[] = {"add", "subtract", "set", "smooth"};
        const char* falloffs[] = {"smooth", "linear", "constant"};
        const auto m = std::find(std::begin(modes), std::end(modes), mode);
        const auto f = std::find(std::begin(falloffs), std::end(falloffs), falloff);
        if (m == std::end(modes)) throw py::value_error("mode is add, subtract, set or smooth, not " + mode);
        if (f == std::end(falloffs)) throw py::value_error("falloff is smooth, linear or constant, not " + falloff);
        WeightStroke stroke;
        stroke.bone = bone_of(d, bone);
        for (const py::handle& b : locked) stroke.locked.push_back(bone_of(d, b));
        stroke.mode = static_cast<BrushMode>(m - std::begin(modes));
        stroke.falloff = static_cast<BrushFalloff>(f - std::begin(falloffs));
        stroke.radius = radius;
        stroke.strength = strength;
        stroke.value = value;
        stroke.mirror = mirror;
        for (const py::handle& dab : dabs) stroke.dabs.push_back(vector3(dab, "each dab"));
        if (!d.surface || d.surface->rig != d.doc.rig) d.surface = paint_surface(d.doc.rig);
        d.execute(paint_weights(d.surface, stroke));
      }, py::arg("bone"), py::arg("dabs"), py::arg("radius"), py::arg("strength") = 0.5, py::arg("mode") = "add",
         py::arg("falloff") = "smooth", py::arg("value") = 1.0, py::arg("locked") = py::tuple(), py::arg("mirror") = false,
         "One brush stroke on a bone's weights, as the editor's Weight Paint: dabs are rest-space centres, the "
         "radius in model units; one undo step.")
      .def("weights", [](PyDocument& d, int vertex) {
        if (vertex < 0 || vertex >= d.rig().V.rows()) throw py::index_error("no vertex " + std::to_string(vertex));
        if (!d.doc.state.weights && (!d.surface || d.surface->rig != d.doc.rig)) d.surface = paint_surface(d.doc.rig);
        const std::shared_ptr<const PaintedWeights> table = d.doc.state.weights ? d.doc.state.weights : d.surface->rig_weights;
        std::vector<std::pair<int, double>> out;
        for (const Influence& influence : table->row(vertex)) out.emplace_back(influence.bone, influence.weight);
        return out;
      }, py::arg("vertex"), "A vertex's (bone, weight) pairs, painted or the rig's.")
      .def("retarget", [](PyDocument& d, const std::string& source_path, const py::object& clip, const py::object& map) {
        const Model source = open_rig_or_document(source_path).model;
        std::vector<std::string> clip_names;
        for (const Clip& c : source.clips) clip_names.push_back(c.name);
        if (clip_names.empty()) throw Error(source_path, "clips", "the file has no clip to retarget");
        const int k = clip.is_none() ? 0 : name_or_index(clip, clip_names, "clip", source_path);
        std::vector<int> bones = find_bone_map(d.doc.state.skeleton, source.skeleton);
        if (!map.is_none()) {
          std::vector<std::string> source_names;
          for (const Bone& b : source.skeleton) source_names.push_back(b.name);
          for (const auto& [target, from] : map.cast<py::dict>()) {
            const int t = bone_of(d, target);
            if (from.is_none()) {
              bones[t] = -1;
              continue;
            }
            const int s = name_or_index(from, source_names, "bone", source_path);
            std::replace(bones.begin(), bones.end(), s, -1);
            bones[t] = s;
          }
        }
        RetargetedClip out = retarget_clip(source, k, d.doc, bones, unused_clip_name(d.doc.state, clip_names[k]));
        d.execute(add_keyed_clip(out.clip));
        return out.clip.name;
      }, py::arg("source"), py::arg("clip") = py::none(), py::arg("map") = py::none(),
         "Adds a clip of another file played on this rig, as kinema retarget does (bones paired by name; map "
         "overrides pairs, {target bone: source bone or None}); one undo step. Returns the new clip's name.")
      .def("translation_keys", [](const PyDocument& d, const py::object& bone) {
        const int b = bone_of(d, bone);
        std::vector<std::pair<double, py::array>> out;
        for (const Track& track : d.doc.state.clip().translation_tracks)
          if (track.bone == b)
            for (const Keyframe& key : track.keys) out.emplace_back(key.first, row(key.second));
        return out;
      }, py::arg("bone"), "The current clip's joint offsets of a bone (root motion): (time, offset) pairs.")
      .def("bone", [](const PyDocument& d, const py::object& bone) {
        const Bone& b = d.doc.state.skeleton[bone_of(d, bone)];
        py::dict out;
        out["name"] = b.name;
        out["parent"] = b.parent;
        out["joint"] = row(b.rest_T.translation());
        out["tip"] = row(b.rest_T * Eigen::Vector3d(b.length, 0, 0));
        out["length"] = b.length;
        out["frame"] = owning_array(Eigen::MatrixXd(b.rest_T.linear()));
        return out;
      }, py::arg("bone"), "A bone's rest: {name, parent (-1 for a root), joint, tip, length, frame (3×3, its axes "
         "as columns, the first along the bone)}, in rest space.")
      .def("move_joint", [](PyDocument& d, const py::object& bone, const py::object& position) {
        d.execute(move_joint(bone_of(d, bone), vector3(position, "position")));
      }, py::arg("bone"), py::arg("position"), "Moves a bone's rest joint; its tip stays, a connected parent's tip follows.")
      .def("move_tip", [](PyDocument& d, const py::object& bone, const py::object& position) {
        d.execute(move_tip(bone_of(d, bone), vector3(position, "position")));
      }, py::arg("bone"), py::arg("position"), "Moves a bone's rest tip; its joint stays, connected children's joints follow.")
      .def("rename_bone", [](PyDocument& d, const py::object& bone, const std::string& name) {
        d.execute(rename_bone(bone_of(d, bone), name));
      }, py::arg("bone"), py::arg("name"))
      .def("add_bone", [](PyDocument& d, const py::object& parent, const py::object& joint, const py::object& tip,
                          const py::object& name) {
        const int p = parent.is_none() ? -1 : bone_of(d, parent);
        const std::string wanted = name.is_none() ? unused_bone_name(d.doc.state.skeleton, "bone") : name.cast<std::string>();
        d.execute(add_bone(p, vector3(joint, "joint"), vector3(tip, "tip"), wanted));
        return static_cast<int>(d.doc.state.skeleton.size()) - 1;
      }, py::arg("parent"), py::arg("joint"), py::arg("tip"), py::arg("name") = py::none(),
         "Adds a bone from joint to tip under parent (None: a root); it skins nothing until bound. Returns its index.")
      .def("delete_bone", [](PyDocument& d, const py::object& bone) {
        d.execute(delete_bone(bone_of(d, bone), d.doc.rig));
      }, py::arg("bone"), "Deletes a bone, the rig's too: its children and its weights go to its parent (a root's to its first child).")
      .def("reparent_bone", [](PyDocument& d, const py::object& bone, const py::object& parent) {
        d.execute(reparent_bone(bone_of(d, bone), parent.is_none() ? -1 : bone_of(d, parent)));
      }, py::arg("bone"), py::arg("parent"), "Puts a bone under another (None: a root); it stays where it is.")
      .def("symmetrise", [](PyDocument& d, const py::object& bones) {
        std::vector<int> chosen;
        for (const py::handle& b : bones) chosen.push_back(bone_of(d, b));
        d.execute(symmetrise_bones(chosen));
      }, py::arg("bones"), "Mirrors bones across x = 0 onto the other side's by their .L/.R names, adding the "
         "missing ones, as the editor's Symmetrise.")
      .def("undo", [](PyDocument& d) { return d.history.undo(d.doc.state); }, "undoes the last edit; False when none")
      .def("redo", [](PyDocument& d) { return d.history.redo(d.doc.state); })
      .def_property_readonly("dirty", [](const PyDocument& d) { return d.history.dirty(); }, "unsaved edits")
      .def("save", [](PyDocument& d, const py::object& path) {
        const std::string to = path.is_none() ? d.doc.path : py::str(path).cast<std::string>();
        if (to.empty()) throw py::value_error("the document has no file yet: save(path)");
        save_document(d.doc, to);
        d.history.mark_saved();
      }, py::arg("path") = py::none(), "writes the .kinema file whole or not at all")
      .def("export", [](const PyDocument& d, const std::string& path, const py::object& clip, double fps,
                        const py::object& compress) {
        if (fps < 1.0 || fps > 1000.0) throw py::value_error("fps must lie in [1, 1000]");
        GltfCompression compression = GltfCompression::None;
        if (!compress.is_none()) {
          if (compress.cast<std::string>() != "meshopt")
            throw py::value_error("compress must be None or \"meshopt\" (Kinema writes meshopt, which is lossless)");
          compression = GltfCompression::Meshopt;
        }
        const Model model = document_model(d.doc);
        std::vector<int> clips;
        if (clip.is_none()) {
          for (std::size_t k = 0; k < model.clips.size(); ++k) clips.push_back(static_cast<int>(k));
        } else {
          clips.push_back(clip_of(d, clip));
        }
        py::gil_scoped_release unlocked;
        return export_gltf(model, clips, fps, path, gltf_export_source(model, d.rig().path), compression).left_out;
      }, py::arg("path"), py::arg("clip") = py::none(), py::arg("fps") = 60.0, py::arg("compress") = py::none(),
         "writes glTF 2.0 as kinema export does (compress=\"meshopt\": as --compress meshopt); returns what it "
         "left out (one line per kind)")
      .def("rig", [](const PyDocument& d) {
        auto rig = std::make_shared<Rig>();
        rig->file = std::make_shared<const OpenedFile>(opened_document(d.doc));
        return rig;
      }, "the document as it is now, as a kinema.Rig posed by default as the editor shows it")
      .def("__repr__", [](const PyDocument& d) {
        return "<kinema.Document \"" + d.doc.path + "\" on \"" + d.rig().path + "\">";
      });
}

}  // namespace kinema::python
