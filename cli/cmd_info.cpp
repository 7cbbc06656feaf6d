// kinema info FILE [--json]: what a rig file holds.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "command.h"
#include "common.h"

namespace kinema::cli {
namespace {

nlohmann::json limits_json(const Eigen::Vector3d& limits) {
  // JSON has no infinity: a free angle is written as null.
  nlohmann::json out = nlohmann::json::array();
  for (int d = 0; d < 3; ++d) out.push_back(std::isfinite(limits(d)) ? nlohmann::json(limits(d)) : nlohmann::json());
  return out;
}

nlohmann::json info_json(const OpenedFile& input) {
  const Model& model = input.model;
  nlohmann::json info;
  info["file"] = model.path;
  info["format"] = model.format;
  info["read"] = model.read_notes;
  if (!input.rig.empty()) {
    info["document"] = {{"rig", input.rig}, {"current_clip", input.current_clip}};
    info["ik_targets"] = nlohmann::json::array();
    for (const IkTarget& t : model.ik_targets)
      info["ik_targets"].push_back({{"bone", t.bone}, {"position", json_vector(t.position)}, {"pinned", t.pinned}});
  }
  info["bones"] = nlohmann::json::array();
  for (size_t i = 0; i < model.skeleton.size(); ++i) {
    const Bone& bone = model.skeleton[i];
    info["bones"].push_back({{"index", i},
                             {"name", bone.name},
                             {"parent", bone.parent},
                             {"length", bone.length},
                             {"xzx_min", limits_json(bone.xzx_min)},
                             {"xzx_max", limits_json(bone.xzx_max)}});
  }
  info["vertices"] = model.V.rows();
  info["faces"] = model.F.rows();
  info["influences_per_vertex"] = model.skin.influences;
  info["influences_kept"] = model.skin.kept_influences;
  info["influences_in_file"] = model.skin.source_influences;
  info["negative_weights"] = model.skin.negative_weights;
  info["smallest_weight"] = model.skin.smallest_weight;
  info["dropped_bound"] = model.skin.dropped_bound;
  info["dropped_bound_of_size"] = model.skin.size > 0.0 ? model.skin.dropped_bound / model.skin.size : 0.0;
  info["renormalised_vertices"] = model.renormalised_vertices;
  info["rigid_parts"] = nlohmann::json::array();
  for (const RigidPart& part : model.rigid_parts)
    info["rigid_parts"].push_back({{"bone", part.bone}, {"vertices", part.vertex_count}, {"faces", part.face_count}});
  info["morph_targets"] = nlohmann::json::array();
  for (const MorphSet& set : model.morphs) {
    nlohmann::json targets = nlohmann::json::array();
    for (std::size_t t = 0; t < set.targets.size(); ++t)
      targets.push_back({{"name", set.targets[t].name},
                         {"vertices_moved", set.targets[t].vertices.size()},
                         {"largest_delta", largest_delta(set.targets[t])},
                         {"default_weight", set.default_weights[t]}});
    info["morph_targets"].push_back(
        {{"mesh", set.name}, {"node", set.node}, {"vertices", set.vertex_count}, {"targets", targets}});
  }
  info["materials"] = nlohmann::json::array();
  for (const Material& m : model.materials)
    info["materials"].push_back({{"name", m.name},
                                 {"base_colour", {m.base_colour(0), m.base_colour(1), m.base_colour(2), m.base_colour(3)}},
                                 {"texture", m.base_colour_texture}});
  info["textures"] = nlohmann::json::array();
  for (const Texture& t : model.textures) info["textures"].push_back({{"width", t.width}, {"height", t.height}});
  info["clips"] = nlohmann::json::array();
  for (const Clip& clip : model.clips)
    info["clips"].push_back({{"name", clip.name}, {"start", clip.start()}, {"duration", clip.duration()}});
  info["ik_effectors"] = model.ik_effectors;
  info["not_used"] = model.unkept;
  return info;
}

std::string limit_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

void print_text(const OpenedFile& input, std::ostream& out) {
  const Model& model = input.model;
  out << "file: " << model.path << "\nformat: " << model.format << "\n";
  for (const std::string& note : model.read_notes) out << "read: " << note << "\n";
  if (!input.rig.empty()) out << "document of rig: " << input.rig << "\n";
  out << "bones: " << model.skeleton.size() << "\n";
  out << "  index  parent  length        limits (xzx min..max, degrees)  name\n";
  for (size_t i = 0; i < model.skeleton.size(); ++i) {
    const Bone& bone = model.skeleton[i];
    char head[64];
    std::snprintf(head, sizeof head, "  %5zu  %6d  %-12.6g  ", i, bone.parent, bone.length);
    std::string limits;
    for (int d = 0; d < 3; ++d)
      limits += (d ? " " : "") + limit_text(bone.xzx_min(d)) + ".." + limit_text(bone.xzx_max(d));
    out << head << limits << std::string(limits.size() < 32 ? 32 - limits.size() : 1, ' ') << "  "
        << bone.name << "\n";
  }
  out << "vertices: " << model.V.rows() << "\nfaces: " << model.F.rows() << "\n";
  const CompactSkin& skin = model.skin;
  out << "influences per vertex: " << skin.influences << " slots, at most " << skin.kept_influences
      << " kept of the file's " << skin.source_influences << "\n";
  out << "negative weights: " << skin.negative_weights;
  if (skin.negative_weights) out << " (smallest " << limit_text(skin.smallest_weight) << ")";
  out << "\ndropped weights move a vertex by at most: " << limit_text(skin.dropped_bound) << " ("
      << limit_text(skin.size > 0.0 ? skin.dropped_bound / skin.size : 0.0) << " of the size)\n";
  out << "vertices renormalised: " << model.renormalised_vertices << "\n";
  out << "rigid parts: " << model.rigid_parts.size() << "\n";
  for (const RigidPart& part : model.rigid_parts)
    out << "  bone " << part.bone << "  " << model.skeleton[part.bone].name << "  " << part.vertex_count
        << " vertices, " << part.face_count << " faces\n";
  out << "morph targets: " << model.morphs.size() << " meshes\n";
  for (std::size_t s = 0; s < model.morphs.size(); ++s) {
    const MorphSet& set = model.morphs[s];
    out << "  " << s << "  " << set.name << "  " << set.vertex_count << " vertices, " << set.targets.size()
        << " targets\n";
    for (std::size_t t = 0; t < set.targets.size(); ++t)
      out << "    " << t << "  " << set.targets[t].name << "  moves " << set.targets[t].vertices.size()
          << " vertices, largest delta " << limit_text(largest_delta(set.targets[t])) << ", weight "
          << limit_text(set.default_weights[t]) << "\n";
  }
  out << "materials: " << model.materials.size() << ", textures: " << model.textures.size();
  for (const Texture& t : model.textures) out << " " << t.width << "x" << t.height;
  out << "\n";
  out << "clips: " << model.clips.size() << "\n";
  for (size_t k = 0; k < model.clips.size(); ++k)
    out << "  " << k << "  " << model.clips[k].name << "  " << model.clips[k].duration() << " s"
        << (static_cast<int>(k) == input.current_clip ? "  (current)" : "") << "\n";
  out << "ik effectors:";
  for (const int b : model.ik_effectors) out << " " << b;
  out << "\n";
  out << (model.format == "gltf" ? "not used (read past; kinema export keeps them as the file has them): "
                                  : "not used (read past; kinema export leaves them out): ")
      << (model.unkept.empty() ? "nothing" : "")
      << "\n";
  for (const std::string& line : model.unkept) out << "  " << line << "\n";
  if (!input.rig.empty()) {
    out << "ik targets: " << model.ik_targets.size() << "\n";
    for (const IkTarget& t : model.ik_targets)
      out << "  bone " << t.bone << " at " << json_vector(t.position).dump() << (t.pinned ? " (pinned)" : "") << "\n";
  }
}

int run_info(const std::vector<std::string>& args) {
  const Arguments arguments = parse_arguments(args, {}, {"--json"});
  const OpenedFile input = open_rig_or_document(single_input(arguments));
  if (arguments.has("--json"))
    std::cout << dump_json(info_json(input));
  else
    print_text(input, std::cout);
  return 0;
}

}  // namespace

KINEMA_COMMAND("info", "bones, mesh, clips and IK effectors of a rig",
               "usage: kinema info FILE [--json]\n\n"
               "FILE is a rig or a .kinema document (then also its rig, current clip and IK\n"
               "targets, with the document's limits and clips). Prints the format (and how it was\n"
               "read: a glTF file's mesh compression, an imported file's units), every bone\n"
               "(index, name, parent, length, joint limits), vertex and face counts,\n"
               "influences per vertex (the compact skin's slots, the\n"
               "most one vertex keeps, the most non-zero weights one vertex has in the file),\n"
               "how many weights are negative and the smallest, a bound on how far the\n"
               "weights left out of the compact skin move a vertex (absolute and as a\n"
               "fraction of the bounding-box diagonal), how many vertices had weights\n"
               "summing off 1 by more than 1e-3 (renormalised), the rigid parts (glTF meshes\n"
               "without a skin, each following its bone), the morph targets of each mesh\n"
               "(name, vertices moved, largest delta, default weight), the materials (base colour factor,\n"
               "texture) and textures (size), the clips (name, duration)\n"
               "and the IK effectors, and what the file holds that Kinema reads past, which\n"
               "export keeps as it came (cameras, lights, other vertex attributes and\n"
               "textures, empty nodes, unknown extensions: \"not used\"). --json prints the same as\n"
               "JSON (free limits as null).\n",
               run_info);

}  // namespace kinema::cli
