// kinema edit [FILE]: the interactive editor (editor/app/editor_app.h).
#include <filesystem>

#include "arguments.h"
#include "command.h"
#include "common.h"
#include "kinema/runtime/error.h"
#ifdef KINEMA_HAVE_EDITOR
#include "editor/app/editor_app.h"
#endif

namespace kinema::cli {
namespace {

namespace fs = std::filesystem;

#ifdef KINEMA_HAVE_EDITOR
// The default scene ships with the binary: KINEMA_DATA_FROM_BIN/default/figure.json
// relative to the folder kinema is in (../share/kinema under an install prefix;
// the build tree mirrors that layout, cli/CMakeLists.txt), so it is found from
// any working folder.
std::string default_scene() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path scene = (exe.parent_path() / KINEMA_DATA_FROM_BIN / "default" / "figure.json").lexically_normal();
  if (ec || !fs::exists(scene))
    throw Error(scene.string(), "", "the default scene is missing (it is installed with kinema); name a file to edit");
  return scene.string();
}
#endif

#ifdef KINEMA_HAVE_EDITOR
int run_edit(const std::vector<std::string>& args) {
  const Arguments a = parse_arguments(
      args, {"--dump-state", "--script", "--quit-after-frames", "--dump-every", "--size", "--screenshot"},
      {"--no-vsync", "--recover", "--discard-recovery"});
  if (a.positional.size() > 1) throw UsageError("edit takes at most one FILE");
  if (a.has("--recover") && a.has("--discard-recovery")) throw UsageError("--recover and --discard-recovery exclude each other");
  editor::EditorOptions o;
  o.file = a.positional.empty() ? default_scene() : a.positional[0];
  o.any_recovery = a.positional.empty();
  if (a.has("--recover")) o.recovery = editor::RecoveryChoice::Recover;
  if (a.has("--discard-recovery")) o.recovery = editor::RecoveryChoice::Discard;
  o.dump_state = a.value("--dump-state").value_or("");
  o.script = a.value("--script").value_or("");
  o.screenshot = a.value("--screenshot").value_or("");
  o.quit_after_frames = a.integer("--quit-after-frames", -1);
  o.dump_every = a.integer("--dump-every", 0);
  o.low_latency = a.has("--no-vsync");
  if (a.has("--quit-after-frames") && o.quit_after_frames < 1) throw UsageError("--quit-after-frames needs N >= 1");
  if (o.dump_every < 0) throw UsageError("--dump-every needs N >= 0");
  image_size(a, 64, 8192, o.width, o.height);
  return editor::run_editor(o);
}
#else
int run_edit(const std::vector<std::string>&) {
  throw Error("edit", "", "this kinema was built without the editor (KINEMA_BUILD_EDITOR=OFF)");
}
#endif

}  // namespace

KINEMA_COMMAND("edit", "the interactive editor (window, Vulkan, Dear ImGui)",
               "usage: kinema edit [FILE] [--size WxH] [--script CMDS.txt] [--dump-state OUT.json]\n"
               "                   [--dump-every N] [--quit-after-frames N] [--screenshot OUT.png] [--no-vsync]\n"
               "                   [--recover | --discard-recovery]\n\n"
               "Opens FILE (a .kinema document, a course rig .json, a .gltf/.glb, or a\n"
               ".fbx/.dae/.bvh/.obj/.ply read through Assimp) in the\n"
               "editor; with no FILE, the default scene installed with kinema\n"
               "(share/kinema/default/figure.json beside its bin folder).\n"
               "Unsaved edits are kept in a recovery file ($XDG_STATE_HOME/kinema, else\n"
               "~/.local/state/kinema); after a crash, opening the same FILE (or no FILE:\n"
               "the newest recovery file) asks whether to recover them.\n"
               "  --recover               recover them without asking (an error if there are none)\n"
               "  --discard-recovery      delete the recovery file without asking\n"
               "  --script CMDS.txt       run scripted actions, one per line (see docs/editor.md)\n"
               "  --dump-state OUT.json   write the session's state on exit (and every N frames\n"
               "                          with --dump-every N)\n"
               "  --quit-after-frames N   quit after N frames without asking about unsaved changes\n"
               "  --screenshot OUT.png    save the last frame shown\n"
               "  --size WxH              window size (default 1280x800)\n"
               "  --no-vsync              present without waiting for vertical sync where offered\n"
               "Exit status 3 when Vulkan validation reported any message.\n",
               run_edit);

}  // namespace kinema::cli
