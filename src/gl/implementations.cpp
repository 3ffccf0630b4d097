#include "gl/implementations.hpp"

#include <fnmatch.h>

#include <atomic>
#include <filesystem>

#include "gl/backend_fixed.hpp"
#include "gl/backend_glsl.hpp"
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
  }
  return "?";
}

std::vector<std::pair<std::string, std::string>> Implementation::childEnvironment() const {
  switch (kind) {
    case Kind::Osmesa: return {{"GLP_OSMESA_LIBRARY", path}};
    case Kind::Egl: return {{"GLP_EGL_LIBRARY", path}};
    case Kind::EglVendor: return {{"__EGL_VENDOR_LIBRARY_FILENAMES", path}};
  }
  return {};
}

std::string Implementation::describe() const {
  switch (kind) {
    case Kind::Osmesa: return "libOSMesa " + path + " (implementation " + name + ")";
    case Kind::Egl: return "libEGL " + path + " (implementation " + name + ")";
    case Kind::EglVendor:
      return "the system libEGL with the glvnd vendor file " + path + " (implementation " + name + ")";
  }
  return path;
}

Implementation parseImplementation(const std::string& arg) {
  const std::string opt = "--implementation";
  const std::string form = " (the form is NAME=KIND:PATH, KIND osmesa, egl or egl-vendor)";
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
  else throw InputError(opt, arg, "unknown KIND \"" + kind + "\"; known: osmesa, egl, egl-vendor");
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
  for (size_t i = 0; i < impls_.size(); ++i)
    for (bool eight : {false, true}) {
      if (eight && !rgba8) continue;
      for (auto& b : implementationBackends(impls_[i], eight)) {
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
    for (auto& b : implementationBackends(impls_[i], false)) {
      taken_.push_back(b->id());
      out.push_back(std::move(b));
    }
  }
  return out;
}

std::vector<std::unique_ptr<Backend>> implementationBackends(const Implementation& impl, bool rgba8) {
  setOsmesaPreload(false);
  auto shared = std::make_shared<const Implementation>(impl);
  std::vector<std::unique_ptr<Backend>> v;
  const bool osmesa = impl.kind == Implementation::Kind::Osmesa;
#ifdef GLP_HAVE_OSMESA
  if (osmesa)
    for (const char* driver : {"llvmpipe", "softpipe"}) {
      auto b = std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Osmesa, driver, "", rgba8);
      b->setImplementation(shared);
      v.push_back(std::move(b));
    }
#endif
#ifdef GLP_HAVE_EGL
  if (!osmesa) {
    for (const char* driver : {"llvmpipe", "softpipe"}) {
      auto b = std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Egl, driver, "", rgba8);
      b->setImplementation(shared);
      v.push_back(std::move(b));
    }
    if (!rgba8)
      for (const char* driver : {"llvmpipe", "softpipe"})
        for (auto stage : {GlslOptions::Stage::PerVertex, GlslOptions::Stage::PerFragment}) {
          auto b = std::make_unique<GlslBackend>(stage, driver);
          b->setImplementation(shared);
          v.push_back(std::move(b));
        }
  }
#endif
  (void)osmesa;
  (void)shared;
  return v;
}

}  // namespace glp::gl
