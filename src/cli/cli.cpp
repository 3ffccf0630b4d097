#include "cli/cli.hpp"
#include "core/data_dir.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/errors.hpp"
#include "core/shell_word.hpp"

namespace glp::cli {

namespace fs = std::filesystem;

std::vector<Command>& commandRegistry() {
  static std::vector<Command> registry;
  return registry;
}

std::string defaultScenePath() {
  const std::string data = dataDir();  // "" when no data directory is found: ./scenes then
  const fs::path scene = fs::path(data.empty() ? "." : data) / "scenes" / "default.json";
  std::error_code ec;
  if (fs::is_regular_file(scene, ec)) return data.empty() ? (fs::path("scenes") / "default.json").string() : scene.string();
  throw InputError(scene.string(), "",
                   "the default scene is missing (give a scene file on the command line, or set GLP_DATA_DIR to "
                   "the folder that holds scenes/)");
}

std::string quotedPath(const std::string& path) { return shellWord(path); }

std::vector<Scene> loadScenes(const std::vector<std::string>& paths) {
  std::vector<Scene> all;
  for (const auto& p : paths)
    for (auto& s : doing("reading the scene file " + quotedPath(p), [&] { return loadSceneFile(p); }))
      all.push_back(std::move(s));
  return all;
}

std::string readTextFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "", "cannot read the " + what + ": is a folder, not a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    const int err = errno;
    const std::string why = !fs::exists(path, ec) ? "no such file" : std::strerror(err);
    throw InputError(path, "", "cannot read the " + what + ": " + why);
  }
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

namespace {

void writeFileAtomicUnwrapped(const std::string& path, const std::string& content) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(path, "", "cannot create the directory " + target.parent_path().string() + ": " + ec.message());
  }
  if (fs::is_directory(target, ec)) throw InputError(path, "", "is a directory, not a file");
  static std::atomic<unsigned> counter{0};
  const fs::path tmp = target.string() + ".tmp." + std::to_string(::getpid()) + "." +
                       std::to_string(counter++);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(path, "", "cannot write (temporary file " + tmp.string() + " could not be created)");
    f.write(content.data(), std::streamsize(content.size()));
    f.flush();
    if (!f) {
      f.close();
      fs::remove(tmp, ec);
      throw InputError(path, "", "writing failed (disk full?)");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    throw InputError(path, "", "cannot rename the temporary file into place: " + ec.message());
  }
}

}  // namespace

void writeFileAtomic(const std::string& path, const std::string& content) {
  doing("writing " + quotedPath(path), [&] { writeFileAtomicUnwrapped(path, content); });
}

namespace {

/// The nearest folder on the way to `p` that exists must be a folder (a regular file
/// there makes every path below it impossible).
void checkWay(const fs::path& p, const std::string& option) {
  for (fs::path up = p.parent_path(); !up.empty(); up = up.parent_path()) {
    std::error_code ec;
    const fs::file_status st = fs::status(up, ec);
    if (fs::exists(st)) {
      if (!fs::is_directory(st))
        throw InputError(p.string(), option, "cannot be written: " + up.string() + " is a file, not a folder");
      return;
    }
    if (up == up.parent_path()) return;  // the root
  }
}

}  // namespace

void checkOutputFile(const std::string& path, const std::string& option) {
  checkWay(path, option);
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, option, "is a folder, not a file");
}

void checkOutputDir(const std::string& path, const std::string& option) {
  const fs::path p(path);
  checkWay(p, option);
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (fs::exists(st) && !fs::is_directory(st)) throw InputError(path, option, "is a file, not a folder");
}

bool progressToTerminal() { return ::isatty(STDERR_FILENO) == 1; }

bool useColor(const std::string& mode) {
  if (mode == "always") return true;
  if (mode == "never") return false;
  const char* no_color = std::getenv("NO_COLOR");
  const char* term = std::getenv("TERM");
  return ::isatty(STDOUT_FILENO) == 1 && !(no_color && *no_color) && !(term && std::string(term) == "dumb");
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> v;
  size_t start = 0;
  while (start <= s.size()) {
    size_t c = s.find(',', start);
    if (c == std::string::npos) c = s.size();
    std::string item = s.substr(start, c - start);
    if (!item.empty()) v.push_back(item);
    start = c + 1;
  }
  return v;
}

std::vector<std::pair<std::string, std::string>> requestedUnavailable(const EvaluatorSelection& sel,
                                                                      double timeout_s) {
  std::vector<std::pair<std::string, std::string>> v;
  for (size_t k = 0; k < sel.backends.size(); ++k) {
    Backend* b = sel.backends[k].get();
    if (auto why = b->unavailableReason()) {
      if (sel.requested[k]) v.emplace_back(b->id(), *why);
    } else if (b->kind() == EvaluatorKind::UserGlsl) {
      doing("compiling the user GLSL shader " + quotedPath(b->id()), [&] { b->checkUsable(timeout_s); });
    }
  }
  return v;
}

}  // namespace glp::cli
