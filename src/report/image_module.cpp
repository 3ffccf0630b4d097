#include "report/image_module.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "core/data_dir.hpp"
#include "core/errors.hpp"

#ifndef GLP_IMAGE_MODULE_NAME
#define GLP_IMAGE_MODULE_NAME "libglparity_oiio.so"
#endif
#ifndef GLP_IMAGE_MODULE_INSTALL_REL
#define GLP_IMAGE_MODULE_INSTALL_REL "../lib/glparity"
#endif

namespace glp::imageio {

namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_loaded{false};

/// The places the module is looked for, in order (image_module.hpp).
std::vector<fs::path> candidates() {
  std::vector<fs::path> r;
  if (const char* env = std::getenv("GLP_IMAGE_MODULE"); env && *env) {
    r.emplace_back(env);
    return r;  // named explicitly: only there
  }
  if (const std::string exe_dir = executableDir(); !exe_dir.empty()) {
    r.push_back(fs::path(exe_dir) / GLP_IMAGE_MODULE_INSTALL_REL / GLP_IMAGE_MODULE_NAME);
    r.push_back(fs::path(exe_dir) / GLP_IMAGE_MODULE_NAME);
  }
#ifdef GLP_IMAGE_MODULE_BUILD_PATH
  r.emplace_back(GLP_IMAGE_MODULE_BUILD_PATH);
#endif
  return r;
}

const Module* load() {
  const std::vector<fs::path> where = candidates();
  std::string tried;
  for (const fs::path& p : where) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      tried += (tried.empty() ? "" : ", ") + p.string() + " (not there)";
      continue;
    }
    void* h = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char* why = ::dlerror();
      throw InputError(p.string(), "", std::string("cannot load the image module (OpenImageIO): ") +
                                           (why ? why : "dlopen failed"));
    }
    auto abi = reinterpret_cast<int (*)()>(::dlsym(h, "glparity_image_module_abi"));
    auto get = reinterpret_cast<const Module* (*)()>(::dlsym(h, "glparity_image_module"));
    if (!abi || !get)
      throw InputError(p.string(), "", "not a glparity image module (its entry points are missing)");
    if (abi() != kModuleAbi)
      throw InputError(p.string(), "", "the image module is of another glparity version (interface " +
                                           std::to_string(abi()) + ", this glparity needs " +
                                           std::to_string(kModuleAbi) + ")");
    // Never closed: the module lives as long as the process.
    return get();
  }
  throw InputError(where.empty() ? std::string(GLP_IMAGE_MODULE_NAME) : where.front().string(), "",
                   "the image module (OpenImageIO) is not installed; looked at: " + tried +
                       " (set GLP_IMAGE_MODULE to its path)");
}

}  // namespace

const Module& imageModule() {
  static std::mutex m;
  static const Module* module = nullptr;
  std::lock_guard<std::mutex> lock(m);
  if (!module) {
    module = load();
    g_loaded = true;
  }
  return *module;
}

bool imageModuleLoaded() { return g_loaded; }

ImageData readImage(const std::string& path) {
  ImageData d;
  const std::string err = imageModule().read(path, d);
  if (!err.empty()) throw InputError(path, "", "cannot read image: " + err);
  return d;
}

}  // namespace glp::imageio
