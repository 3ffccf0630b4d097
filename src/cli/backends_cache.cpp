#include "cli/backends_cache.hpp"

#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "cli/cli.hpp"
#include "core/provenance.hpp"

namespace glp::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kCacheFormat = 1;

json fileKey(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return json{{"path", path}, {"missing", true}};
  return json{{"path", path},
              {"size", static_cast<long long>(st.st_size)},
              {"mtime_ns", static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec}};
}

/// The folders of the GL libraries this process loaded (libEGL, libGLdispatch: linked in).
std::vector<std::string> glLibraryDirs() {
  std::vector<std::string> dirs;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* data) {
        auto* d = static_cast<std::vector<std::string>*>(data);
        const std::string name = info->dlpi_name ? info->dlpi_name : "";
        const std::string base = fs::path(name).filename().string();
        if (base.rfind("libEGL", 0) == 0 || base.rfind("libGL", 0) == 0 || base.rfind("libOSMesa", 0) == 0) {
          std::error_code ec;
          const std::string dir = fs::canonical(fs::path(name), ec).parent_path().string();
          if (!ec && std::find(d->begin(), d->end(), dir) == d->end()) d->push_back(dir);
        }
        return 0;
      },
      &dirs);
  return dirs;
}

bool isGlLibrary(const std::string& base) {
  for (const char* p : {"libOSMesa", "libEGL", "libGL", "libGLES", "libglapi", "libgallium", "libgbm", "libLLVM"})
    if (base.rfind(p, 0) == 0 && base.find(".so") != std::string::npos) return true;
  return false;
}

json currentKey() {
  json k;
  k["format"] = kCacheFormat;
  k["tool_version"] = toolVersion();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  k["glparity"] = fileKey(ec ? std::string() : exe.string());
  json files = json::array();
  std::vector<std::string> dirs = glLibraryDirs();
  if (const char* p = std::getenv("LIBGL_DRIVERS_PATH"); p && *p) dirs.emplace_back(p);
  for (const std::string& dir : dirs) {
    std::vector<std::string> names;
    for (const fs::path& d : {fs::path(dir), fs::path(dir) / "dri"})
      for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string base = it->path().filename().string();
        if (isGlLibrary(base) || (d.filename() == "dri" && base.find("_dri.so") != std::string::npos))
          names.push_back(it->path().string());
      }
    std::sort(names.begin(), names.end());
    for (const std::string& n : names) files.push_back(fileKey(n));
  }
  for (const char* vendor_dir : {"/usr/share/glvnd/egl_vendor.d", "/etc/glvnd/egl_vendor.d"})
    for (fs::directory_iterator it(vendor_dir, ec), end; !ec && it != end; it.increment(ec))
      files.push_back(fileKey(it->path().string()));
  k["files"] = files;
  json env = json::object();
  for (const char* v : {"GALLIUM_DRIVER", "LIBGL_ALWAYS_SOFTWARE", "LIBGL_DRIVERS_PATH", "__EGL_VENDOR_LIBRARY_FILENAMES",
                        "__EGL_VENDOR_LIBRARY_DIRS", "EGL_PLATFORM", "MESA_LOADER_DRIVER_OVERRIDE", "LD_LIBRARY_PATH",
                        "LD_PRELOAD", "GLP_OSMESA_LIBRARY", "GLP_EGL_LIBRARY", "GLP_GLES1_LIBRARY", "LP_NUM_THREADS",
                        "GALLIVM_PERF", "MESA_GL_VERSION_OVERRIDE", "MESA_GLSL_VERSION_OVERRIDE"})
    if (const char* val = std::getenv(v)) env[v] = val;
  k["env"] = env;
  return k;
}

}  // namespace

std::string backendsCachePath() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return (fs::path(x) / "glparity" / "backends.json").string();
  if (const char* h = std::getenv("HOME"); h && *h)
    return (fs::path(h) / ".cache" / "glparity" / "backends.json").string();
  return "";
}

namespace {

constexpr size_t kKeptKeys = 8;  // one entry per environment, the newest first

json readFile() {
  const std::string path = backendsCachePath();
  if (path.empty()) return json();
  std::ifstream in(path);
  if (!in) return json();
  std::stringstream ss;
  ss << in.rdbuf();
  json j = json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("entries") || !j["entries"].is_array()) return json();
  return j;
}

}  // namespace

std::optional<ProbeResults> readBackendsCache() {
  const json j = readFile();
  if (j.is_null()) return std::nullopt;
  const json key = currentKey();
  for (const json& e : j["entries"]) {
    if (!e.is_object() || !e.contains("key") || e["key"] != key || !e.contains("probes") || !e["probes"].is_object())
      continue;
    ProbeResults r;
    for (const auto& [id, why] : e["probes"].items()) {
      if (why.is_null()) r[id] = std::nullopt;
      else if (why.is_string()) r[id] = why.get<std::string>();
      else return std::nullopt;
    }
    return r;
  }
  return std::nullopt;
}

std::string writeBackendsCache(const ProbeResults& results) {
  const std::string path = backendsCachePath();
  if (path.empty()) return "neither XDG_CACHE_HOME nor HOME is set";
  json probes = json::object();
  for (const auto& [id, why] : results) probes[id] = why ? json(*why) : json(nullptr);
  const json key = currentKey();
  json entries = json::array({json{{"key", key}, {"probes", probes}}});
  const json old = readFile();
  if (!old.is_null())
    for (const json& e : old["entries"])
      if (entries.size() < kKeptKeys && e.is_object() && e.contains("key") && e["key"] != key) entries.push_back(e);
  try {
    writeFileAtomic(path, json{{"entries", entries}}.dump(1) + "\n");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace glp::cli
