#include "kinema/offline/load_assimp.h"

#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <malloc.h>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "kinema/offline/file_io.h"
#include "kinema/offline/assimp_import.h"
#include "kinema/offline/load_gltf.h"
#include "kinema/offline/module.h"
#include "kinema/runtime/error.h"

namespace kinema {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::set<std::string> kExtensions = {".fbx", ".dae", ".bvh", ".obj", ".ply"};

// What the child hands back: a GLB and the notes, or an error.
struct Imported {
  std::string glb;
  std::vector<std::string> read_notes, unkept;
};

void write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

// The child's limits: a malformed file must neither make Assimp run forever
// nor take the machine's memory (not under AddressSanitizer, whose shadow
// memory needs the address space), and the child must not outlive its
// parent: the parent's watchdog kills it in time, but a parent that is
// killed first (Ctrl+C, a fuzzer's timeout) would leave it spinning. CPU
// time is capped too, one second past the watchdog, in case both fail.
void limit_child(pid_t parent, std::chrono::milliseconds time_limit) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(1);  // the parent died before the line above
  const rlim_t seconds = static_cast<rlim_t>(time_limit.count() / 1000 + 2);
  const rlimit cpu = {seconds, seconds + 1};
  setrlimit(RLIMIT_CPU, &cpu);
#if !defined(__SANITIZE_ADDRESS__) && !(defined(__has_feature) && __has_feature(address_sanitizer))
  const rlim_t bytes = rlim_t(16) << 30;
  const rlimit limit = {bytes, bytes};
  setrlimit(RLIMIT_AS, &limit);
#endif
}

Imported import_in_child(const std::string& path, std::chrono::milliseconds time_limit) {
  const pid_t parent = getpid();
  int fds[2];
  if (pipe(fds) != 0) throw Error(path, "", std::string("cannot start the importer: ") + std::strerror(errno));
  const pid_t child = fork();
  if (child < 0) {
    close(fds[0]), close(fds[1]);
    throw Error(path, "", std::string("cannot start the importer: ") + std::strerror(errno));
  }
  if (child == 0) {
    close(fds[0]);
    limit_child(parent, time_limit);
    // The importer lives for one file: its buffers are better kept than
    // handed back to the kernel and faulted in again at the next growth
    // (malloc's defaults map each block past 128 KiB afresh and trim the
    // heap past 128 KiB free). Opening a 442k-vertex FBX: the child's 1.10 s
    // became 0.89 s.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    std::string message;
    try {
      auto import = reinterpret_cast<AssimpImport>(module_function("libkinema_assimp.so", "kinema_assimp_import", path));
      message = import(path);
    } catch (const Error& e) {
      message = "E" + e.place() + "\n" + e.problem();
    }
    write_all(fds[1], message);
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string message;
  char chunk[1 << 16];
  const auto deadline = std::chrono::steady_clock::now() + time_limit;
  bool late = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd ready = {fds[0], POLLIN, 0};
    const int polled = left.count() > 0 ? poll(&ready, 1, static_cast<int>(left.count())) : 0;
    if (polled < 0 && errno == EINTR) continue;
    if (polled == 0) {
      late = true;
      kill(child, SIGKILL);
      break;
    }
    const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    if (message.size() + static_cast<std::size_t>(n) > kMaxInputBytes) {
      kill(child, SIGKILL);
      break;
    }
    message.append(chunk, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (late) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%g", std::chrono::duration<double>(time_limit).count());
    throw Error(path, "", std::string("Assimp did not finish reading it within ") + seconds +
                              " s; the file is malformed or too large");
  }
  if (WIFSIGNALED(status))
    throw Error(path, "", "Assimp crashed reading it (signal " + std::to_string(WTERMSIG(status)) +
                              "); the file is malformed or uses a feature Assimp mishandles");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || message.empty())
    throw Error(path, "", "Assimp failed reading it (the importer exited with status " +
                              std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  if (message[0] == 'E') {
    const std::size_t newline = message.find('\n');
    throw Error(path, message.substr(1, newline - 1), newline == std::string::npos ? "" : message.substr(newline + 1));
  }
  const std::size_t newline = message.find('\n');
  if (message[0] != 'G' || newline == std::string::npos) throw Error(path, "", "the importer's answer is malformed");
  const json notes = json::parse(message.substr(1, newline - 1));
  Imported out;
  out.read_notes = notes["read"].get<std::vector<std::string>>();
  out.unkept = notes["unkept"].get<std::vector<std::string>>();
  message.erase(0, newline + 1);  // the GLB, kept in place: it is most of the message
  out.glb = std::move(message);
  return out;
}

}  // namespace

bool assimp_reads(const std::string& extension) { return kExtensions.count(extension) > 0; }

Model load_assimp(const std::string& path, std::chrono::milliseconds time_limit) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) throw Error(path, "", "cannot open the file: " + ec.message());
  if (size > kMaxInputBytes) throw Error(path, "", "the file is larger than " + std::to_string(kMaxInputBytes >> 20) + " MiB");
  Imported imported = import_in_child(path, time_limit);
  Model model = load_gltf_glb(path, std::move(imported.glb));
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  model.format = extension.substr(1);
  model.read_notes = std::move(imported.read_notes);
  if (model.format == "bvh")
    model.read_notes.push_back("no mesh in the file: the mesh is Assimp's drawing of the skeleton, each bone weighted to it");
  // What the glTF reader read past is the conversion's own (its grouping
  // nodes): what the file held that Kinema does not read is the importer's.
  model.unkept = std::move(imported.unkept);
  return model;
}

}  // namespace kinema
