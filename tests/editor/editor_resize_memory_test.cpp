// Resizing the real editor's window to ever new sizes must not grow its
// resident memory: the soak (scripts/soak.sh) found RSS growing about 1 MB a
// resize, without end, as glibc's moving mmap threshold let lavapipe's
// swapchain images fragment the heap (keep_large_blocks_mapped in
// editor/app/editor_app.cpp).
#include <fstream>
#include <string>

#include "editor_harness.h"

namespace {

using kinema_test::Editor;

long resident_kib(const std::string& pid) {
  std::ifstream status("/proc/" + pid + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

// Resizes to w × h and waits until the editor draws at that size.
void resize(const Editor& editor, int w, int h) {
  editor.xdotool("windowsize " + editor.window() + " " + std::to_string(w) + " " + std::to_string(h));
  for (int i = 0; i < 100; ++i) {
    editor.wait_frames(1);
    const nlohmann::json s = editor.state();
    if (s["window"]["width"] == w && s["window"]["height"] == h) return;
  }
  ADD_FAILURE() << "the editor did not take the size " << w << "x" << h;
}

TEST(EditorResizeMemory, ResizingTheWindowToThirtyNewSizesKeepsResidentMemoryFlat) {
#if defined(__SANITIZE_ADDRESS__)
  // The Release build measures it: ASan's allocator holds freed blocks in
  // its quarantine (256 MB), so resident memory grows with every free here.
  GTEST_SKIP() << "resident memory says nothing under ASan's allocator";
#endif
  const std::string scratch = kinema_test::scratch_dir("editor_resize_memory");
  START_EDITOR(editor, kinema_test::source_path("assets/default/figure.json"), scratch);
  std::string pid = kinema_test::shell_output("xdotool getwindowpid " + editor.window());
  pid.erase(pid.find_last_not_of(" \n") + 1);
  ASSERT_FALSE(pid.empty()) << "no _NET_WM_PID on the editor's window";
  // A few sizes first: the allocator and the driver settle what they keep.
  for (int i = 0; i < 6; ++i) resize(editor, 900 + 20 * i, 640 + 10 * i);
  const long settled = resident_kib(pid);
  ASSERT_GT(settled, 0);
  // Sizes that jump about, as a hand dragging a corner makes them.
  for (int i = 1; i <= 30; ++i) resize(editor, 820 + (i * 37) % 360, 620 + (i * 23) % 180);
  const long after = resident_kib(pid);
  // Before the fix: 25 to 50 MB more. After it, a few MB either way.
  EXPECT_LT(after - settled, 8 * 1024) << "RSS " << settled << " KiB after settling, " << after << " KiB after 30 resizes";
  EXPECT_EQ(editor.state()["validation_messages"], 0) << editor.log();
}

}  // namespace
