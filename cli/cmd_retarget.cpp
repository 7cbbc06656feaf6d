// kinema retarget SRC --onto RIG [--map MAP.json] [--clip K] --out DOC.kinema: a clip played on another skeleton.
#include <filesystem>
#include <iostream>

#include "command.h"
#include "common.h"
#include "kinema/document/commands.h"
#include "kinema/document/document_file.h"
#include "kinema/document/retarget_clip.h"
#include "kinema/retargeting/bone_map.h"
#include "kinema/runtime/error.h"

namespace kinema::cli {
namespace {

int run_retarget(const std::vector<std::string>& args) {
  const Arguments arguments = parse_arguments(args, {"--onto", "--map", "--clip", "--out"}, {});
  const std::string source_path = single_input(arguments);
  const std::string output = required_output(arguments);
  if (!arguments.has("--onto")) throw UsageError("--onto RIG is required");
  const std::string target_path = *arguments.value("--onto");
  if (!is_document_path(output)) throw UsageError("--out expects a .kinema document, got " + output);
  std::error_code error;
  for (const std::string& input : {source_path, target_path})
    if (std::filesystem::weakly_canonical(output, error) == std::filesystem::weakly_canonical(input, error))
      throw UsageError("writing " + output + " would overwrite the input " + input);

  const OpenedFile source = open_rig_or_document(source_path);
  const int clip = chosen_clip(source, arguments);
  if (clip < 0) throw Error(source_path, "clips", "the file has no clip to retarget");
  Document target = open_document(target_path);
  std::vector<int> map = find_bone_map(target.state.skeleton, source.model.skeleton);
  if (const auto map_path = arguments.value("--map"))
    read_bone_map_file(*map_path, target.state.skeleton, source.model.skeleton, map);

  RetargetedClip retargeted;
  try {
    retargeted = retarget_clip(source.model, clip, target, map,
                               unused_clip_name(target.state, source.model.clips[clip].name));
  } catch (const Error& e) {
    throw Error(source_path, e.place(), e.problem() + " (retargeting onto " + target_path + ")");
  }
  std::cerr << "kinema: bone map, target <- source:\n";
  for (std::size_t b = 0; b < map.size(); ++b)
    if (map[b] >= 0) std::cerr << "  " << target.state.skeleton[b].name << " <- " << source.model.skeleton[map[b]].name << "\n";
  for (const std::string& note : retargeted.notes) std::cerr << "kinema: " << target_path << ": " << note << "\n";

  History history;
  // A fresh document of a rig without clips holds one empty clip: the retargeted clip takes its place.
  const bool only_empty_clip = target.state.clips.size() == 1 && target.state.clips[0].tracks.empty() &&
                               target.state.clips[0].source < 0 && target.state.clips[0].translation_tracks.empty();
  history.execute(target.state, add_keyed_clip(retargeted.clip));
  if (only_empty_clip) history.execute(target.state, delete_clip(0));
  save_document(target, output);
  std::cerr << "wrote " << output << " (clip \"" << retargeted.clip.name << "\", " << retargeted.clip.tracks.size()
            << " bones keyed at " << (retargeted.clip.tracks.empty() ? 0 : retargeted.clip.tracks[0].keys.size())
            << " times, root motion scaled by " << retargeted.root_scale << ")\n";
  return 0;
}

}  // namespace

KINEMA_COMMAND("retarget", "a clip of one skeleton played on another",
               "usage: kinema retarget SRC --onto RIG [--map MAP.json] [--clip K] --out DOC.kinema\n\n"
               "Plays clip K of SRC (any file Kinema reads; by default a document's current\n"
               "clip, else clip 0) on the skeleton of RIG (a rig, or a .kinema document that\n"
               "the new clip is added to), and writes DOC.kinema: a document on RIG whose\n"
               "current clip is the retargeted one, keyed at every key and channel time of\n"
               "the source and 30 times a second, editable like any other clip.\n\n"
               "Bones are paired by name: namespaces (\"mixamorig:\") aside, the same name,\n"
               "else the same side (.L/.R, _l/_r, Left/Right, CMU's LHipJoint) and body part,\n"
               "with synonyms (pelvis = hips, clavicle = shoulder, upper arm = arm, up leg =\n"
               "thigh, leg = shin, ...). The pairs are printed on stderr; MAP.json,\n"
               "{\"bones\": {\"TARGET\": \"SOURCE\" or null}}, overrides them.\n\n"
               "Each target bone turns in the world as its source bone turns from its rest,\n"
               "after the rest poses are aligned (a T-pose source drives an A-pose target);\n"
               "the topmost mapped bone also moves as the source's does, scaled by the ratio\n"
               "of the legs (thigh and shin), so that planted feet stay planted. Unmapped\n"
               "target bones keep their angles. Angles are not clamped to the target's\n"
               "limits. The file is written whole or not at all.\n",
               run_retarget);

}  // namespace kinema::cli
