#include "editor/recovery/recovery_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "editor/session/session.h"
#include "kinema/document/document_file.h"
#include "kinema/offline/file_io.h"
#include "kinema/runtime/error.h"

namespace kinema::editor {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// 64-bit FNV-1a: stable across builds and compilers (std::hash is not), so a
// newer kinema finds the recovery file an older one wrote.
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

// A readable part of the name: letters, digits, '-' and '_' of the stem, at most 40.
std::string readable(const std::string& stem) {
  std::string out;
  for (char c : stem) {
    if (out.size() == 40) break;
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
    out += plain ? c : '_';
  }
  return out.empty() ? "document" : out;
}

std::string absolute_path(const std::string& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(fs::absolute(path), ec);
  return (ec ? fs::absolute(path).lexically_normal() : canonical).string();
}

[[noreturn]] void fail_io(const std::string& file, const std::string& what) {
  throw Error(file, "", what + ": " + std::strerror(errno));
}

void write_all(int fd, const std::string& content, const std::string& file) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail_io(file, "cannot write the recovery file");
    done += static_cast<std::size_t>(n);
  }
}

// Closes a file descriptor on every path out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string recovery_folder() {
  const char* state = std::getenv("XDG_STATE_HOME");
  if (state && *state && fs::path(state).is_absolute()) return (fs::path(state) / "kinema").string();
  const char* home = std::getenv("HOME");
  if (home && *home) return (fs::path(home) / ".local" / "state" / "kinema").string();
  throw Error("recovery", "", "neither XDG_STATE_HOME nor HOME is set, so there is no folder for recovery files");
}

std::string recovery_file(const std::string& folder, const Document& doc) {
  const bool untitled = doc.path.empty();
  const std::string key = untitled ? "untitled:" + absolute_path(doc.rig->path) : "document:" + absolute_path(doc.path);
  const std::string stem = untitled ? "untitled-" + fs::path(doc.rig->path).stem().string() : fs::path(doc.path).stem().string();
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a(key)));
  return (fs::path(folder) / (readable(stem) + "-" + hash + ".kinema")).string();
}

std::string recovery_text(const Document& doc, const std::string& file) {
  json root = json::parse(document_to_json(doc, file));
  root["recovers"] = doc.path.empty() ? json(nullptr) : json(absolute_path(doc.path));
  return root.dump(1) + "\n";
}

void write_recovery(const std::string& file, const Document& doc) {
  const std::string text = recovery_text(doc, file);
  const fs::path target(file), folder = target.parent_path();
  std::error_code ec;
  // Private to the user, as the XDG rules ask of state folders: it holds their work.
  if (fs::create_directories(folder, ec)) fs::permissions(folder, fs::perms::owner_all, ec);
  if (ec) throw Error(folder.string(), "", "cannot create the recovery folder: " + ec.message());
  // The process id keeps two editors on one document from sharing a temporary file.
  const std::string temporary = (folder / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
  try {
    Fd out{::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600)};
    if (out.fd < 0) fail_io(file, "cannot create the recovery file");
    write_all(out.fd, text, file);
    // On disk before the rename, so a power cut leaves the old file or the new one, never an empty one.
    if (::fsync(out.fd) != 0) fail_io(file, "cannot flush the recovery file to disk");
    if (::rename(temporary.c_str(), file.c_str()) != 0) fail_io(file, "cannot replace the recovery file");
  } catch (const Error&) {
    ::unlink(temporary.c_str());
    throw;
  }
  // The rename itself is durable only once the folder is flushed.
  Fd dir{::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (dir.fd < 0 || ::fsync(dir.fd) != 0) fail_io(folder.string(), "cannot flush the recovery folder to disk");
}

Document read_recovery(const std::string& file) {
  Document doc = open_document(file);
  const json root = json::parse(read_file(file));  // valid: open_document has parsed it
  const auto recovers = root.find("recovers");
  if (recovers == root.end()) throw Error(file, "recovers", "missing: a recovery file names the document it recovers");
  if (recovers->is_null()) {
    doc.path.clear();
  } else if (recovers->is_string() && fs::path(recovers->get<std::string>()).is_absolute()) {
    doc.path = recovers->get<std::string>();
  } else {
    throw Error(file, "recovers", "must be null (untitled) or the absolute path of the document it recovers");
  }
  return doc;
}

std::string newest_recovery(const std::string& folder) {
  std::error_code ec;
  fs::directory_iterator it(folder, ec), end;
  std::string newest;
  fs::file_time_type newest_time{};
  for (; !ec && it != end; it.increment(ec)) {
    const fs::path p = it->path();
    const std::string name = p.filename().string();
    // Temporary files start with '.', damaged ones end in .corrupt-<time>.
    if (name.empty() || name[0] == '.' || p.extension() != ".kinema" || !it->is_regular_file(ec)) continue;
    const fs::file_time_type t = it->last_write_time(ec);
    if (!ec && (newest.empty() || t > newest_time)) {
      newest = p.string();
      newest_time = t;
    }
  }
  return newest;
}

std::string move_aside(const std::string& file) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  std::string aside = file + ".corrupt-" + stamp;
  for (int n = 2; fs::exists(aside); ++n) aside = file + ".corrupt-" + stamp + "-" + std::to_string(n);
  std::error_code ec;
  fs::rename(file, aside, ec);
  if (ec) throw Error(file, "", "cannot move the damaged recovery file aside: " + ec.message());
  return aside;
}

}  // namespace kinema::editor
