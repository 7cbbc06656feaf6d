// Retargeting in the session (session.h): the source file, its clip and
// bone map, and the clip they make on the document's rig.
#include "editor/session/session.h"
#include "kinema/document/commands.h"
#include "kinema/document/opened_file.h"
#include "kinema/document/retarget_clip.h"
#include "kinema/retargeting/bone_map.h"
#include "kinema/runtime/error.h"

namespace kinema::editor {

bool Session::load_retarget_source(const std::string& path, const RetargetRecord* record) {
  try {
    auto source = std::make_shared<Model>(open_rig_or_document(path).model);
    if (source->clips.empty()) throw Error(path, "clips", "the file has no clip to retarget");
    RetargetSource loaded;
    loaded.path = path;
    loaded.map = record ? recorded_bone_map(*record, doc.state.skeleton, source->skeleton)
                        : find_bone_map(doc.state.skeleton, source->skeleton);
    if (record)
      for (std::size_t k = 0; k < source->clips.size(); ++k)
        if (source->clips[k].name == record->clip) loaded.clip = static_cast<int>(k);
    loaded.model = std::move(source);
    retarget_source = std::move(loaded);
    return true;
  } catch (const Error& e) {
    report(e.what());
    return false;
  }
}

bool Session::retarget() {
  const RetargetSource& from = retarget_source;
  if (!from.model) return false;
  try {
    RetargetedClip out = retarget_clip(*from.model, from.clip, doc, from.map,
                                       unused_clip_name(doc.state, from.model->clips[from.clip].name));
    if (!execute(add_keyed_clip(out.clip))) return false;
    after_clip_change();
    return true;
  } catch (const Error& e) {
    report(e.what());
    return false;
  }
}

}  // namespace kinema::editor
