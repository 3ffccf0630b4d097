#include "gl/egl_dispatch.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <type_traits>

#include "core/errors.hpp"

namespace glp::gl {
namespace {

struct Loaded {
  std::string path;
  EglEntryPoints fns;
  std::string error;  // "" when loaded
};

Loaded load(const std::string& path) {
  Loaded l;
  l.path = path;
  void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* why = ::dlerror();
    l.error = "cannot open libEGL: " + std::string(why ? why : path + ": dlopen failed");
    return l;
  }
  std::string missing;
  auto sym = [&](auto& member, const char* name) {
    member = reinterpret_cast<std::remove_reference_t<decltype(member)>>(::dlsym(h, name));
    if (!member) missing += (missing.empty() ? "" : ", ") + std::string(name);
  };
  EglEntryPoints& f = l.fns;
  sym(f.GetError, "eglGetError");
  sym(f.QueryString, "eglQueryString");
  sym(f.GetProcAddress, "eglGetProcAddress");
  sym(f.GetPlatformDisplay, "eglGetPlatformDisplay");
  sym(f.Initialize, "eglInitialize");
  sym(f.Terminate, "eglTerminate");
  sym(f.BindAPI, "eglBindAPI");
  sym(f.ChooseConfig, "eglChooseConfig");
  sym(f.CreateContext, "eglCreateContext");
  sym(f.DestroyContext, "eglDestroyContext");
  sym(f.MakeCurrent, "eglMakeCurrent");
  if (!missing.empty()) l.error = path + ": not an EGL 1.5 library (it lacks " + missing + ")";
  return l;
}

}  // namespace

const EglEntryPoints& linkedEglEntryPoints() {
  static const EglEntryPoints linked{&::eglGetError,    &::eglQueryString, &::eglGetProcAddress,
                                     &::eglGetPlatformDisplay, &::eglInitialize, &::eglTerminate,
                                     &::eglBindAPI,     &::eglChooseConfig, &::eglCreateContext,
                                     &::eglDestroyContext, &::eglMakeCurrent};
  return linked;
}

const EglEntryPoints& eglEntryPoints() {
  const char* env = std::getenv("GLP_EGL_LIBRARY");
  if (!env || !*env) return linkedEglEntryPoints();
  // The last library is found without a lock: a child forked while another thread held
  // it would wait forever.
  static std::atomic<const Loaded*> last{nullptr};
  static std::mutex m;
  static auto* all = new std::map<std::string, const Loaded*>;  // never destroyed
  const Loaded* l = last.load(std::memory_order_acquire);
  if (!l || l->path != env) {
    std::lock_guard<std::mutex> lock(m);
    const Loaded*& slot = (*all)[env];
    if (!slot) slot = new Loaded(load(env));
    l = slot;
    last.store(l, std::memory_order_release);
  }
  if (!l->error.empty()) throw BackendUnavailable("egl", l->error);
  return l->fns;
}

}  // namespace glp::gl
