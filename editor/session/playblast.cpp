#include "editor/session/playblast.h"

#include <algorithm>
#include <iostream>

#include "kinema/document/document_model.h"
#include "kinema/runtime/error.h"
#include "kinema/video/playblast.h"
#include "kinema/video/progress_bar.h"

namespace kinema::editor {

bool playblast(Session& s, const gpu::Context& context, const ViewRect& view, const std::string& path) {
  try {
    const Model model = document_model(s.doc);
    const Display& d = s.doc.display;
    gpu::RenderOptions options;
    options.method = d.skinning;
    options.show_mesh = d.mesh;
    options.wireframe = d.wireframe;
    options.show_bones = d.bones;
    options.weight_colours = d.weight_colours;
    options.materials = d.materials;
    options.orbit.yaw_degrees = static_cast<float>(s.doc.camera.yaw);
    options.orbit.pitch_degrees = static_cast<float>(s.doc.camera.pitch);
    options.orbit.fov_degrees = static_cast<float>(s.doc.camera.fov);
    const int clip = s.doc.state.current;
    const double length = s.doc.state.clip().length;  // the timeline's span, 0 to the clip's length
    const auto even = [](double side) { return std::uint32_t(std::max(2, int(side) / 2 * 2)); };
    const std::string wrote = video::playblast(
        context, model, clip, 0.0, length, video::frames_at(length, kFrameRate), kFrameRate,
        even(view.x1 - view.x0), even(view.y1 - view.y0), options, path,
        [](int done, int total) { video::progress_bar(std::cerr, done, total); });
    s.report("Playblast: " + wrote);
    return true;
  } catch (const Error& e) {
    s.report(e.what());
    return false;
  }
}

}  // namespace kinema::editor
