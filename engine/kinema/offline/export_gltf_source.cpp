// The export of a glTF source (export_gltf.h, "From the source"): the source
// document's JSON with only what Kinema owns replaced.
#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <limits>
#include <string_view>
#include <set>
#include <tiny_gltf.h>

#include "kinema/offline/export_gltf.h"
#include "kinema/offline/export_gltf_parts.h"
#include "kinema/offline/gltf_document.h"
#include "kinema/offline/gltf_rig_nodes.h"
#include "kinema/runtime/error.h"
#include "kinema/runtime/pose_at.h"

namespace kinema {

namespace {

using namespace gltf_export;

std::string at(const std::string& list, std::size_t i) { return list + "[" + std::to_string(i) + "]"; }

// The source as export reads it: its JSON to edit, its buffers and images as
// parsed (external files already read within their folder), and how its
// nodes carry the rig.
struct Source {
  std::string path;
  json doc;
  tinygltf::Model gltf;
  TransformAnimation nodes;
  std::vector<int> node_bone;  // #nodes, the first bone on each node, or -1
  std::vector<int> order;      // nodes, parents first
  std::vector<std::string> decoded;  // the mesh compression the file used
};

Source read_source(const std::string& path, const Model& m) {
  Source src;
  src.path = path;
  // One read: the model and the JSON it came from (decoded once, if compressed).
  std::string json_text;
  src.gltf = parse_gltf_document(path, &src.decoded, &json_text);
  try {
    src.doc = json::parse(json_text);
  } catch (const json::exception& e) {
    throw Error(path, "", std::string("not valid JSON: ") + e.what());
  }
  GltfRigNodes rig = gltf_rig_nodes(path, src.gltf);
  src.nodes = std::move(rig.nodes);
  src.order = std::move(rig.order);
  const std::size_t nodes = src.nodes.node_parent.size(), bones = src.nodes.bone_node.size();
  // The rig was loaded from this file; if the file changed since, its bones
  // are no longer the model's, and writing the model into it would misplace them.
  auto changed = [&](const std::string& what) {
    return Error(m.path, "source " + path, what + ": the file changed since the rig was loaded from it");
  };
  if (bones != m.skeleton.size())
    throw changed("it has " + std::to_string(bones) + " bones, the rig " + std::to_string(m.skeleton.size()));
  for (std::size_t b = 0; b < bones; ++b)
    if (rig.bone_names[b] != m.skeleton[b].name)
      throw changed("bone " + std::to_string(b) + " is " + rig.bone_names[b] + ", not " + m.skeleton[b].name);
  for (std::size_t s = 0; s < m.morphs.size(); ++s) {
    const MorphSet& set = m.morphs[s];
    const bool fits = set.node >= 0 && set.node < static_cast<int>(nodes) && src.gltf.nodes[set.node].mesh >= 0 &&
                      !src.gltf.meshes[src.gltf.nodes[set.node].mesh].primitives.empty() &&
                      src.gltf.meshes[src.gltf.nodes[set.node].mesh].primitives[0].targets.size() == set.targets.size();
    if (!fits) throw changed("morph set " + std::to_string(s) + " (" + set.name + ") has no such targets there");
  }
  src.node_bone.assign(nodes, -1);
  for (std::size_t b = bones; b-- > 0;) src.node_bone[src.nodes.bone_node[b]] = static_cast<int>(b);
  return src;
}

// Sets extras.kinema[key] on a glTF object, or removes it (null value), and
// removes what that leaves empty.
void set_kinema_extra(json& object, const std::string& key, const json& value) {
  const bool has_kinema = object.contains("extras") && object["extras"].is_object() &&
                          object["extras"].contains("kinema") && object["extras"]["kinema"].is_object();
  if (value.is_null() && !has_kinema) return;  // nothing to remove, and nothing to add
  json& extras = object["extras"];
  if (!extras.is_object()) extras = json::object();  // another tool's non-object extras cannot hold Kinema's
  json& kinema = extras["kinema"];
  if (!kinema.is_object()) kinema = json::object();
  if (value.is_null()) kinema.erase(key);
  else kinema[key] = value;
  if (kinema.empty()) extras.erase("kinema");
  if (extras.empty()) object.erase("extras");
}

// The nodes Kinema drives in a clip: every bone's node for a clip authored in
// Kinema, the nodes of the bones it keys for a source animation edited in it.
std::vector<int> driven_nodes(const Clip& clip, const Source& src) {
  std::vector<char> driven(src.nodes.node_parent.size(), 0);
  if (!clip.transforms || clip.transforms->animation < 0) {
    for (const int node : src.nodes.bone_node) driven[node] = 1;
  } else {
    for (const std::vector<Track>* tracks : {&clip.tracks, &clip.translation_tracks})
      for (const Track& track : *tracks)
        if (!track.keys.empty()) driven[src.nodes.bone_node[track.bone]] = 1;
  }
  std::vector<int> out;
  for (const int i : src.order)
    if (driven[i]) out.push_back(i);
  return out;
}

// Node globals at time t: a bone's node where Kinema poses it (G = T · bind),
// every other node by its local (the source animation's, or its rest).
void node_globals(const Source& src, const std::vector<Eigen::Affine3d>& local, const Transforms& T,
                  std::vector<Eigen::Affine3d>& G) {
  G.resize(local.size());
  for (const int i : src.order) {
    const int bone = src.node_bone[i], parent = src.nodes.node_parent[i];
    if (bone >= 0) G[i] = T[bone] * src.nodes.bind[bone];
    else G[i] = parent < 0 ? local[i] : G[parent] * local[i];
  }
}

// A driven node's channels need TRS: a node stored as a matrix is rewritten
// as the TRS it equals, which only a matrix without shear has.
void make_trs(const Source& src, int node, json& out_node) {
  if (!out_node.contains("matrix")) return;
  const Eigen::Affine3d& matrix = src.nodes.node_matrix[node];
  const LocalTRS trs = local_trs(matrix);
  if (!(affine(trs).matrix() - matrix.matrix()).allFinite() ||
      (affine(trs).matrix() - matrix.matrix()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, matrix.matrix().cwiseAbs().maxCoeff()))
    throw Error(src.path, at("nodes", node), "has a sheared matrix, which glTF's translation, rotation and scale "
                                             "channels cannot animate");
  out_node.erase("matrix");
  out_node["translation"] = vector_json(trs.translation);
  out_node["rotation"] = quaternion_json(trs.rotation);
  out_node["scale"] = vector_json(trs.scale);
}

// One clip as an animation of the source's nodes. A source animation not
// edited in Kinema is copied as it came. Otherwise the nodes Kinema drives are
// sampled as the rebuilt export samples bones, the weights of every morph set
// the clip keys likewise, and every other channel of the source animation is
// kept as it came. Returns the number of sample times written.
std::size_t add_clip(const GltfExportJob& job, int clip_index, const Source& src, json& out, Buffer& buffer,
                     json& animations) {
  const Model& m = *job.model;
  const Clip& clip = m.clips[clip_index];
  const std::string place = at("clips", clip_index);
  const int source_animation = clip.transforms ? clip.transforms->animation : -1;
  const json* original = source_animation >= 0 ? &src.doc.at("animations").at(source_animation) : nullptr;
  json animation = original ? *original : json::object();

  bool keyed = false;
  for (const Track& track : clip.tracks) keyed |= !track.keys.empty();
  for (const Track& track : clip.translation_tracks) keyed |= !track.keys.empty();
  std::set<int> keyed_sets;
  for (const MorphTrack& track : clip.morph_tracks)
    if (!track.keys.empty()) keyed_sets.insert(track.set);

  std::size_t sample_count = 0;
  if (!original || keyed || !keyed_sets.empty()) {
    const std::vector<int> driven = driven_nodes(clip, src);
    std::set<int> weighted_nodes;
    std::vector<MorphedMesh> resampled_meshes;
    for (const int s : keyed_sets) {
      resampled_meshes.push_back({m.morphs[s].node, {s}, m.morphs[s].targets.size()});
      weighted_nodes.insert(m.morphs[s].node);
    }
    json samplers = json::array(), channels = json::array();
    if (original) {
      const std::set<int> driven_set(driven.begin(), driven.end());
      for (const json& channel : original->at("channels")) {
        const json& target = channel.at("target");
        const bool on_node = target.contains("node");
        const int node = on_node ? target.at("node").get<int>() : -1;
        const std::string path = target.at("path").get<std::string>();
        if (on_node && (path == "weights" ? weighted_nodes.count(node) > 0 : driven_set.count(node) > 0)) continue;
        json kept = channel;
        samplers.push_back(original->at("samplers").at(channel.at("sampler").get<std::size_t>()));
        kept["sampler"] = samplers.size() - 1;
        channels.push_back(kept);
      }
    }
    std::vector<float> times;
    if (!driven.empty()) {
      const TransformAnimation& motion = original ? *clip.transforms : src.nodes;
      const double size = model_size(m.V);
      Skeleton posed;
      Transforms T;
      std::vector<Eigen::Affine3d> local, G;
      // refined_samples judges each new sample right after taking it: the
      // node transforms of that time are still here.
      float posed_at = std::numeric_limits<float>::quiet_NaN();
      auto exact_globals = [&](float t) {
        if (t == posed_at) return;
        pose_at(m, clip_index, t, posed, T);
        sample_node_locals(motion, t, local);
        node_globals(src, local, T, G);
        posed_at = t;
      };
      auto sample_at = [&](float t) {
        exact_globals(t);
        Sample sample{t, {}};
        for (const int node : driven) {
          const int parent = src.nodes.node_parent[node];
          const LocalTRS L = local_trs(parent < 0 ? G[node] : G[parent].inverse() * G[node]);
          if (!L.translation.allFinite() || !L.rotation.coeffs().allFinite() || !L.scale.allFinite())
            throw Error(m.path, place, "the pose at t = " + std::to_string(t) + " s is not finite");
          sample.locals.push_back(L);
        }
        return sample;
      };
      // The stray of LINEAR playback: the source's other channels play as
      // they came, so only the driven nodes' locals are interpolated.
      std::vector<int> driven_index(src.nodes.node_parent.size(), -1);
      for (std::size_t k = 0; k < driven.size(); ++k) driven_index[driven[k]] = static_cast<int>(k);
      std::vector<Eigen::Affine3d> played;
      auto stray = [&](const std::vector<LocalTRS>& interpolated, const Sample& exact) {
        exact_globals(exact.t);
        played.resize(G.size());
        for (const int i : src.order) {
          const int k = driven_index[i], parent = src.nodes.node_parent[i];
          const Eigen::Affine3d L = k >= 0 ? affine(interpolated[k]) : local[i];
          played[i] = parent < 0 ? L : played[parent] * L;
        }
        double worst = 0.0;
        for (const int i : src.order)
          worst = std::max(worst, (played[i].translation() - G[i].translation()).norm() +
                                      (played[i].linear() - G[i].linear()).norm() * size);
        return worst / size;
      };
      const std::vector<Sample> samples = refined_samples(sample_times(clip, job.fps), sample_at, stray);
      for (const Sample& sample : samples) times.push_back(sample.t);
      const auto [tmin, tmax] = bounds(times, 1);
      const int input = add_accessor(buffer, times, kFloat, "SCALAR", times.size(), 0, tmin, tmax);
      auto rest_of = [&](int node) {
        const NodeTRS& rest = src.nodes.node_rest[node];
        return src.nodes.node_has_matrix[node] ? local_trs(src.nodes.node_matrix[node])
                                               : LocalTRS{rest.translation, rest.rotation, rest.scale};
      };
      const std::size_t before = channels.size();
      for (std::size_t k = 0; k < driven.size(); ++k)
        add_node_channels(samples, k, driven[k], rest_of(driven[k]), size, false, input, buffer, samplers, channels);
      // glTF needs at least one channel per animation: a clip that holds the
      // rest pose keeps its name and range through one rotation.
      if (channels.empty())
        add_node_channels(samples, 0, driven[0], rest_of(driven[0]), size, true, input, buffer, samplers, channels);
      for (std::size_t c = before; c < channels.size(); ++c) {
        const int node = channels[c]["target"]["node"].get<int>();
        make_trs(src, node, out["nodes"][node]);
      }
      sample_count = times.size();
    }
    add_weights_channels(m, clip, resampled_meshes, times, job.fps, buffer, samplers, channels);
    animation["samplers"] = samplers;
    animation["channels"] = channels;
  }
  const bool default_name = !original || !original->contains("name");
  if (!(default_name && clip.name == (original ? "animation" + std::to_string(source_animation) : ""))) animation["name"] = clip.name;
  // Kinema's length of the clip, where the animation's own span does not say it.
  const bool spans_length = original && clip.transforms->start == 0.0 && clip.transforms->end == clip.length;
  set_kinema_extra(animation, "length", clip.length > 0 && !spans_length ? json(clip.length) : json());
  animations.push_back(animation);
  return sample_count;
}

// Extensions whose data lies only in the objects they extend (or in accessors
// the walk below follows): with only these, the accessors and views nothing
// uses can be dropped.
bool known_extension(const std::string& name) {
  static const std::set<std::string> known = {"KHR_texture_transform", "KHR_lights_punctual", "KHR_texture_basisu",
                                              "EXT_texture_webp",      "EXT_texture_avif",    "KHR_mesh_quantization",
                                              "EXT_mesh_gpu_instancing", "KHR_materials_variants"};
  return name.compare(0, 14, "KHR_materials_") == 0 || known.count(name);
}

// Calls f on every value of an object (a primitive's attributes, a target).
template <typename F>
void for_each_value(json& object, F f) {
  if (object.is_object())
    for (auto it = object.begin(); it != object.end(); ++it) f(it.value());
}

// The array under key, or null.
json* array_at(json& object, const char* key) {
  return object.is_object() && object.contains(key) && object[key].is_array() ? &object[key] : nullptr;
}

// The value under key, or null.
json* member(json& object, const char* key) {
  return object.is_object() && object.contains(key) ? &object[key] : nullptr;
}

// Calls f on every reference to an accessor.
template <typename F>
void for_each_accessor_reference(json& doc, F f) {
  if (json* meshes = array_at(doc, "meshes"))
    for (json& mesh : *meshes)
      if (json* primitives = array_at(mesh, "primitives"))
        for (json& primitive : *primitives) {
          if (json* attributes = member(primitive, "attributes")) for_each_value(*attributes, f);
          if (json* indices = member(primitive, "indices")) f(*indices);
          if (json* targets = array_at(primitive, "targets"))
            for (json& target : *targets) for_each_value(target, f);
        }
  if (json* skins = array_at(doc, "skins"))
    for (json& skin : *skins)
      if (json* matrices = member(skin, "inverseBindMatrices")) f(*matrices);
  if (json* animations = array_at(doc, "animations"))
    for (json& animation : *animations)
      if (json* samplers = array_at(animation, "samplers"))
        for (json& sampler : *samplers) {
          if (json* input = member(sampler, "input")) f(*input);
          if (json* output = member(sampler, "output")) f(*output);
        }
  if (json* nodes = array_at(doc, "nodes"))
    for (json& node : *nodes)
      if (json* extensions = member(node, "extensions"))
        if (json* instancing = member(*extensions, "EXT_mesh_gpu_instancing"))
          if (json* attributes = member(*instancing, "attributes")) for_each_value(*attributes, f);
}

// Calls f on every reference to a buffer view.
template <typename F>
void for_each_view_reference(json& doc, F f) {
  if (json* accessors = array_at(doc, "accessors"))
    for (json& accessor : *accessors) {
      if (json* view = member(accessor, "bufferView")) f(*view);
      if (json* sparse = member(accessor, "sparse"))
        for (const char* part : {"indices", "values"})
          if (json* of = member(*sparse, part))
            if (json* view = member(*of, "bufferView")) f(*view);
    }
  if (json* images = array_at(doc, "images"))
    for (json& image : *images)
      if (json* view = member(image, "bufferView")) f(*view);
}

// Every buffer into one, the file's own: with `compact`, only the views that
// something uses (of the accessors something uses), each copied once, so data
// the file shared stays shared; otherwise every buffer whole, views shifted.
std::string merge_buffers(const Source& src, const std::vector<std::string_view>& data, bool compact, json& doc) {
  auto list = [&](const char* key) -> json& {
    if (!doc.contains(key)) doc[key] = json::array();
    return doc[key];
  };
  json& accessors = list("accessors");
  json& views = list("bufferViews");
  std::vector<int> accessor_map(accessors.size(), -1), view_map(views.size(), -1);
  auto valid = [](const json& ref, std::size_t size) {
    return ref.is_number_integer() && ref.get<long long>() >= 0 && ref.get<long long>() < static_cast<long long>(size);
  };
  if (compact) {
    for_each_accessor_reference(doc, [&](json& ref) {
      if (valid(ref, accessor_map.size())) accessor_map[ref.get<int>()] = 0;
    });
  } else {
    std::fill(accessor_map.begin(), accessor_map.end(), 0);
  }
  json kept_accessors = json::array();
  for (std::size_t a = 0; a < accessors.size(); ++a)
    if (accessor_map[a] == 0) accessor_map[a] = static_cast<int>(kept_accessors.size()), kept_accessors.push_back(accessors[a]);
  doc["accessors"] = kept_accessors;
  for_each_accessor_reference(doc, [&](json& ref) {
    if (valid(ref, accessor_map.size())) ref = accessor_map[ref.get<int>()];
  });
  if (compact) {
    for_each_view_reference(doc, [&](json& ref) {
      if (valid(ref, view_map.size())) view_map[ref.get<int>()] = 0;
    });
  } else {
    std::fill(view_map.begin(), view_map.end(), 0);
  }
  std::string bin;
  auto align = [&] {
    while (bin.size() % 4) bin.push_back('\0');
  };
  std::vector<std::size_t> base(data.size(), 0);
  if (!compact)
    for (std::size_t b = 0; b < data.size(); ++b) align(), base[b] = bin.size(), bin += data[b];
  json kept_views = json::array();
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (view_map[v] < 0) continue;
    json view = views[v];
    const std::string place = at("bufferViews", v);
    const long long buffer = view.value("buffer", -1LL), offset = view.value("byteOffset", 0LL),
                    length = view.value("byteLength", -1LL);
    if (buffer < 0 || buffer >= static_cast<long long>(data.size()) || offset < 0 || length < 0 ||
        static_cast<unsigned long long>(offset) + static_cast<unsigned long long>(length) > data[buffer].size())
      throw Error(src.path, place, "lies outside its buffer");
    if (compact) {
      align();
      view["byteOffset"] = bin.size();
      bin += data[buffer].substr(static_cast<std::size_t>(offset), static_cast<std::size_t>(length));
    } else {
      view["byteOffset"] = base[buffer] + static_cast<std::size_t>(offset);
    }
    view["buffer"] = 0;
    view_map[v] = static_cast<int>(kept_views.size());
    kept_views.push_back(view);
  }
  doc["bufferViews"] = kept_views;
  for_each_view_reference(doc, [&](json& ref) {
    if (valid(ref, view_map.size())) ref = view_map[ref.get<int>()];
  });
  align();
  for (const char* key : {"accessors", "bufferViews"})
    if (doc[key].empty()) doc.erase(key);
  return bin;
}

// The media type of an image's bytes, from its signature, else what the file says.
std::string image_type(const std::string& bytes, const json& image) {
  auto starts = [&](const char* magic, std::size_t n, std::size_t offset = 0) {
    return bytes.size() >= offset + n && std::memcmp(bytes.data() + offset, magic, n) == 0;
  };
  if (starts("\x89PNG\r\n\x1a\n", 8)) return "image/png";
  if (starts("\xff\xd8\xff", 3)) return "image/jpeg";
  if (starts("RIFF", 4) && starts("WEBP", 4, 8)) return "image/webp";
  if (starts("\xabKTX 20\xbb", 8)) return "image/ktx2";
  return image.value("mimeType", "");
}

// The source's JSON with what Kinema owns replaced, into job.bytes.
void write_into_source(GltfExportJob& job) {
  const Model& m = *job.model;
  Source src = read_source(job.source, m);
  json out = src.doc;
  const std::size_t buffer_count = src.gltf.buffers.size();
  Buffer buffer;  // what Kinema adds: sampled animations, embedded images
  buffer.index = static_cast<int>(buffer_count);
  buffer.first_view = out.contains("bufferViews") ? static_cast<int>(out["bufferViews"].size()) : 0;
  buffer.first_accessor = out.contains("accessors") ? static_cast<int>(out["accessors"].size()) : 0;
  job.left_out.clear();
  for (const std::string& name : src.decoded)
    job.left_out.push_back(name + " (the meshes are written decoded, as plain glTF)");

  for (const int c : job.clips) {
    const Clip& clip = m.clips[c];
    if (clip.transforms && clip.transforms->animation >= 0 &&
        (clip.transforms->animation >= static_cast<int>(src.gltf.animations.size()) ||
         clip.transforms->node_parent.size() != src.nodes.node_parent.size()))
      throw Error(m.path, "source " + src.path, at("clips", c) + " was read from an animation the file no longer has");
  }
  json animations = json::array();
  job.samples = 0;
  for (const int c : job.clips) job.samples += add_clip(job, c, src, out, buffer, animations);
  if (animations.empty()) out.erase("animations");
  else out["animations"] = animations;

  // Morph weights the user set: on the node, where they override the mesh's.
  for (const MorphSet& set : m.morphs) {
    const tinygltf::Node& node = src.gltf.nodes[set.node];
    const std::vector<double>& file = !node.weights.empty() ? node.weights : src.gltf.meshes[node.mesh].weights;
    std::vector<double> shown = file;
    shown.resize(set.targets.size(), 0.0);
    if (shown != set.default_weights) out["nodes"][set.node]["weights"] = set.default_weights;
  }
  // Kinema's own extras: limits on the bones' nodes, IK targets on the scene.
  for (std::size_t i = 0; i < src.node_bone.size(); ++i) {
    const int bone = src.node_bone[i];
    const json limits = bone >= 0 ? limits_json(m.skeleton[bone]) : json::array();
    set_kinema_extra(out["nodes"][i], "limits", limits.empty() ? json() : limits);
  }
  json targets = json::array();
  for (const IkTarget& t : m.ik_targets)
    targets.push_back({{"bone", t.bone}, {"position", vector_json(t.position)}, {"pinned", t.pinned}});
  if (!targets.empty() && (!out.contains("scenes") || out["scenes"].empty())) {
    json roots = json::array();
    for (std::size_t i = 0; i < src.nodes.node_parent.size(); ++i)
      if (src.nodes.node_parent[i] < 0) roots.push_back(i);
    out["scenes"] = json::array({{{"nodes", roots}}});
  }
  if (out.contains("scenes")) {
    const std::size_t shown = out.value("scene", 0);
    for (std::size_t s = 0; s < out["scenes"].size(); ++s)
      set_kinema_extra(out["scenes"][s], "ik_targets", s == shown && !targets.empty() ? targets : json());
  }

  // Images in the file itself, as the bytes they came as.
  if (out.contains("images"))
    for (std::size_t i = 0; i < out["images"].size(); ++i) {
      json& image = out["images"][i];
      if (!image.contains("uri")) continue;
      const std::string bytes(src.gltf.images[i].image.begin(), src.gltf.images[i].image.end());
      const std::string type = image_type(bytes, image);
      if (bytes.empty() || type.empty()) {
        job.left_out.push_back(at("images", i) + " stays a reference to " + image["uri"].get<std::string>().substr(0, 64) +
                               " (Kinema cannot tell its type, which a file that holds it must name)");
        continue;
      }
      image.erase("uri");
      image["bufferView"] = add_view(buffer, bytes.data(), bytes.size(), 0);
      image["mimeType"] = type;
    }
  if (!buffer.views.empty()) {
    for (json& view : buffer.views) out["bufferViews"].push_back(view);
    for (json& accessor : buffer.accessors) out["accessors"].push_back(accessor);
  }

  // An extension Kinema does not know may reference data by its own means,
  // so with one every byte stays, where it was relative to its buffer.
  bool compact = true;
  for (const std::string& name : src.gltf.extensionsUsed) compact &= known_extension(name);
  std::vector<std::string_view> data;
  for (const tinygltf::Buffer& source_buffer : src.gltf.buffers)
    data.push_back({reinterpret_cast<const char*>(source_buffer.data.data()), source_buffer.data.size()});
  data.push_back(buffer.bin);
  std::string bin = merge_buffers(src, data, compact, out);
  job.bytes = file_bytes(std::move(out), std::move(bin), job.binary, job.compression);
  job.clamp = WeightClamp();
}

}  // namespace

void run_source_export(GltfExportJob& job) {
  try {
    write_into_source(job);
  } catch (const json::exception& e) {
    // The loader checked what Kinema reads; a part it reads past may still be malformed.
    throw Error(job.source, "", std::string("malformed glTF: ") + e.what());
  }
}

}  // namespace kinema
