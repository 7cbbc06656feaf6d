// kinema.Rig: a rig or a document as loaded, its arrays (read-only numpy views
// of the engine's own where its layout allows), and what the command line does
// with it: pose, tips, ik, render, playblast.
#include <chrono>
#include <cmath>

#include "bindings.h"
#include "kinema/document/morph_names.h"
#include "kinema/gpu/model_renderer.h"
#include "kinema/gpu/offscreen_target.h"
#include "kinema/runtime/copy_skeleton_at.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/ik_job.h"
#include "kinema/runtime/transformed_tips.h"
#include "kinema/video/playblast.h"

namespace kinema::python {
namespace {

// The clip a call names (None: a document's current clip, else clip 0, else
// none), by name or index; -1 for none.
int clip_index(const Rig& rig, const py::object& clip) {
  const Model& model = rig.model();
  if (clip.is_none()) return rig.file->current_clip >= 0 ? rig.file->current_clip : model.clips.empty() ? -1 : 0;
  std::vector<std::string> names;
  for (const Clip& c : model.clips) names.push_back(c.name);
  return name_or_index(clip, names, "clip", model.path);
}

// angles: (#bones, 3) degrees in place of a clip.
Skeleton posed_skeleton(const Model& model, const py::object& angles) {
  const std::vector<Eigen::Vector3d> rows = rows3(angles, "angles");
  if (rows.size() != model.skeleton.size())
    throw py::value_error("angles has " + std::to_string(rows.size()) + " rows, the rig has " +
                          std::to_string(model.skeleton.size()) + " bones");
  Skeleton posed = model.skeleton;
  for (std::size_t i = 0; i < rows.size(); ++i) posed[i].xzx = rows[i];
  return posed;
}

// morphs: {mesh: {target: weight}}, mesh and target by name or index, on top of the pose's weights.
void apply_morphs(const Model& model, const py::object& morphs, MorphWeights& weights) {
  if (morphs.is_none()) return;
  for (const auto& [mesh, targets] : morphs.cast<py::dict>())
    for (const auto& [target, weight] : targets.cast<py::dict>()) {
      const auto [s, t] = morph_target_of(model, mesh, target);
      const double w = weight.cast<double>();
      if (!std::isfinite(w)) throw py::value_error("morphs: the weight of " + std::string(py::str(target)) + " is not finite");
      weights[s][t] = w;
    }
}

// The pose a call asks for, by the command line's rules: angles exclude time
// and clip; a document with neither is posed as its editor showed it.
ModelPose requested_pose(const Rig& rig, const py::object& time, const py::object& clip, const py::object& angles,
                         const py::object& morphs) {
  const Model& model = rig.model();
  ModelPose pose;
  if (!angles.is_none()) {
    if (!time.is_none() || !clip.is_none())
      throw py::value_error("angles give the whole pose; they cannot be combined with time or clip");
    pose = model_pose_of(model, posed_skeleton(model, angles));
  } else if (rig.file->saved && time.is_none() && clip.is_none()) {
    pose = *rig.file->saved;
  } else {
    const double t = time.is_none() ? 0.0 : time.cast<double>();
    if (!std::isfinite(t)) throw py::value_error("time must be finite");
    pose = model_pose_at(model, clip_index(rig, clip), t);
  }
  apply_morphs(model, morphs, pose.morphs);
  return pose;
}

SkinningMethod skinning_method(const std::string& name) {
  SkinningMethod method = SkinningMethod::Lbs;
  if (!parse_skinning_method(name, method)) throw py::value_error("skinning must be \"lbs\" or \"dqs\", not \"" + name + "\"");
  return method;
}

std::shared_ptr<Gpu> gpu_or_default(const std::shared_ptr<Gpu>& gpu) { return gpu ? gpu : default_gpu(); }

// (#V, 3) float32 array that owns the floats (no copy).
py::array float_rows(std::vector<float>&& values) {
  const py::ssize_t rows = static_cast<py::ssize_t>(values.size() / 3);
  return owning_array(std::move(values), {rows, py::ssize_t(3)});
}

py::object pose(Rig& rig, const py::object& time, const py::object& clip, const py::object& angles,
                const py::object& morphs, const std::string& skinning, const std::string& device,
                const std::shared_ptr<Gpu>& gpu, bool normals) {
  const SkinningMethod method = skinning_method(skinning);
  const ModelPose chosen = requested_pose(rig, time, clip, angles, morphs);
  const Model& model = rig.model();
  if (device == "cpu") {
    Eigen::MatrixXd U, NU;
    {
      py::gil_scoped_release unlocked;
      posed_mesh(model, chosen, method, U, normals ? &NU : nullptr);
    }
    if (!normals) return owning_array(std::move(U));
    return py::make_tuple(owning_array(std::move(U)), owning_array(std::move(NU)));
  }
  if (device != "gpu") throw py::value_error("device must be \"cpu\" or \"gpu\", not \"" + device + "\"");
  const std::shared_ptr<Gpu> on = gpu_or_default(gpu);
  std::vector<float> positions, vertex_normals;
  {
    py::gil_scoped_release unlocked;
    std::lock_guard<std::mutex> rig_lock(rig.skinner_mutex);
    std::lock_guard<std::mutex> gpu_lock(on->mutex);
    if (rig.skinner_gpu != on) {
      rig.skinner.reset();
      rig.skinner = std::make_unique<gpu::GpuSkinner>(on->context);
      rig.skinner->upload_model(model);
      rig.skinner_gpu = on;
    }
    if (!model.morphs.empty()) rig.skinner->update_morph_weights(chosen.morphs);
    rig.skinner->set_method(method);
    rig.skinner->skin(chosen.T);
    rig.skinner->read_back(positions, vertex_normals);
  }
  if (!normals) return float_rows(std::move(positions));
  return py::make_tuple(float_rows(std::move(positions)), float_rows(std::move(vertex_normals)));
}

py::array tips(const Rig& rig, const py::object& time, const py::object& clip, const py::object& angles) {
  const ModelPose chosen = requested_pose(rig, time, clip, angles, py::none());
  const Skeleton& bones = rig.model().skeleton;
  Eigen::MatrixXd tips(bones.size(), 3);
  for (std::size_t i = 0; i < bones.size(); ++i) tips.row(i) = (chosen.T[i] * rest_tip(bones[i])).transpose();
  return owning_array(std::move(tips));
}

// Per-target options ({bone: value}) as IkJob's effector lists.
Eigen::Index effector_of(const IkJob& job, int bone, const char* option, std::vector<bool>& taken) {
  for (Eigen::Index e = 0; e < job.effectors.size(); ++e)
    if (job.effectors(e) == bone) {
      if (taken[e]) throw py::value_error(std::string(option) + ": bone " + std::to_string(bone) + " given twice");
      taken[e] = true;
      return e;
    }
  throw py::value_error(std::string(option) + ": bone " + std::to_string(bone) + " has no target");
}

std::vector<double> numbers(const py::handle& value, std::size_t count, const char* what) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array || array.size() != static_cast<py::ssize_t>(count))
    throw py::value_error(std::string(what) + " expects " + std::to_string(count) + " numbers");
  std::vector<double> out(array.data(), array.data() + count);
  for (const double x : out)
    if (!std::isfinite(x)) throw py::value_error(std::string(what) + " expects finite numbers");
  return out;
}

py::dict ik(const Rig& rig, const py::dict& targets, const py::dict& orient, const py::dict& pole,
            const py::dict& chain, const py::dict& weights, const std::string& solver, int max_iterations,
            const py::object& angles) {
  const Model& model = rig.model();
  if (targets.empty()) throw py::value_error("ik needs at least one target {bone: (x, y, z)}");
  const Skeleton start = !angles.is_none() ? posed_skeleton(model, angles)
                         : rig.file->saved ? rig.file->saved->skeleton  // a document starts from its pose
                                           : model.skeleton;
  const Eigen::Index k = static_cast<Eigen::Index>(targets.size());
  IkJob job;
  job.skeleton = &start;
  job.effectors.resize(k);
  job.targets.resize(3 * k);
  Eigen::Index e = 0;
  for (const auto& [bone, goal] : targets) {
    job.effectors(e) = bone_index(model, bone);
    const auto xyz = numbers(goal, 3, "targets");
    job.targets.segment<3>(3 * e) = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    ++e;
  }
  std::vector<bool> oriented(k, false), poled(k, false), chained(k, false), weighted(k, false);
  for (const auto& [bone, q] : orient) {
    const Eigen::Index at = effector_of(job, bone_index(model, bone), "orient", oriented);
    const auto wxyz = numbers(q, 4, "orient");
    job.oriented.conservativeResize(job.oriented.size() + 1);
    job.oriented(job.oriented.size() - 1) = static_cast<int>(at);
    job.orientations.conservativeResize(job.orientations.size() + 4);
    job.orientations.tail<4>() = Eigen::Vector4d(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
  }
  for (const auto& [bone, point] : pole) {
    const Eigen::Index at = effector_of(job, bone_index(model, bone), "pole", poled);
    const auto xyz = numbers(point, 3, "pole");
    job.poled.conservativeResize(job.poled.size() + 1);
    job.poled(job.poled.size() - 1) = static_cast<int>(at);
    job.poles.conservativeResize(job.poles.size() + 3);
    job.poles.tail<3>() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  }
  for (const auto& [bone, n] : chain) {
    const Eigen::Index at = effector_of(job, bone_index(model, bone), "chain", chained);
    if (job.chain_lengths.size() == 0) job.chain_lengths = Eigen::VectorXi::Zero(k);
    job.chain_lengths(at) = n.cast<int>();
  }
  for (const auto& [bone, w] : weights) {
    const Eigen::Index at = effector_of(job, bone_index(model, bone), "weights", weighted);
    if (job.weights.size() == 0) job.weights = Eigen::VectorXd::Ones(2 * k);
    const bool pair = py::isinstance<py::sequence>(w);
    const auto values = numbers(w, pair ? 2 : 1, "weights");
    job.weights(2 * at) = values[0];
    if (pair) job.weights(2 * at + 1) = values[1];
  }
  job.solver = solver;
  job.max_iterations = max_iterations;
  try {
    job.Validate();
  } catch (const Error& error) {
    throw py::value_error(error.problem());
  }
  double seconds = 0.0;
  {
    py::gil_scoped_release unlocked;
    const auto begin = std::chrono::steady_clock::now();
    job.Run();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  }
  const Skeleton solved = copy_skeleton_at(start, job.angles);
  const Eigen::VectorXd tip_positions = transformed_tips(solved, job.effectors);
  Eigen::MatrixXd solved_angles(solved.size(), 3), solved_tips(k, 3);
  for (std::size_t i = 0; i < solved.size(); ++i) solved_angles.row(i) = solved[i].xzx.transpose();
  py::list effectors;
  for (Eigen::Index at = 0; at < k; ++at) {
    solved_tips.row(at) = tip_positions.segment<3>(3 * at).transpose();
    py::dict effector;
    effector["bone"] = job.effectors(at);
    effector["position_error"] = job.position_errors(at);
    effector["orientation_error_deg"] = std::isnan(job.orientation_errors_deg(at))
                                            ? py::object(py::none())
                                            : py::object(py::float_(job.orientation_errors_deg(at)));
    effectors.append(effector);
  }
  py::dict result;
  result["angles"] = owning_array(std::move(solved_angles));
  result["tips"] = owning_array(std::move(solved_tips));
  result["effectors"] = effectors;
  result["objective"] = job.objective;
  result["iterations"] = job.iterations;
  result["converged"] = job.converged;
  result["seconds"] = seconds;
  result["solver"] = job.solver;
  return result;
}

// camera = {"yaw": degrees, "pitch": degrees, "distance": model units, "fov": degrees} (each optional).
gpu::RenderOptions render_options(const py::dict& camera, const std::string& skinning, bool weights, bool clay,
                                  bool wireframe, bool bones, bool grid) {
  gpu::RenderOptions options;
  options.method = skinning_method(skinning);
  for (const auto& [key, value] : camera) {
    const std::string name = py::str(key);
    const float number = value.cast<float>();
    if (!std::isfinite(number)) throw py::value_error("camera " + name + " must be finite");
    if (name == "yaw") {
      options.orbit.yaw_degrees = number;
    } else if (name == "pitch") {
      if (number < -90.0f || number > 90.0f) throw py::value_error("camera pitch must lie in [-90, 90] degrees");
      options.orbit.pitch_degrees = number;
    } else if (name == "distance") {
      if (!(number > 0.0f)) throw py::value_error("camera distance must be positive");
      options.orbit.distance = number;
    } else if (name == "fov") {
      if (!(number > 0.0f && number < 180.0f)) throw py::value_error("camera fov must lie in (0, 180) degrees");
      options.orbit.fov_degrees = number;
    } else {
      throw py::value_error("camera has yaw, pitch, distance and fov, not \"" + name + "\"");
    }
  }
  options.weight_colours = weights;
  options.materials = !clay;
  options.wireframe = wireframe;
  options.show_bones = bones;
  options.show_grid = grid;
  return options;
}

constexpr int kMaxSide = 8192;  // as `kinema render --size`

void check_size(const std::pair<int, int>& size) {
  if (size.first < 1 || size.second < 1 || size.first > kMaxSide || size.second > kMaxSide)
    throw py::value_error("size: each side must be 1.." + std::to_string(kMaxSide) + " pixels");
}

py::object render(const Rig& rig, const py::object& path, const py::object& time, const py::object& clip,
                  const py::object& angles, const py::object& morphs, const std::pair<int, int>& size,
                  const py::dict& camera, const std::string& skinning, bool weights, bool clay, bool wireframe,
                  bool bones, bool grid, const std::shared_ptr<Gpu>& gpu) {
  check_size(size);
  gpu::RenderOptions options = render_options(camera, skinning, weights, clay, wireframe, bones, grid);
  const ModelPose chosen = requested_pose(rig, time, clip, angles, morphs);
  const std::optional<std::string> out = path.is_none() ? std::nullopt : std::optional(py::str(path).cast<std::string>());
  const std::shared_ptr<Gpu> on = gpu_or_default(gpu);
  gpu::Image image;
  {
    py::gil_scoped_release unlocked;
    std::lock_guard<std::mutex> lock(on->mutex);
    gpu::ModelRenderer renderer(on->context, rig.model(), std::uint32_t(size.first), std::uint32_t(size.second));
    if (!rig.model().morphs.empty()) renderer.skinner().update_morph_weights(chosen.morphs);
    options.framed = renderer.skinned_box(chosen.skeleton, chosen.T, options.method);
    image = renderer.render(chosen.skeleton, chosen.T, options);
    if (out) gpu::write_png(*out, image);
  }
  if (out) return py::none();
  return owning_array(std::move(image.rgba), {py::ssize_t(image.height), py::ssize_t(image.width), py::ssize_t(4)});
}

std::string playblast(const Rig& rig, const std::string& path, const py::object& clip, const py::object& frames,
                      double fps, const std::pair<int, int>& size, const py::dict& camera, const std::string& skinning,
                      bool weights, bool clay, bool wireframe, bool bones, bool grid, const std::shared_ptr<Gpu>& gpu) {
  check_size(size);
  if (!(fps > 0.0 && fps <= 1000.0)) throw py::value_error("fps must lie in (0, 1000]");
  const gpu::RenderOptions options = render_options(camera, skinning, weights, clay, wireframe, bones, grid);
  const Model& model = rig.model();
  const int k = clip_index(rig, clip);
  if (k < 0) throw Error(model.path, "playblast", "the file has no animation clip to render frames of");
  const Clip& chosen = model.clips[k];
  const int count = frames.is_none() ? video::frames_at(chosen.duration(), fps) : frames.cast<int>();
  if (count < 1 || count > video::kMaxPlayblastFrames)
    throw py::value_error("frames must be 1 to " + std::to_string(video::kMaxPlayblastFrames));
  const std::shared_ptr<Gpu> on = gpu_or_default(gpu);
  py::gil_scoped_release unlocked;
  std::lock_guard<std::mutex> lock(on->mutex);
  return video::playblast(on->context, model, k, chosen.start(), chosen.end(), count, fps, std::uint32_t(size.first),
                          std::uint32_t(size.second), options, path);
}

// The skinning weights as (vertex, bone, weight) triples by vertex: a course
// rig's own dense columns, a glTF rig's influences as loaded; zeros left out.
struct WeightTriples {
  Eigen::VectorXi vertices, bones;
  Eigen::VectorXd weights;
};

WeightTriples weight_triples(const Model& model) {
  std::vector<int> vertices, bones;
  std::vector<double> weights;
  const auto add = [&](Eigen::Index v, Eigen::Index b, double w) {
    if (w != 0.0) vertices.push_back(int(v)), bones.push_back(int(b)), weights.push_back(w);
  };
  const Eigen::Index bone_count = static_cast<Eigen::Index>(model.skeleton.size());
  if (model.W.size() > 0) {
    for (Eigen::Index v = 0; v < model.W.rows(); ++v)
      for (Eigen::Index b = 0; b < bone_count; ++b)
        if (model.skeleton[b].weight_index >= 0) add(v, b, model.W(v, model.skeleton[b].weight_index));
  } else {
    const CompactSkin& skin = model.skin;
    for (std::size_t slot = 0; slot < skin.weights.size(); ++slot)
      if (skin.bones()[slot] < bone_count)  // #bones is the identity of a vertex without weights
        add(Eigen::Index(slot / skin.influences), skin.bones()[slot], skin.weights[slot]);
  }
  WeightTriples triples;
  triples.vertices = Eigen::Map<const Eigen::VectorXi>(vertices.data(), Eigen::Index(vertices.size()));
  triples.bones = Eigen::Map<const Eigen::VectorXi>(bones.data(), Eigen::Index(bones.size()));
  triples.weights = Eigen::Map<const Eigen::VectorXd>(weights.data(), Eigen::Index(weights.size()));
  return triples;
}

py::array dense_weights(const Rig& rig) {
  const Model& model = rig.model();
  WeightTriples triples;
  {
    py::gil_scoped_release unlocked;
    triples = weight_triples(model);
  }
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(model.V.rows(), Eigen::Index(model.skeleton.size()));
  for (Eigen::Index k = 0; k < triples.weights.size(); ++k) W(triples.vertices(k), triples.bones(k)) += triples.weights(k);
  return owning_array(std::move(W));
}

py::tuple sparse_weights(const Rig& rig) {
  WeightTriples triples;
  {
    py::gil_scoped_release unlocked;
    triples = weight_triples(rig.model());
  }
  const auto flat = [](py::array a) { return a.attr("reshape")(-1); };
  return py::make_tuple(flat(owning_array(std::move(triples.vertices))), flat(owning_array(std::move(triples.bones))),
                        flat(owning_array(std::move(triples.weights))));
}

py::array per_bone(const Rig& rig, const std::function<Eigen::Vector3d(const Bone&)>& value) {
  const Skeleton& bones = rig.model().skeleton;
  Eigen::MatrixXd out(bones.size(), 3);
  for (std::size_t i = 0; i < bones.size(); ++i) out.row(i) = value(bones[i]).transpose();
  return owning_array(std::move(out));
}

}  // namespace

int name_or_index(const py::handle& given, const std::vector<std::string>& names, const std::string& what,
                  const std::string& where) {
  if (py::isinstance<py::str>(given)) {
    const std::string name = given.cast<std::string>();
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    throw py::value_error("no " + what + " named \"" + name + "\" in " + where);
  }
  const long index = given.cast<long>();
  if (index < 0 || index >= static_cast<long>(names.size()))
    throw py::value_error("no " + what + " " + std::to_string(index) + " in " + where + " (it has " +
                          std::to_string(names.size()) + ")");
  return static_cast<int>(index);
}

std::pair<int, int> morph_target_of(const Model& model, const py::handle& mesh, const py::handle& target) {
  const std::string mesh_text = py::str(mesh), target_text = py::str(target);
  const int s = morph_set_index(model.morphs, mesh_text);
  if (s < 0)
    throw py::value_error("no mesh with morph targets named or numbered \"" + mesh_text + "\" in " + model.path +
                          " (it has " + std::to_string(model.morphs.size()) + ")");
  const int t = morph_target_index(model.morphs[s], target_text);
  if (t < 0)
    throw py::value_error("mesh " + model.morphs[s].name + " has no morph target named \"" + target_text +
                          "\" nor numbered so (it has " + std::to_string(model.morphs[s].targets.size()) + ")");
  return {s, t};
}

int bone_index(const Model& model, const py::handle& bone) {
  std::vector<std::string> names;
  for (const Bone& b : model.skeleton) names.push_back(b.name);
  return name_or_index(bone, names, "bone", model.path);
}

std::vector<Eigen::Vector3d> rows3(const py::handle& value, const char* what) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array || array.ndim() != 2 || array.shape(1) != 3)
    throw py::value_error(std::string(what) + " must be an (n, 3) array of numbers");
  std::vector<Eigen::Vector3d> rows(array.shape(0));
  const auto a = array.unchecked<2>();
  for (py::ssize_t i = 0; i < array.shape(0); ++i) {
    rows[i] = Eigen::Vector3d(a(i, 0), a(i, 1), a(i, 2));
    if (!rows[i].allFinite()) throw py::value_error(std::string(what) + " row " + std::to_string(i) + " is not finite");
  }
  return rows;
}

void bind_rig(py::module_& m) {
  py::class_<Clip>(m, "Clip", "An animation clip of a rig: its name and the time range it plays.")
      .def_readonly("name", &Clip::name)
      .def_property_readonly("start", &Clip::start, "first time it plays, seconds")
      .def_property_readonly("end", &Clip::end, "last time it plays, seconds")
      .def_property_readonly("duration", &Clip::duration, "end - start, seconds")
      .def("__repr__", [](const Clip& c) {
        return "<kinema.Clip \"" + c.name + "\" " + std::to_string(c.start()) + ".." + std::to_string(c.end()) + " s>";
      });

  py::class_<Rig, std::shared_ptr<Rig>>(m, "Rig", R"(A rig or a document as loaded by kinema.load(); never changes.

Arrays of the mesh are read-only views of Kinema's own memory (no copy).
Posing calls release the GIL, so threads may pose one rig at once.)")
      .def_property_readonly("path", [](const Rig& r) { return r.model().path; }, "the file it was loaded from")
      .def_property_readonly("format", [](const Rig& r) { return r.model().format; }, "\"course\" or \"gltf\"")
      .def_property_readonly("rig_path", [](const Rig& r) { return r.file->rig; },
                             "a document's rig file; empty for a rig")
      .def_property_readonly("bone_names", [](const Rig& r) {
        std::vector<std::string> names;
        for (const Bone& b : r.model().skeleton) names.push_back(b.name);
        return names;
      })
      .def_property_readonly("parents", [](const Rig& r) {
        Eigen::VectorXi parents(r.model().skeleton.size());
        for (std::size_t i = 0; i < r.model().skeleton.size(); ++i) parents(i) = r.model().skeleton[i].parent;
        return py::array(owning_array(Eigen::MatrixXi(parents))).attr("reshape")(-1);
      }, "(#bones,) int32 parent index, -1 for a root")
      .def_property_readonly("rest_transforms", [](const Rig& r) {
        const Skeleton& bones = r.model().skeleton;
        py::array_t<double> out({py::ssize_t(bones.size()), py::ssize_t(4), py::ssize_t(4)});
        auto o = out.mutable_unchecked<3>();
        for (std::size_t i = 0; i < bones.size(); ++i)
          for (int row = 0; row < 4; ++row)
            for (int col = 0; col < 4; ++col) o(i, row, col) = bones[i].rest_T.matrix()(row, col);
        return out;
      }, "(#bones, 4, 4) float64 rest_T: canonical -> rest space")
      .def_property_readonly("lengths", [](const Rig& r) {
        Eigen::MatrixXd out(r.model().skeleton.size(), 1);
        for (std::size_t i = 0; i < r.model().skeleton.size(); ++i) out(i, 0) = r.model().skeleton[i].length;
        return py::array(owning_array(std::move(out))).attr("reshape")(-1);
      }, "(#bones,) float64 bone lengths, model units")
      .def_property_readonly("angles", [](const Rig& r) { return per_bone(r, [](const Bone& b) { return b.xzx; }); },
                             "(#bones, 3) float64 the rig's own angles, degrees (twist, bend, twist)")
      .def_property_readonly("limits", [](const Rig& r) {
        return py::make_tuple(per_bone(r, [](const Bone& b) { return b.xzx_min; }),
                              per_bone(r, [](const Bone& b) { return b.xzx_max; }));
      }, "(min, max): (#bones, 3) float64 joint limits in degrees, ±inf where free")
      .def_property_readonly("vertices", [](py::object self) { return view_of(self.cast<Rig&>().model().V, self); },
                             "(#V, 3) float64 rest positions, a read-only view")
      .def_property_readonly("normals", [](py::object self) { return view_of(self.cast<Rig&>().model().N, self); },
                             "(#V, 3) float64 unit rest normals, a read-only view")
      .def_property_readonly("faces", [](py::object self) { return view_of(self.cast<Rig&>().model().F, self); },
                             "(#F, 3) int32 triangles, 0-based, a read-only view")
      .def_property_readonly("uv", [](py::object self) -> py::object {
        const Model& model = self.cast<Rig&>().model();
        if (model.UV.size() == 0) return py::none();
        return view_of(model.UV, self);
      }, "(#V, 2) float64 TEXCOORD_0 or None, a read-only view")
      .def("weights", &dense_weights, "(#V, #bones) float64 skinning weights (a course rig's own; a glTF rig's as loaded)")
      .def("sparse_weights", &sparse_weights,
           "(vertex, bone, weight): the non-zero weights as int32, int32 and float64 arrays")
      .def_property_readonly("clips", [](const Rig& r) { return r.model().clips; }, "list of kinema.Clip")
      .def_property_readonly("materials", [](const Rig& r) {
        py::list out;
        for (const Material& material : r.model().materials) {
          py::dict d;
          d["name"] = material.name;
          d["base_colour"] = owning_array(Eigen::MatrixXd(material.base_colour)).attr("reshape")(4);
          d["base_colour_texture"] = material.base_colour_texture;
          d["metallic"] = material.metallic;
          d["roughness"] = material.roughness;
          out.append(d);
        }
        return out;
      }, "list of dicts: name, base_colour (4,) linear RGBA, base_colour_texture (index or -1), metallic, roughness")
      .def_property_readonly("morph_targets", [](const Rig& r) {
        py::list out;
        for (const MorphSet& set : r.model().morphs) {
          py::dict d;
          std::vector<std::string> names;
          for (const MorphTarget& t : set.targets) names.push_back(t.name);
          d["mesh"] = set.name;
          d["targets"] = names;
          d["default_weights"] = set.default_weights;
          d["first_vertex"] = set.first_vertex;
          d["vertex_count"] = set.vertex_count;
          out.append(d);
        }
        return out;
      }, "list of dicts per mesh with morph targets: mesh, targets (names), default_weights, first_vertex, vertex_count")
      .def_property_readonly("not_used", [](const Rig& r) { return r.model().unkept; },
                             "what the file holds that Kinema reads past (kinema info's \"not used\")")
      .def("pose", &pose, py::arg("time") = py::none(), py::arg("clip") = py::none(), py::arg("angles") = py::none(),
           py::arg("morphs") = py::none(), py::arg("skinning") = "lbs", py::arg("device") = "cpu",
           py::arg("gpu") = nullptr, py::arg("normals") = false,
           R"(The skinned mesh in pose space, as kinema pose writes it.

time, clip: seconds into a clip (name or index; default a document's current
clip, else 0); angles: (#bones, 3) degrees in place of a clip; a document
given none of them is posed as its editor showed it. morphs: {mesh: {target:
weight}} on top of the pose's weights. skinning: "lbs" or "dqs".
device "cpu": float64, double-precision reference; "gpu": float32 from the
Vulkan compute shader on `gpu` (default kinema.Gpu.default()).
Returns (#V, 3) positions, or (positions, normals) with normals=True.)")
      .def("tips", &tips, py::arg("time") = py::none(), py::arg("clip") = py::none(), py::arg("angles") = py::none(),
           "(#bones, 3) float64 every bone's tip in pose space (kinema tips)")
      .def("ik", &ik, py::arg("targets"), py::arg("orient") = py::dict(), py::arg("pole") = py::dict(),
           py::arg("chain") = py::dict(), py::arg("weights") = py::dict(), py::arg("solver") = "lm",
           py::arg("max_iterations") = 100, py::arg("angles") = py::none(),
           R"(Inverse kinematics, as kinema ik: moves the tips of the target bones to the goals within the limits.

targets {bone: (x, y, z)}; orient {bone: (w, x, y, z)}; pole {bone: (x, y, z)};
chain {bone: N}; weights {bone: position or (position, rotation)}; each names a
target bone. solver "lm", "pgd" or "pgd-analytic". Starts from angles, else a
document's pose, else the rest angles. Returns R.json's report as a dict:
angles (#bones, 3), tips (#targets, 3), effectors, objective, iterations,
converged, seconds, solver.)")
      .def("render", &render, py::arg("path") = py::none(), py::arg("time") = py::none(),
           py::arg("clip") = py::none(), py::arg("angles") = py::none(), py::arg("morphs") = py::none(),
           py::arg("size") = std::pair<int, int>(800, 600), py::arg("camera") = py::dict(),
           py::arg("skinning") = "lbs", py::arg("weights") = false, py::arg("clay") = false,
           py::arg("wireframe") = false, py::arg("bones") = true, py::arg("grid") = true, py::arg("gpu") = nullptr,
           R"(Renders the pose headless on the GPU (kinema render): to a PNG at path, or
returned as a (height, width, 4) uint8 array when path is None. camera: {yaw,
pitch, distance, fov}; size: (width, height).)")
      .def("playblast", &playblast, py::arg("path"), py::arg("clip") = py::none(), py::arg("frames") = py::none(),
           py::arg("fps") = 30.0, py::arg("size") = std::pair<int, int>(800, 600), py::arg("camera") = py::dict(),
           py::arg("skinning") = "lbs", py::arg("weights") = false, py::arg("clay") = false,
           py::arg("wireframe") = false, py::arg("bones") = true, py::arg("grid") = true, py::arg("gpu") = nullptr,
           "Renders a clip's frames to X.mp4, X.gif or DIR/ (PNG frames), as kinema render --frames; returns what it\n"
           "wrote, as the command line says it: \"PATH (N frames, WxH, FORMAT, FPS fps)\".")
      .def("__repr__", [](const Rig& r) {
        return "<kinema.Rig \"" + r.model().path + "\": " + std::to_string(r.model().skeleton.size()) + " bones, " +
               std::to_string(r.model().V.rows()) + " vertices, " + std::to_string(r.model().clips.size()) + " clips>";
      });
}

}  // namespace kinema::python
