// Reduction of a failing case to a minimal state that still fails the same term: a
// greedy delta debugging over the scene file (Zeller's ddmin, one change at a time).
// Each candidate is the current state with one simplification; it is kept when the
// evaluator still fails the target term (same kind, same light, same deviation or
// none). Passes repeat until none keeps a change or the budget is spent. The
// simplifications, in order: drop lights, renumber the rest from GL_LIGHT0, switch
// enables off (two-sided, local viewer, separate specular, colour material, normalize,
// rescale, clamp back on), give the back face the front material, remove spots and
// attenuation and non-unit w, zero or whiten colours, simplify exponents, reset the
// light model ambient and the light modelview, round the remaining vectors.
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>

#include "judge/check.hpp"
#include "core/errors.hpp"
#include "core/scene_fields.hpp"
#include "tools/sweep/sweep.hpp"
#include "tools/sweep/sweep_output.hpp"

namespace glp::sweep {
namespace {

using nlohmann::json;

struct State {
  json scene;
  int light = -1;  // the target's light index in `scene`
};

/// A candidate: a simplification (named by `key`, stable while other parts of the
/// state change) applied to the current state.
struct Candidate {
  std::string key;
  State state;
};

json rgba(double r, double g, double b, double a) { return json::array({r, g, b, a}); }

bool lightsHave(const json& s) { return s.contains("lights") && s["lights"].is_array(); }

/// Round to `digits` significant digits.
double roundSig(double x, int digits) {
  if (x == 0 || !std::isfinite(x)) return x;
  const double m = std::pow(10.0, digits - 1 - int(std::floor(std::log10(std::fabs(x)))));
  return std::round(x * m) / m;
}

/// The simpler values of a field, simplest first: only those ranked before the
/// current value are offered (all when it is none of them), so that no two
/// simplifications undo each other and the reduction terminates.
std::vector<json> simpler(const json& current, const std::vector<json>& ranked) {
  std::vector<json> out;
  for (const json& v : ranked) {
    if (v == current) return out;
    out.push_back(v);
  }
  return out;
}

/// Every single-step simplification of `st`, in the order they are tried.
std::vector<Candidate> candidates(const State& st) {
  std::vector<Candidate> out;
  std::string key;  // of the simplification being added
  auto add = [&](const json& s, int light) {
    if (s != st.scene) out.push_back({key, {s, light}});
  };
  const json& s0 = st.scene;
  // Lights: drop each but the target's; then renumber from 0.
  if (lightsHave(s0)) {
    const json& L = s0["lights"];
    for (size_t i = 0; i < L.size(); ++i) {
      if (L[i].value("index", -1) == st.light) continue;
      key = "drop light " + L[i].value("index", json(-1)).dump();
      json s = s0;
      s["lights"].erase(i);
      add(s, st.light);
    }
    key = "renumber lights";
    json s = s0;
    int target = st.light;
    for (size_t i = 0; i < s["lights"].size(); ++i) {
      if (s["lights"][i].value("index", -1) == st.light) target = int(i);
      s["lights"][i]["index"] = int(i);
    }
    add(s, target);
  }
  // Enables back to GL's defaults.
  auto setField = [&](const char* obj, const char* field, const json& v) {
    key = std::string(obj ? obj : "") + "/" + field + "=" + v.dump();
    json s = s0;
    if (obj) {
      if (!s.contains(obj)) return;
      s[obj][field] = v;
    } else {
      s[field] = v;
    }
    add(s, st.light);
  };
  // Every field of the scene-field table that has simpler values (the switches), in the
  // table's order (core/scene_fields.hpp).
  for (const SceneField& f : sceneFields()) {
    if (f.simplest.is_null()) continue;
    const char* obj = f.group == FieldGroup::LightModel      ? "light_model"
                      : f.group == FieldGroup::ColorMaterial ? "color_material"
                                                             : nullptr;
    if (obj == nullptr && f.group != FieldGroup::TopLevel) continue;  // lights and materials: below
    const std::string key(f.key);
    for (const json& v : f.simplest) setField(obj, key.c_str(), v);
  }
  if (s0.contains("front_material")) setField(nullptr, "back_material", s0["front_material"]);
  // Each light's features.
  if (lightsHave(s0)) {
    for (size_t i = 0; i < s0["lights"].size(); ++i) {
      const json& l = s0["lights"][i];
      auto setLight = [&](const json& patch) {
        key = "light " + l.value("index", json(-1)).dump() + " " + patch.dump();
        json s = s0;
        s["lights"][i].merge_patch(patch);
        add(s, st.light);
      };
      if (l.value("spot_cutoff", 180.0) != 180.0) {
        setLight({{"spot_cutoff", 180.0}, {"spot_exponent", 0.0}, {"spot_direction", {0.0, 0.0, -1.0}}});
        for (const json& e : simpler(l.value("spot_exponent", json(0.0)), {0.0, 1.0})) setLight({{"spot_exponent", e}});
        if (l.contains("spot_direction")) {
          const json& d = l["spot_direction"];
          const double n = std::sqrt(double(d[0]) * double(d[0]) + double(d[1]) * double(d[1]) + double(d[2]) * double(d[2]));
          if (n > 0) setLight({{"spot_direction", {double(d[0]) / n, double(d[1]) / n, double(d[2]) / n}}});
        }
      }
      setLight({{"constant_attenuation", 1.0}, {"linear_attenuation", 0.0}, {"quadratic_attenuation", 0.0}});
      setLight({{"linear_attenuation", 0.0}});
      setLight({{"quadratic_attenuation", 0.0}});
      if (l.contains("position")) {
        const json& p = l["position"];
        const double w = p[3];
        if (w != 0 && w != 1) setLight({{"position", rgba(double(p[0]) / w, double(p[1]) / w, double(p[2]) / w, 1.0)}});
        if (w != 0) setLight({{"position", rgba(p[0], p[1], p[2], 0.0)}});
      }
      for (const char* c : {"ambient", "diffuse", "specular"})
        for (const json& v : simpler(l.value(c, json()), {rgba(0, 0, 0, 1), rgba(1, 1, 1, 1)})) setLight({{c, v}});
    }
  }
  // Materials.
  // The back material matters only with two-sided lighting (else it goes to "= front").
  const bool two_side = s0.contains("light_model") && s0["light_model"].value("two_side", false);
  for (const char* m : {"front_material", "back_material"}) {
    if (!s0.contains(m) || (!two_side && std::string(m) == "back_material")) continue;
    auto setMat = [&](const char* field, const json& v) {
      key = std::string(m) + "/" + field + "=" + v.dump();
      json s = s0;
      s[m][field] = v;
      add(s, st.light);
    };
    for (const char* c : {"emission", "ambient", "diffuse", "specular"})
      for (const json& v : simpler(s0[m].value(c, json()), {rgba(0, 0, 0, 1), rgba(1, 1, 1, 1)})) setMat(c, v);
    const double sh = s0[m].value("shininess", 0.0);
    for (const json& v : simpler(sh, {0.0, 1.0, std::round(sh)})) setMat("shininess", v);
  }
  if (s0.contains("light_model"))
    for (const json& v : simpler(s0["light_model"].value("ambient", json()), {rgba(0, 0, 0, 1)}))
      setField("light_model", "ambient", v);
  setField(nullptr, "light_modelview", json::array({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}));
  // Round the remaining vectors, one at a time.
  auto roundVec = [&](json s, json::json_pointer ptr) {
    if (!s.contains(ptr) || !s[ptr].is_array()) return;
    for (int digits : {1, 2}) {
      key = "round " + ptr.to_string() + " to " + std::to_string(digits);
      json r = s;
      for (auto& v : r[ptr])
        if (v.is_number()) v = roundSig(v.get<double>(), digits);
      add(r, st.light);
    }
  };
  if (lightsHave(s0))
    for (size_t i = 0; i < s0["lights"].size(); ++i)
      for (const char* k : {"ambient", "diffuse", "specular", "position", "spot_direction"})
        roundVec(s0, json::json_pointer("/lights/" + std::to_string(i) + "/" + k));  // keys use the position: fine, rounding is last
  for (const char* m : {"front_material", "back_material"})
    for (const char* k : {"ambient", "diffuse", "specular", "emission"})
      roundVec(s0, json::json_pointer(std::string("/") + m + "/" + k));
  return out;
}

/// Whether `evaluator` still fails the target on `st`; the failure when it does.
std::optional<std::string> stillFails(const State& st, const std::string& path, Backend& evaluator,
                                      const ReductionTarget& t) {
  std::vector<Scene> scenes;
  try {
    scenes = parseScene(st.scene.dump(), path);
  } catch (const InputError&) {
    return std::nullopt;  // a simplification GL would refuse (e.g. all attenuation 0)
  }
  if (scenes.size() != 1) return std::nullopt;
  Backend* one[] = {&evaluator};
  CheckOptions check;
  check.profile = t.profile;
  const CaseResult cr = checkScene(scenes[0], std::vector<Backend*>(one, one + 1), check);
  const std::vector<EvaluatorResult> rs = evaluatorResults(cr);
  if (rs.empty()) return std::nullopt;
  const EvaluatorResult& r = rs[0];
  if (t.outcome == Outcome::Crash) {
    if (r.outcome == Outcome::Crash) return r.reason;
    return std::nullopt;
  }
  for (const TermFailure& f : r.failures)
    if (f.kind == t.kind && f.light == st.light && f.deviation == t.deviation) return failureText(f);
  return std::nullopt;
}

const char* faceText(Face f) { return f == Face::Front ? "front" : f == Face::Back ? "back" : "front_and_back"; }

const char* modeText(ColorMaterialMode m) {
  switch (m) {
    case ColorMaterialMode::Emission: return "emission";
    case ColorMaterialMode::Ambient: return "ambient";
    case ColorMaterialMode::Diffuse: return "diffuse";
    case ColorMaterialMode::Specular: return "specular";
    case ColorMaterialMode::AmbientAndDiffuse: return "ambient_and_diffuse";
  }
  return "?";
}

std::string g3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

ReductionTarget reductionTarget(const EvaluatorResult& r) {
  ReductionTarget t;
  t.outcome = r.outcome;
  if (r.outcome == Outcome::Crash || r.failures.empty()) {
    t.outcome = r.failures.empty() && r.outcome != Outcome::Crash ? r.outcome : Outcome::Crash;
    return t;
  }
  // A real failure is reduced on a term that no deviation explains (headlineFailure);
  // a deviation on its first non-Sum term.
  const TermFailure* pick = headlineFailure(r);
  if (r.outcome != Outcome::Fail)
    for (const TermFailure& f : r.failures)
      if (f.kind != TermKind::Sum) {
        pick = &f;
        break;
      }
  t.kind = pick->kind;
  t.light = pick->light;
  t.deviation = pick->deviation;
  return t;
}

std::string stateSummary(const LightingState& s) {
  std::ostringstream o;
  int n = 0;
  std::string lights;
  for (int i = 0; i < kMaxLights; ++i) {
    const Light& l = s.lights[size_t(i)];
    if (!l.enabled) continue;
    ++n;
    lights += lights.empty() ? "" : "; ";
    lights += "light" + std::to_string(i) + " ";
    if (l.position.w == 0) lights += "directional";
    else lights += "positional" + (l.position.w != 1 ? " w=" + g3(l.position.w) : std::string());
    if (l.spot_cutoff != 180) lights += ", spot cutoff " + g3(l.spot_cutoff) + " exponent " + g3(l.spot_exponent);
    if (l.position.w != 0 && (l.constant_attenuation != 1 || l.linear_attenuation != 0 || l.quadratic_attenuation != 0))
      lights += ", attenuation (" + g3(l.constant_attenuation) + ", " + g3(l.linear_attenuation) + ", " +
                g3(l.quadratic_attenuation) + ")";
  }
  o << n << (n == 1 ? " light" : " lights") << (lights.empty() ? "" : " (" + lights + ")");
  if (s.model.two_side) o << ", two-sided";
  if (s.model.local_viewer) o << ", local viewer";
  if (s.model.separate_specular) o << ", separate specular";
  if (s.color_material.enabled)
    o << ", colour material " << faceText(s.color_material.face) << "/" << modeText(s.color_material.mode);
  if (s.normalize) o << ", GL_NORMALIZE";
  if (s.rescale_normal) o << ", GL_RESCALE_NORMAL";
  if (!s.clamp_color) o << ", vertex colour clamp off";
  o << ", shininess " << g3(s.front.shininess);
  if (s.model.two_side && s.back.shininess != s.front.shininess) o << " (back " << g3(s.back.shininess) << ")";
  return o.str();
}

Reduction reduceFailure(const json& scene_json, const std::string& path, Backend& evaluator,
                        const ReductionTarget& target, size_t max_evaluations) {
  State cur{scene_json, target.light};
  Reduction red;
  std::optional<std::string> now = stillFails(cur, path, evaluator, target);
  ++red.evaluations;
  if (!now) {
    // Not reproducible (e.g. a flaky driver): keep the full state.
    red.scene = scene_json;
    red.failure = "did not fail again on re-running; the full state is kept";
  } else {
    // Passes over every simplification; one rejected in this pass is not tried again
    // until the next pass (after the state changed, it may go through). A state is
    // never visited twice, so no two simplifications can undo each other forever.
    std::set<std::string> visited{cur.scene.dump()};
    bool changed = true;
    while (changed && red.evaluations < max_evaluations) {
      changed = false;
      std::set<std::string> rejected;
      bool progress = true;
      while (progress && red.evaluations < max_evaluations) {
        progress = false;
        for (const Candidate& c : candidates(cur)) {
          if (rejected.count(c.key) || !visited.insert(c.state.scene.dump()).second) continue;
          if (red.evaluations >= max_evaluations) break;
          ++red.evaluations;
          if (auto f = stillFails(c.state, path, evaluator, target)) {
            cur = c.state;
            now = f;
            ++red.steps;
            red.kept.push_back(c.key);
            changed = progress = true;
            break;  // the candidates of the simpler state next
          }
          rejected.insert(c.key);
        }
      }
    }
    red.scene = cur.scene;
    red.failure = *now;
  }
  const std::vector<Scene> final_scene = parseScene(red.scene.dump(), path);
  red.summary = stateSummary(final_scene.at(0).state);
  red.term = target.outcome == Outcome::Crash ? "crash" : TermId{target.kind, cur.light}.label();
  return red;
}

}  // namespace glp::sweep
