#include "gl/implementations.hpp"

#include <fnmatch.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>

#include "gl/backend_fixed.hpp"
#include "gl/backend_gles1.hpp"
#include "gl/backend_glsl.hpp"
#include "gl/common_context.hpp"
#include "gl/common_isolate.hpp"
#include "gl/gles1_context.hpp"
#include "core/errors.hpp"

namespace glp::gl {
namespace {

std::atomic<bool> g_osmesa_preload{true};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

void setOsmesaPreload(bool on) { g_osmesa_preload = on; }
bool osmesaPreloadEnabled() { return g_osmesa_preload; }

std::string Implementation::kindName() const {
  switch (kind) {
    case Kind::Osmesa: return "osmesa";
    case Kind::Egl: return "egl";
    case Kind::EglVendor: return "egl-vendor";
    case Kind::EglGles1: return "egl-gles1";
  }
  return "?";
}

std::string Implementation::gles1Library() const {
  if (kind != Kind::EglGles1) return "";
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> dirs = {fs::path(path).parent_path()};
  const fs::path real = fs::canonical(path, ec);
  if (!ec && real.parent_path() != dirs[0]) dirs.push_back(real.parent_path());
  for (const fs::path& dir : dirs)
    for (const char* name : {"libGLESv1_CM.so.1", "libGLESv1_CM.so"}) {
      const fs::path p = dir / name;
      if (fs::exists(p, ec) && !fs::is_directory(p, ec)) return p.string();
    }
  return "";
}

std::vector<std::pair<std::string, std::string>> Implementation::childEnvironment() const {
  switch (kind) {
    case Kind::Osmesa: return {{"GLP_OSMESA_LIBRARY", path}};
    case Kind::Egl: return {{"GLP_EGL_LIBRARY", path}};
    case Kind::EglVendor: return {{"__EGL_VENDOR_LIBRARY_FILENAMES", path}};
    case Kind::EglGles1: return {{"GLP_EGL_LIBRARY", path}, {"GLP_GLES1_LIBRARY", gles1Library()}};
  }
  return {};
}

std::string Implementation::describe() const {
  switch (kind) {
    case Kind::Osmesa: return "libOSMesa " + path + " (implementation " + name + ")";
    case Kind::Egl: return "libEGL " + path + " (implementation " + name + ")";
    case Kind::EglVendor:
      return "the system libEGL with the glvnd vendor file " + path + " (implementation " + name + ")";
    case Kind::EglGles1: {
      const std::string gles1 = gles1Library();
      return "libEGL " + path + (gles1.empty() ? " (no libGLESv1_CM beside it)" : " and " + gles1) +
             " (implementation " + name + ")";
    }
  }
  return path;
}

Implementation parseImplementation(const std::string& arg) {
  const std::string opt = "--implementation";
  const std::string form = " (the form is NAME=KIND:PATH, KIND osmesa, egl, egl-vendor or egl-gles1)";
  const size_t eq = arg.find('=');
  if (eq == std::string::npos) throw InputError(opt, arg, "no '=' after the name" + form);
  Implementation impl;
  impl.name = arg.substr(0, eq);
  if (impl.name.empty()) throw InputError(opt, arg, "the name before '=' is empty" + form);
  for (char c : impl.name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
      throw InputError(opt, arg,
                       "the name \"" + impl.name + "\" holds '" + std::string(1, c) +
                           "'; a name is made of a-z, 0-9, '_' and '-' (it becomes the evaluator id suffix @NAME)");
  const std::string rest = arg.substr(eq + 1);
  const size_t colon = rest.find(':');
  if (colon == std::string::npos) throw InputError(opt, arg, "no ':' between KIND and PATH" + form);
  const std::string kind = rest.substr(0, colon);
  if (kind == "osmesa") impl.kind = Implementation::Kind::Osmesa;
  else if (kind == "egl") impl.kind = Implementation::Kind::Egl;
  else if (kind == "egl-vendor") impl.kind = Implementation::Kind::EglVendor;
  else if (kind == "egl-gles1") impl.kind = Implementation::Kind::EglGles1;
  else throw InputError(opt, arg, "unknown KIND \"" + kind + "\"; known: osmesa, egl, egl-vendor, egl-gles1");
  impl.path = rest.substr(colon + 1);
  if (impl.path.empty()) throw InputError(opt, arg, "the PATH after \"" + kind + ":\" is empty");
  std::error_code ec;
  if (!std::filesystem::exists(impl.path, ec))
    throw InputError(impl.path, "", "no such file (" + opt + " " + impl.name + ")");
  if (std::filesystem::is_directory(impl.path, ec))
    throw InputError(impl.path, "", "is a directory, not a library or vendor file (" + opt + " " + impl.name + ")");
  return impl;
}

ImplementationEvaluators::ImplementationEvaluators(const std::vector<std::string>& args) {
  for (const std::string& a : args) {
    Implementation impl = parseImplementation(a);
    for (const Implementation& have : impls_)
      if (have.name == impl.name)
        throw InputError("--implementation", a, "the name \"" + impl.name + "\" is given twice");
    if (implementationBackends(impl, false).empty())
      throw InputError("--implementation", a,
                       std::string("this build has no ") +
                           (impl.kind == Implementation::Kind::Osmesa ? "OSMesa" : "EGL") +
                           " evaluators (the library was not found at configure time)");
    impls_.push_back(std::move(impl));
  }
  named_.assign(impls_.size(), false);
}

bool ImplementationEvaluators::rendererIsMesaSoftware(size_t i) {
  static std::mutex m;
  static auto* known = new std::map<std::string, bool>;  // by kind and path; never destroyed
  const Implementation& impl = impls_[i];
  const std::string key = impl.kindName() + ":" + impl.path;
  {
    std::lock_guard<std::mutex> lock(m);
    if (auto it = known->find(key); it != known->end()) return it->second;
  }
  {
    bool mesa = true;
#ifdef GLP_HAVE_EGL
    if (impl.kind != Implementation::Kind::Osmesa) {
      IsolateOptions o = driverIsolateOptions("implementation " + impl.name, "llvmpipe", 60, true);
      for (auto& kv : impl.childEnvironment()) o.env.push_back(std::move(kv));
      const bool gles1 = impl.kind == Implementation::Kind::EglGles1;
      try {
        const IsolatedResult r = runIsolated(o, 0, [&](ChildOutput& out) {
          if (gles1) out.renderer = createGles1Context(4, 4)->renderer();
          else out.renderer = createEglContext(EglOptions{}, 4, 4)->renderer();
        });
        mesa = r.renderer.find("llvmpipe") != std::string::npos || r.renderer.find("softpipe") != std::string::npos;
      } catch (const std::exception&) {
        mesa = true;  // no context: the pinned evaluators report why
      }
    }
#endif
    std::lock_guard<std::mutex> lock(m);
    (*known)[key] = mesa;
    return mesa;
  }
}

std::vector<std::unique_ptr<Backend>> ImplementationEvaluators::rgba8Backends() {
  std::vector<std::unique_ptr<Backend>> out;
  for (size_t i = 0; i < impls_.size(); ++i)
    for (auto& b : implementationBackends(impls_[i], true,
                                          rendererIsMesaSoftware(i) ? RendererSet::MesaSoftware : RendererSet::Own))
      out.push_back(std::move(b));
  return out;
}

bool ImplementationEvaluators::names(const std::string& item) { return item.find('@') != std::string::npos; }

std::vector<std::string> ImplementationEvaluators::ids(bool rgba8) const {
  std::vector<std::string> v;
  for (const Implementation& impl : impls_)
    for (auto& b : implementationBackends(impl, rgba8)) v.push_back(b->id());
  return v;
}

std::vector<std::unique_ptr<Backend>> ImplementationEvaluators::take(const std::string& item) {
  std::vector<std::unique_ptr<Backend>> out;
  bool matched = false;
  const bool rgba8 = item.find("rgba8") != std::string::npos;
  const bool glob = item.find_first_of("*?[") != std::string::npos;
  for (size_t i = 0; i < impls_.size(); ++i)
    for (bool eight : {false, true}) {
      if (eight && !rgba8) continue;
      const RendererSet set =
          !glob ? RendererSet::Both : rendererIsMesaSoftware(i) ? RendererSet::MesaSoftware : RendererSet::Own;
      for (auto& b : implementationBackends(impls_[i], eight, set)) {
        if (fnmatch(item.c_str(), b->id().c_str(), 0) != 0) continue;
        matched = true;
        named_[i] = true;
        bool have = false;
        for (const auto& t : taken_) have = have || t == b->id();
        if (have) continue;
        taken_.push_back(b->id());
        out.push_back(std::move(b));
      }
    }
  if (matched) return out;
  const std::string name = item.substr(item.rfind('@') + 1);
  std::vector<std::string> names;
  bool known = false;
  for (const Implementation& impl : impls_) {
    names.push_back(impl.name);
    known = known || impl.name == name || name.find_first_of("*?[") != std::string::npos;
  }
  if (impls_.empty())
    throw InputError("--backends", item, "names an evaluator of an implementation (@NAME), but no --implementation is given");
  if (!known)
    throw InputError("--backends", item, "no --implementation is named \"" + name + "\"; given: " + joined(names));
  throw InputError("--backends", item,
                   "matches no evaluator of the --implementation given; theirs: " + joined(ids(false)) +
                       "; 8-bit read-back, by a name with rgba8: " + joined(ids(true)));
}

std::vector<std::unique_ptr<Backend>> ImplementationEvaluators::unnamed() {
  std::vector<std::unique_ptr<Backend>> out;
  for (size_t i = 0; i < impls_.size(); ++i) {
    if (named_[i]) continue;
    named_[i] = true;
    const RendererSet set = rendererIsMesaSoftware(i) ? RendererSet::MesaSoftware : RendererSet::Own;
    for (auto& b : implementationBackends(impls_[i], false, set)) {
      taken_.push_back(b->id());
      out.push_back(std::move(b));
    }
  }
  return out;
}

std::vector<std::unique_ptr<Backend>> implementationBackends(const Implementation& impl, bool rgba8,
                                                             RendererSet set) {
  setOsmesaPreload(false);
  auto shared = std::make_shared<const Implementation>(impl);
  std::vector<std::unique_ptr<Backend>> v;
  // The pinned ones name their driver; "" is the library's own renderer.
  std::vector<const char*> drivers;
  if (set != RendererSet::Own) drivers = {"llvmpipe", "softpipe"};
  if (set != RendererSet::MesaSoftware && impl.kind != Implementation::Kind::Osmesa) drivers.push_back("");
#ifdef GLP_HAVE_OSMESA
  if (impl.kind == Implementation::Kind::Osmesa)
    for (const char* driver : drivers) {
      auto b = std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Osmesa, driver, "", rgba8);
      b->setImplementation(shared);
      v.push_back(std::move(b));
    }
#endif
#ifdef GLP_HAVE_EGL
  if (impl.kind == Implementation::Kind::Egl || impl.kind == Implementation::Kind::EglVendor) {
    for (const char* driver : drivers) {
      auto b = std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Egl, driver, "", rgba8);
      b->setImplementation(shared);
      v.push_back(std::move(b));
    }
    if (!rgba8)
      for (const char* driver : drivers)
        for (auto stage : {GlslOptions::Stage::PerVertex, GlslOptions::Stage::PerFragment}) {
          auto b = std::make_unique<GlslBackend>(stage, driver);
          b->setImplementation(shared);
          v.push_back(std::move(b));
        }
  }
  if (impl.kind == Implementation::Kind::EglGles1 && !rgba8)
    for (bool fixed : {false, true})
      for (const char* driver : drivers) {
        auto b = std::make_unique<Gles1Backend>(driver, fixed);
        b->setImplementation(shared);
        v.push_back(std::move(b));
      }
#endif
  (void)shared;
  (void)drivers;
  return v;
}

}  // namespace glp::gl
