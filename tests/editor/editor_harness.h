#pragma once
// Drives the real `kinema edit` with real X input events: the editor runs as a
// child process on an X display (an Xvfb this harness starts and stops, or
// KINEMA_TEST_DISPLAY), xdotool moves, clicks, drags and types on its GLFW
// window, found by its title, and the editor's state dump (rewritten every
// frame) says what happened. Validation layers are on (KINEMA_VALIDATION=1).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.h"
#include "test_assets.h"

namespace kinema_test {

inline std::string shell_output(const std::string& command) {
  std::string out;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
    pclose(pipe);
  }
  return out;
}

// An X display for the whole test program: an Xvfb of its own, so that
// editor tests run side by side (ctest -j) without one's pointer and keys
// reaching another's window; KINEMA_TEST_DISPLAY names a shared display
// instead (to watch a test run). Xvfb picks a free display number itself and
// writes it back (-displayfd), so two programs starting at once never share one.
class XDisplay {
 public:
  static XDisplay& get() {
    static XDisplay display;
    return display;
  }
  const std::string& name() const { return name_; }
  bool ok() const { return !name_.empty(); }

  ~XDisplay() {
    if (xvfb_ > 0) {
      kill(xvfb_, SIGTERM);
      waitpid(xvfb_, nullptr, 0);
    }
  }

 private:
  XDisplay() {
    if (const char* d = std::getenv("KINEMA_TEST_DISPLAY"); d && *d) {
      name_ = d;
      setenv("DISPLAY", d, 1);
      return;
    }
    int fds[2];
    if (pipe(fds) != 0) return;
    xvfb_ = fork();
    if (xvfb_ == 0) {
      close(fds[0]);
      std::freopen("/dev/null", "w", stderr);
      const std::string fd = std::to_string(fds[1]);
      execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1400x900x24", "-nolisten", "tcp", nullptr);
      _exit(127);
    }
    close(fds[1]);
    // The number arrives once the server listens; EOF means it did not start.
    std::string number;
    char c;
    while (xvfb_ > 0 && read(fds[0], &c, 1) == 1 && c != '\n') number.push_back(c);
    close(fds[0]);
    if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos) return;
    name_ = ":" + number;
    setenv("DISPLAY", name_.c_str(), 1);
  }
  std::string name_;
  pid_t xvfb_ = -1;
};

class Editor {
 public:
  // Starts `kinema edit FILE` (no FILE when empty: the default scene) with
  // the given extra arguments. Its recovery files go to scratch/xdg-state
  // (XDG_STATE_HOME), never the user's home.
  Editor(const std::string& file, const std::string& scratch, const std::vector<std::string>& extra = {})
      : dump_(scratch + "/state.json"), state_home_(scratch + "/xdg-state") {
    std::filesystem::remove(dump_);
    std::vector<std::string> args = {std::string(KINEMA_BINARY_DIR) + "/cli/kinema", "edit"};
    if (!file.empty()) args.push_back(file);
    args.insert(args.end(), {"--size", "1280x800", "--dump-state", dump_, "--dump-every", "1"});
    args.insert(args.end(), extra.begin(), extra.end());
    log_ = scratch + "/editor.log";
    launch(args);
    // A loaded X server now and then refuses a connection (CI saw it twice in
    // a row, a moment apart): retried after a growing pause, and said so.
    for (int retry = 0; retry < 4 && !started() && exited() && log().find("Failed to open display") != std::string::npos;
         ++retry) {
      std::fprintf(stderr, "editor_harness: the X server refused the editor; retrying\n");
      std::this_thread::sleep_for(std::chrono::milliseconds(250 << retry));
      launch(args);
    }
    // A script's steps run at the start of frames; the test's own input comes after them.
    if (started() && std::find(extra.begin(), extra.end(), "--script") != extra.end())
      wait_until([](const nlohmann::json& s) { return s.value("script_done", false); });
  }

  ~Editor() {
    if (pid_ > 0 && !exited()) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  bool started() const { return !window_.empty() && frames() >= 3; }
  const std::string& window() const { return window_; }
  std::string log() const { return shell_output("cat '" + log_ + "'"); }

  nlohmann::json state() const {
    for (int attempt = 0; attempt < 20; ++attempt) {
      std::ifstream in(dump_);
      std::stringstream text;
      text << in.rdbuf();
      try {
        return nlohmann::json::parse(text.str());
      } catch (const std::exception&) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    return {};
  }

  long frames() const {
    const nlohmann::json s = state();
    return s.is_object() ? s.value("frames", 0L) : 0L;
  }

  // Waits up to 30 s for a frame whose dump satisfies `seen`; false if none did.
  template <class Seen>
  bool wait_until(Seen seen) const {
    for (int i = 0; i < 1500 && !const_cast<Editor*>(this)->exited(); ++i) {
      const nlohmann::json s = state();
      if (s.is_object() && seen(s)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  // Lets n more frames pass (input reaches the editor at its next frame).
  void wait_frames(long n) const {
    const long target = frames() + n;
    wait_until([&](const nlohmann::json& s) { return s.value("frames", 0L) >= target; });
  }

  // A loaded X server now and then refuses a connection (as the editor's
  // launch retries for): xdotool then sent nothing, so it is run again. Any
  // other failure is the test's.
  void xdotool(const std::string& arguments) const {
    const std::string command = "xdotool " + arguments;
    kinema_test::CliResult result;
    for (int attempt = 0; attempt < 3; ++attempt) {
      result = kinema_test::run_command(command);
      if (result.status == 0) return;
      if (result.output.find("Can't open display") == std::string::npos) break;
      std::fprintf(stderr, "editor_harness: the X server refused xdotool; retrying\n");
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    ADD_FAILURE() << "xdotool failed: " << command << "\n" << result.output;
  }

  // Mouse, in window pixels.
  // Mouse input waits until a frame of the editor has seen it (its dump's
  // "input"), not for a count of frames: on a loaded machine X can deliver an
  // event a frame late, and a press seen with the pointer short of its target,
  // or a release in the press's frame, is a different gesture. Input that
  // never arrives fails the test by name.
  void move(double x, double y) const {
    const long px = std::lround(x), py = std::lround(y);
    xdotool("mousemove --window " + window_ + " " + std::to_string(px) + " " + std::to_string(py));
    const nlohmann::json s = state();
    const double width = s["window"].value("width", 0.0), height = s["window"].value("height", 0.0);
    if (px >= 0 && py >= 0 && px < width && py < height)  // outside the window the editor sees no pointer
      expect_input([&](const nlohmann::json& in) {
        return in["mouse"].is_array() && std::lround(in["mouse"][0].get<double>()) == px &&
               std::lround(in["mouse"][1].get<double>()) == py;
      }, "the pointer at (" + std::to_string(px) + ", " + std::to_string(py) + ")");
    wait_frames(1);
  }
  // X's buttons: 1 left, 2 middle, 3 right.
  void press(int button) const { set_button(button, true); }
  void release(int button) const { set_button(button, false); }
  void click(double x, double y) const {
    move(x, y);
    press(1);
    wait_frames(2);
    release(1);
    wait_frames(2);
  }
  // Press at `from`, move in steps to `to`, release: a drag as a hand does it.
  void drag(double x0, double y0, double x1, double y1, int steps = 6) const {
    move(x0, y0);
    press(1);
    wait_frames(2);
    for (int i = 1; i <= steps; ++i) move(x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps);
    wait_frames(2);
    release(1);
    wait_frames(2);
  }
  // Holds the keys for two frames: Dear ImGui 1.86 reads key state once a
  // frame, so a tap shorter than a frame would go unseen. The last key of a
  // combination is released before its modifiers: two frames under load can
  // outlast X's autorepeat delay, and a repeat after Ctrl's release would
  // type the letter (Ctrl+A typing "a" into a prompt).
  void key(const std::string& keys) const {
    xdotool("keydown " + keys);
    wait_frames(2);
    std::string release;
    for (std::size_t end = keys.size(); end != std::string::npos && end > 0;) {
      const std::size_t plus = keys.rfind('+', end - 1);
      const std::size_t begin = plus == std::string::npos ? 0 : plus + 1;
      release += " " + keys.substr(begin, end - begin);
      end = plus;
    }
    xdotool("keyup" + release);
    wait_frames(2);
  }
  void type(const std::string& text) const {
    xdotool("type --delay 30 '" + text + "'");
    wait_frames(3);
  }

  // Clicks a menu of the menu bar, then one of its items (names from the
  // dump: "menu.file", "menu.file.open"); false when either is not shown.
  bool choose(const std::string& menu, const std::string& item) const {
    double x, y;
    if (!centre(menu, x, y)) return false;
    click(x, y);
    wait_frames(2);
    if (!centre(item, x, y)) return false;
    click(x, y);
    return true;
  }

  // Types a path into the open path prompt (Open, Export, Playblast),
  // replacing the suggested one, and presses Return.
  void enter_path(const std::string& path) const {
    wait_frames(2);
    key("ctrl+a");
    type(path);
    key("Return");
    wait_frames(3);
  }

  // Centre of a named widget from the dump.
  bool centre(const std::string& name, double& x, double& y) const {
    const nlohmann::json s = state();
    if (!s["ui"]["rects"].contains(name)) return false;
    const auto& r = s["ui"]["rects"][name];
    x = 0.5 * (r[0].get<double>() + r[2].get<double>());
    y = 0.5 * (r[1].get<double>() + r[3].get<double>());
    return true;
  }

  // Quits through the real shortcut, discarding changes if asked; returns the exit status.
  int quit() {
    key("ctrl+q");
    double x, y;
    if (!exited() && centre("quit.discard", x, y)) click(x, y);
    for (int i = 0; i < 300 && !exited(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return status_;
  }

  // Ends the editor as a crash would: SIGKILL, no chance to clean up.
  void kill_hard() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

  bool exited() {
    if (pid_ <= 0) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      pid_ = -1;
      return true;
    }
    return false;
  }

 private:
  void launch(std::vector<std::string> args) {
    window_.clear();
    pid_ = fork();
    if (pid_ == 0) {
      std::freopen(log_.c_str(), "w", stderr);
      setenv("KINEMA_VALIDATION", "1", 1);
      setenv("XDG_STATE_HOME", state_home_.c_str(), 1);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    // Ready when the window exists and a few frames have been dumped.
    for (int i = 0; i < 400; ++i) {
      if (window_.empty()) {
        std::istringstream ids(shell_output("xdotool search --pid " + std::to_string(pid_) + " --name Kinema 2>/dev/null"));
        ids >> window_;
      }
      if (!window_.empty() && frames() >= 3) break;
      if (exited()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  void set_button(int button, bool down) const {
    xdotool(std::string(down ? "mousedown " : "mouseup ") + std::to_string(button));
    const int imgui_button = button == 1 ? 0 : button == 3 ? 1 : 2;
    expect_input([&](const nlohmann::json& in) { return in["buttons"][imgui_button] == down; },
                 "mouse button " + std::to_string(button) + (down ? " down" : " up"));
  }
  template <class Seen>
  void expect_input(Seen seen, const std::string& what) const {
    if (!wait_until([&](const nlohmann::json& s) { return s["input"].is_object() && seen(s["input"]); }))
      ADD_FAILURE() << "the editor never saw " << what << "; its last frame saw " << state()["input"].dump();
  }

  std::string dump_, state_home_, log_, window_;
  pid_t pid_ = -1;
  int status_ = -1;
};

// Pixel position of time t on the timeline ruler, from the state dump's mapping.
// Whether a message in the window (a state dump's "messages") contains text.
inline bool has_message(const nlohmann::json& s, const std::string& text) {
  for (const auto& m : s["messages"])
    if (m.get<std::string>().find(text) != std::string::npos) return true;
  return false;
}

inline double ruler_x(const nlohmann::json& s, double t) {
  const double x0 = s["ui"]["ruler_x0"], x1 = s["ui"]["ruler_x1"], length = s["ui"]["timeline_length"];
  return x0 + t / length * (x1 - x0);
}

inline double ruler_y(const nlohmann::json& s) {
  const auto& r = s["ui"]["rects"]["timeline.ruler"];
  return 0.5 * (r[1].get<double>() + r[3].get<double>());
}

// The curve view's pixel of time t and value v (an angle, or a weight),
// rounded as the mouse lands, and its scales, through the axes the state
// dump reports (ui.curves).
inline double curve_x(const nlohmann::json& s, double t) {
  const nlohmann::json& c = s["ui"]["curves"];
  const double x0 = c["plot"][0], x1 = c["plot"][2], t0 = c["t0"], t1 = c["t1"];
  return std::round(x0 + (t - t0) / (t1 - t0) * (x1 - x0));
}
inline double curve_y(const nlohmann::json& s, double v) {
  const nlohmann::json& c = s["ui"]["curves"];
  const double y0 = c["plot"][1], y1 = c["plot"][3], v0 = c["v0"], v1 = c["v1"];
  return std::round(y1 - (v - v0) / (v1 - v0) * (y1 - y0));
}
inline double curve_seconds_per_pixel(const nlohmann::json& s) {
  const nlohmann::json& c = s["ui"]["curves"];
  return (c["t1"].get<double>() - c["t0"].get<double>()) / (c["plot"][2].get<double>() - c["plot"][0].get<double>());
}
inline double curve_values_per_pixel(const nlohmann::json& s) {
  const nlohmann::json& c = s["ui"]["curves"];
  return (c["v1"].get<double>() - c["v0"].get<double>()) / (c["plot"][3].get<double>() - c["plot"][1].get<double>());
}

}  // namespace kinema_test

// Starts the editor on FILE or ends the test (no display: skip outside CI).
#define START_EDITOR(var, file, scratch, ...)                                                   \
  if (!kinema_test::XDisplay::get().ok()) {                                                     \
    if (kinema_test::in_ci()) FAIL() << "no X display and Xvfb could not start";                \
    GTEST_SKIP() << "no X display (DISPLAY unset and Xvfb missing)";                            \
  }                                                                                             \
  kinema_test::Editor var(file, scratch, ##__VA_ARGS__);                                        \
  ASSERT_TRUE(var.started()) << "the editor did not start:\n" << var.log()
