#include "gl/selection.hpp"

#include <fnmatch.h>

#include "gl/backend_fixed.hpp"
#include "gl/backend_gles1.hpp"
#include "gl/backend_glsl.hpp"
#include "gl/backend_reference.hpp"
#include "core/errors.hpp"
#include "core/scene_json.hpp"

namespace glp {

namespace {

const GlslBug kAllBugs[] = {GlslBug::SpecularWithoutFacingTest, GlslBug::AttenuationOffAmbient,
                            GlslBug::SpotIgnoredOnDirectional,  GlslBug::BackFaceFrontNormal,
                            GlslBug::RescaleAsNormalize,        GlslBug::HalfVectorWrongViewer,
                            GlslBug::UnguardedPow,              GlslBug::DiffuseHalfPercentHigh};

std::string trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::string knownList(const std::vector<std::string>& ids) {
  std::string s;
  for (auto& id : ids) s += (s.empty() ? "" : ", ") + id;
  return s;
}

}  // namespace

std::vector<std::unique_ptr<Backend>> makeOptInBackends() {
  std::vector<std::unique_ptr<Backend>> v = makeUberGlslBackends();
  for (auto& b : makeRobustGlslBackends()) v.push_back(std::move(b));
  for (auto& b : makeOptInReferenceBackends()) v.push_back(std::move(b));
  return v;
}

std::vector<std::string> plantedBugNames() {
  std::vector<std::string> v;
  for (GlslBug b : kAllBugs) v.push_back(glslBugName(b));
  return v;
}

EvaluatorItem parseEvaluatorItem(const std::string& item) {
  static const std::string kUser = "user-glsl:", kUserGles2 = "user-gles2:", kDevice = "ff-egl-device:";
  EvaluatorItem e;
  if (item.compare(0, kUser.size(), kUser) == 0) {
    e.kind = EvaluatorItem::Kind::UserGlsl;
    e.name = item.substr(kUser.size());
  } else if (item.compare(0, kUserGles2.size(), kUserGles2) == 0) {
    e.kind = EvaluatorItem::Kind::UserGles2;
    e.name = item.substr(kUserGles2.size());
  } else if (item.compare(0, kDevice.size(), kDevice) == 0) {
    e.kind = EvaluatorItem::Kind::EglDevice;
    e.name = item.substr(kDevice.size());
    if (e.name.empty()) throw InputError("--backends", item, "name the EGL device (see `glparity devices`)");
  }
  return e;
}

BackendSelection selectBackends(const std::string& spec_in) {
  BackendSelection sel;
  const std::string spec = trim(spec_in);
  std::vector<std::unique_ptr<Backend>> all = makeAllBackends();
  if (spec.empty() || spec == "all") {
    sel.backends = std::move(all);
    return sel;
  }
  sel.explicit_request = true;
  std::vector<std::string> ids;
  for (auto& b : all) ids.push_back(b->id());
  std::vector<bool> taken(all.size(), false);
  size_t start = 0;
  while (start <= spec.size()) {
    size_t comma = spec.find(',', start);
    if (comma == std::string::npos) comma = spec.size();
    const std::string item = trim(spec.substr(start, comma - start));
    start = comma + 1;
    if (item.empty()) throw InputError("--backends", "", "empty item in the list \"" + spec + "\"");
    const size_t plus = item.find("+bug-");
    if (plus != std::string::npos) {
      const std::string base = item.substr(0, plus), bug_name = item.substr(plus + 5);
      GlslBug bug = GlslBug::None;
      for (GlslBug b : kAllBugs)
        if (glslBugName(b) == bug_name) bug = b;
      if (bug == GlslBug::None) {
        std::string names;
        for (auto& n : plantedBugNames()) names += (names.empty() ? "" : ", ") + n;
        throw InputError("--backends", item, "unknown planted bug \"" + bug_name + "\"; known: " + names);
      }
      // glsl-<stage>-<driver>
      const std::string vtx = "glsl-vertex-", frag = "glsl-fragment-";
      GlslOptions::Stage stage;
      std::string driver;
      if (base.rfind(vtx, 0) == 0) {
        stage = GlslOptions::Stage::PerVertex;
        driver = base.substr(vtx.size());
      } else if (base.rfind(frag, 0) == 0) {
        stage = GlslOptions::Stage::PerFragment;
        driver = base.substr(frag.size());
      } else {
        throw InputError("--backends", item, "planted bugs exist only for the GLSL evaluators (glsl-vertex-*, glsl-fragment-*)");
      }
      bool known = false;
      for (auto& id : ids) known = known || id == base;
      if (!known)
        throw InputError("--backends", item, "no evaluator \"" + base + "\" in this build; known: " + knownList(ids));
      sel.backends.push_back(std::make_unique<GlslBackend>(stage, driver, bug));
      continue;
    }
    bool matched = false;
    for (size_t i = 0; i < all.size(); ++i) {
      if (fnmatch(item.c_str(), ids[i].c_str(), 0) == 0) {
        matched = true;
        if (!taken[i]) {
          taken[i] = true;
          sel.backends.push_back(std::move(all[i]));
        }
      }
    }
    // The 8-bit read-back evaluators: by an id or glob that names "rgba8" only, so that
    // ff-*, * and the default selection keep meaning the float ones.
    if (item.find("rgba8") != std::string::npos)
      for (auto& b : makeRgba8FixedFunctionBackends()) {
        if (fnmatch(item.c_str(), b->id().c_str(), 0) != 0) continue;
        matched = true;
        bool have = false;
        for (auto& h : sel.backends) have = have || h->id() == b->id();
        if (!have) sel.backends.push_back(std::move(b));
      }
    // The GLES 1.1 evaluators (backend_gles1.hpp): likewise, by an item that names "gles1".
    if (item.find("gles1") != std::string::npos)
      for (auto& b : makeGles1Backends()) {
        if (fnmatch(item.c_str(), b->id().c_str(), 0) != 0) continue;
        matched = true;
        bool have = false;
        for (auto& h : sel.backends) have = have || h->id() == b->id();
        if (!have) sel.backends.push_back(std::move(b));
      }
    if (!matched) {
      // Opt-in evaluators (the uber-shader and robust GLSL variants) are taken by their
      // exact id only, so that a glob such as glsl-* keeps meaning the project's GLSL.
      std::vector<std::unique_ptr<Backend>> opt_in = makeOptInBackends();
      std::vector<std::string> opt_ids;
      for (auto& b : opt_in) {
        opt_ids.push_back(b->id());
        if (matched || b->id() != item) continue;
        matched = true;
        bool have = false;
        for (auto& h : sel.backends) have = have || h->id() == item;
        if (!have) sel.backends.push_back(std::move(b));
      }
      if (matched) continue;
      // The evaluator may exist in general but have been left out of this build.
      std::vector<std::string> rgba8_ids;
      for (auto& b : makeRgba8FixedFunctionBackends()) rgba8_ids.push_back(b->id());
      std::vector<std::string> gles1_ids;
      for (auto& b : makeGles1Backends()) gles1_ids.push_back(b->id());
      std::vector<std::string_view> every(ids.begin(), ids.end());
      every.insert(every.end(), opt_ids.begin(), opt_ids.end());
      every.insert(every.end(), rgba8_ids.begin(), rgba8_ids.end());
      every.insert(every.end(), gles1_ids.begin(), gles1_ids.end());
      const std::string near = scene_detail::nearestName(item, every);
      throw InputError("--backends", item,
                       "matches no evaluator in this build" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                           "; known: " + knownList(ids) +
                           (opt_ids.empty() ? "" : "; opt-in, by exact id: " + knownList(opt_ids)) +
                           (rgba8_ids.empty() ? "" : "; 8-bit read-back, by a name with rgba8: " + knownList(rgba8_ids)) +
                           (gles1_ids.empty() ? "" : "; OpenGL ES 1.1, by a name with gles1: " + knownList(gles1_ids)) +
                           " (run `glparity backends`)");
    }
  }
  return sel;
}

namespace gl {

/// A GLSL evaluator with a planted bug that `run`'s selection may not know
/// ("glsl-vertex-llvmpipe+bug-unguarded-pow", also on the robust variant), or null.
std::unique_ptr<Backend> plantedGlsl(const std::string& item) {
  const size_t plus = item.find("+bug-");
  if (plus == std::string::npos) return nullptr;
  const std::string base = item.substr(0, plus), name = item.substr(plus + 5);
  GlslOptions o;
  bool found = false;
  for (int b = 1; b <= int(GlslBug::DiffuseHalfPercentHigh); ++b)
    if (glslBugName(GlslBug(b)) == name) {
      o.bug = GlslBug(b);
      found = true;
    }
  if (!found) return nullptr;
  std::string rest;
  if (base.rfind("glsl-vertex-", 0) == 0) {
    o.stage = GlslOptions::Stage::PerVertex;
    rest = base.substr(12);
  } else if (base.rfind("glsl-fragment-", 0) == 0) {
    o.stage = GlslOptions::Stage::PerFragment;
    rest = base.substr(14);
  } else {
    return nullptr;
  }
  if (rest.rfind("robust-", 0) == 0) {
    o.robust = true;
    rest = rest.substr(7);
  }
  if (rest != "llvmpipe" && rest != "softpipe") return nullptr;
#ifndef GLP_HAVE_EGL
  return nullptr;
#else
  return std::make_unique<GlslBackend>(o, rest);
#endif
}

/// "glsl-vertex-robust-llvmpipe" → "glsl-vertex-llvmpipe"; "" when not a robust id.
std::string plainVariantOf(const std::string& id) {
  const std::string tag = "-robust-";
  const size_t at = id.find(tag);
  if (id.rfind("glsl-", 0) != 0 || at == std::string::npos) return "";
  return id.substr(0, at) + "-" + id.substr(at + tag.size());
}

}  // namespace gl

}  // namespace glp
