// GL error parity: the catalogue, the reference's validation and the judgement.
#include "tools/gl_errors/gl_errors.hpp"

#include <GL/gl.h>
#include <GL/glext.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/errors.hpp"
#include "gl/gl_api.hpp"
#include "core/scene.hpp"
#include "judge/evaluate.hpp"

namespace glp {
namespace {

using nlohmann::json;

constexpr const char* kRangeRule =
    "GL 2.1 §2.14.2, Table 2.10: %s takes values in %s; any other value generates INVALID_VALUE, and "
    "(§2.5) the command is ignored";
constexpr const char* kEnumRule =
    "GL 2.1 §2.5: an enum outside those a command accepts generates INVALID_ENUM and the command is ignored; %s";

std::string fmt(const char* f, const std::string& a, const std::string& b = "") {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a.c_str(), b.c_str());
  return buf;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  std::string s = buf;
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s + "f";
}

const char* lightPname(unsigned p) {
  switch (p) {
    case GL_SPOT_EXPONENT: return "GL_SPOT_EXPONENT";
    case GL_SPOT_CUTOFF: return "GL_SPOT_CUTOFF";
    case GL_CONSTANT_ATTENUATION: return "GL_CONSTANT_ATTENUATION";
    case GL_LINEAR_ATTENUATION: return "GL_LINEAR_ATTENUATION";
    case GL_QUADRATIC_ATTENUATION: return "GL_QUADRATIC_ATTENUATION";
  }
  return "?";
}

const char* sceneLightField(unsigned p) {
  switch (p) {
    case GL_SPOT_EXPONENT: return "spot_exponent";
    case GL_SPOT_CUTOFF: return "spot_cutoff";
    case GL_CONSTANT_ATTENUATION: return "constant_attenuation";
    case GL_LINEAR_ATTENUATION: return "linear_attenuation";
    case GL_QUADRATIC_ATTENUATION: return "quadratic_attenuation";
  }
  return "?";
}

/// glLightf(GL_LIGHT0, pname, value), after a valid `initial`, read back with glGetLightfv.
GlErrorCase lightCase(const std::string& name, unsigned pname, double value, double initial, unsigned expected,
                      const std::string& range) {
  GlErrorCase c;
  c.name = "light." + std::string(sceneLightField(pname)) + "." + name;
  c.call = "glLightf(GL_LIGHT0, " + std::string(lightPname(pname)) + ", " + num(value) + ")";
  c.rule = fmt(kRangeRule, lightPname(pname), range);
  c.expected = expected;
  c.probe.setup = GlCall::scalar(GlCall::Fn::Lightf, GL_LIGHT0, pname, initial);
  c.probe.call = GlCall::scalar(GlCall::Fn::Lightf, GL_LIGHT0, pname, value);
  c.probe.query = {GlQuery::Fn::GetLightfv, GL_LIGHT0, pname};
  c.scene_pointer = "/lights/0/" + std::string(sceneLightField(pname));
  c.scene_value = value;
  return c;
}

GlErrorCase shininessCase(const std::string& name, unsigned face, double value, unsigned expected) {
  GlErrorCase c;
  const bool back = face == GL_BACK;
  c.name = std::string(back ? "back_material" : "material") + ".shininess." + name;
  c.call = std::string("glMaterialf(") + (back ? "GL_BACK" : "GL_FRONT") + ", GL_SHININESS, " + num(value) + ")";
  c.rule = fmt(kRangeRule, "GL_SHININESS", "[0,128]");
  c.expected = expected;
  c.probe.setup = GlCall::scalar(GlCall::Fn::Materialf, face, GL_SHININESS, 10);
  c.probe.call = GlCall::scalar(GlCall::Fn::Materialf, face, GL_SHININESS, value);
  c.probe.query = {GlQuery::Fn::GetMaterialfv, face, GL_SHININESS};
  c.scene_pointer = back ? "/back_material/shininess" : "/material/shininess";
  c.scene_value = value;
  return c;
}

/// A call with an enum the command does not take (GL_INVALID_ENUM), read back with
/// glGetIntegerv(`query`). `scene_pointer` empty: the scene format cannot express it.
GlErrorCase enumCase(const std::string& name, const std::string& call, const std::string& rule, GlCall setup,
                     GlCall bad, unsigned query, const std::string& scene_pointer, json scene_value) {
  GlErrorCase c;
  c.name = name;
  c.call = call;
  c.rule = fmt(kEnumRule, rule);
  c.expected = GL_INVALID_ENUM;
  c.probe.setup = setup;
  c.probe.call = bad;
  c.probe.query = {GlQuery::Fn::GetIntegerv, query, 0};
  c.scene_pointer = scene_pointer;
  c.scene_value = std::move(scene_value);
  return c;
}

std::vector<GlErrorCase> buildCatalogue() {
  std::vector<GlErrorCase> v;
  const unsigned IV = GL_INVALID_VALUE, OK = GL_NO_ERROR;
  // Exponents: [0,128].
  for (unsigned face : {unsigned(GL_FRONT), unsigned(GL_BACK)}) {
    v.push_back(shininessCase("negative", face, -1, IV));
    v.push_back(shininessCase("below_0", face, -1e-6, IV));
    v.push_back(shininessCase("above_128", face, 128.5, IV));
    v.push_back(shininessCase("huge", face, 1e30, IV));
  }
  v.push_back(shininessCase("0", GL_FRONT, 0, OK));
  v.push_back(shininessCase("128", GL_FRONT, 128, OK));
  // glMaterialf and glLightf take a GLfloat: a value just past a bound that rounds onto
  // it in float is the bound, and GL accepts it.
  v.push_back(shininessCase("128_plus_1e-6_rounds_to_128", GL_FRONT, 128.000001, OK));
  const std::string exp_range = "[0,128]";
  v.push_back(lightCase("negative", GL_SPOT_EXPONENT, -1, 2, IV, exp_range));
  v.push_back(lightCase("above_128", GL_SPOT_EXPONENT, 128.5, 2, IV, exp_range));
  v.push_back(lightCase("huge", GL_SPOT_EXPONENT, 1e30, 2, IV, exp_range));
  v.push_back(lightCase("0", GL_SPOT_EXPONENT, 0, 2, OK, exp_range));
  v.push_back(lightCase("128", GL_SPOT_EXPONENT, 128, 2, OK, exp_range));
  // The cutoff: [0,90] and 180.
  const std::string cut_range = "[0,90] and the special value 180";
  v.push_back(lightCase("negative", GL_SPOT_CUTOFF, -1, 45, IV, cut_range));
  v.push_back(lightCase("above_90", GL_SPOT_CUTOFF, 90.5, 45, IV, cut_range));
  v.push_back(lightCase("between_90_and_180", GL_SPOT_CUTOFF, 135, 45, IV, cut_range));
  v.push_back(lightCase("just_below_180", GL_SPOT_CUTOFF, 179.99, 45, IV, cut_range));
  v.push_back(lightCase("above_180", GL_SPOT_CUTOFF, 180.5, 45, IV, cut_range));
  v.push_back(lightCase("0", GL_SPOT_CUTOFF, 0, 45, OK, cut_range));
  v.push_back(lightCase("90", GL_SPOT_CUTOFF, 90, 45, OK, cut_range));
  v.push_back(lightCase("180", GL_SPOT_CUTOFF, 180, 45, OK, cut_range));
  v.push_back(lightCase("90_plus_1e-6_rounds_to_90", GL_SPOT_CUTOFF, 90.000001, 45, OK, cut_range));
  // Attenuation: non-negative.
  for (unsigned p : {unsigned(GL_CONSTANT_ATTENUATION), unsigned(GL_LINEAR_ATTENUATION),
                     unsigned(GL_QUADRATIC_ATTENUATION)}) {
    v.push_back(lightCase("negative", p, -1, 0.5, IV, "[0,+inf)"));
    v.push_back(lightCase("tiny_negative", p, -1e-30, 0.5, IV, "[0,+inf)"));
    v.push_back(lightCase("0", p, 0, 0.5, OK, "[0,+inf)"));
    v.push_back(lightCase("minus_1e-46_rounds_to_minus_0", p, -1e-46, 0.5, OK, "[0,+inf)"));
    v.push_back(lightCase("huge", p, 1e30, 0.5, OK, "[0,+inf)"));
  }
  // A light beyond GL_MAX_LIGHTS (8 in every implementation glparity targets): the
  // light enum is refused; GL_LIGHT7, the last one, must keep its value.
  {
    GlErrorCase c;
    c.name = "light.index.beyond_max_lights";
    c.call = "glLightf(GL_LIGHT0 + 8, GL_SPOT_EXPONENT, 5.0f)";
    c.rule = fmt(kEnumRule, "glLight takes GL_LIGHTi for 0 <= i < GL_MAX_LIGHTS (8 here)");
    c.expected = GL_INVALID_ENUM;
    c.probe.setup = GlCall::scalar(GlCall::Fn::Lightf, GL_LIGHT7, GL_SPOT_EXPONENT, 2);
    c.probe.call = GlCall::scalar(GlCall::Fn::Lightf, GL_LIGHT0 + 8, GL_SPOT_EXPONENT, 5);
    c.probe.query = {GlQuery::Fn::GetLightfv, GL_LIGHT7, GL_SPOT_EXPONENT};
    json lights = json::array();
    for (int i = 0; i < 9; ++i) lights.push_back({{"position", {0, 0, 1, 0}}, {"spot_exponent", 5}});
    c.scene_pointer = "/lights";
    c.scene_value = lights;
    v.push_back(c);
  }
  // Enums the scene format never writes (the light model's colour control): only GL's
  // side is checked; the colour-material enums have a scene form.
  v.push_back(enumCase("light_model.color_control.bad_enum", "glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_FRONT)",
                       "GL_LIGHT_MODEL_COLOR_CONTROL takes SINGLE_COLOR or SEPARATE_SPECULAR_COLOR",
                       GlCall::scalar(GlCall::Fn::LightModeli, GL_LIGHT_MODEL_COLOR_CONTROL, 0, double(GL_SEPARATE_SPECULAR_COLOR)),
                       GlCall::scalar(GlCall::Fn::LightModeli, GL_LIGHT_MODEL_COLOR_CONTROL, 0, double(GL_FRONT)),
                       GL_LIGHT_MODEL_COLOR_CONTROL, "", nullptr));
  v.push_back(enumCase("color_material.mode.shininess", "glColorMaterial(GL_FRONT, GL_SHININESS)",
                       "glColorMaterial's mode is EMISSION, AMBIENT, DIFFUSE, SPECULAR or AMBIENT_AND_DIFFUSE",
                       GlCall::scalar(GlCall::Fn::ColorMaterial, GL_FRONT, GL_DIFFUSE, 0),
                       GlCall::scalar(GlCall::Fn::ColorMaterial, GL_FRONT, GL_SHININESS, 0), GL_COLOR_MATERIAL_PARAMETER,
                       "/color_material/mode", "shininess"));
  v.push_back(enumCase("color_material.face.bad_enum", "glColorMaterial(GL_LEFT, GL_DIFFUSE)",
                       "glColorMaterial's face is FRONT, BACK or FRONT_AND_BACK",
                       GlCall::scalar(GlCall::Fn::ColorMaterial, GL_BACK, GL_DIFFUSE, 0),
                       GlCall::scalar(GlCall::Fn::ColorMaterial, GL_LEFT, GL_DIFFUSE, 0), GL_COLOR_MATERIAL_FACE,
                       "/color_material/face", "left"));
  return v;
}

/// The scene the reference's validation is given, with one field replaced: one
/// directional light (so that zero attenuation factors are not a division by zero).
const char* kBaseScene = R"({
  "mesh": {"type": "sphere", "level": 1},
  "image": {"width": 8, "height": 8},
  "lights": [{"position": [0, 0, 1, 0], "spot_direction": [0, 0, -1]}],
  "material": {"shininess": 10},
  "color_material": {"enabled": false}
})";

bool sameFloat(double a, double b) { return float(a) == float(b) || (std::isnan(a) && std::isnan(b)); }

}  // namespace

std::string glErrorName(unsigned e) { return gl::errorName(GLenum(e)); }

const std::vector<GlErrorCase>& glErrorCatalogue() {
  static const std::vector<GlErrorCase> cases = buildCatalogue();
  return cases;
}

GlErrorReference referenceValidation(const GlErrorCase& c) {
  GlErrorReference r;
  if (c.scene_pointer.empty()) {
    r.agrees = true;
    return r;
  }
  r.applicable = true;
  json scene = json::parse(kBaseScene);
  scene[json::json_pointer(c.scene_pointer)] = c.scene_value;
  try {
    (void)parseScene(scene.dump(), "gl-errors:" + c.name);
  } catch (const InputError& e) {
    r.refused = true;
    r.message = e.what();
  }
  r.agrees = r.refused == (c.expected != GL_NO_ERROR);
  return r;
}

bool GlErrorReport::pass() const {
  for (const GlErrorReference& ref : reference)
    if (!ref.agrees) return false;
  for (const GlErrorResult& res : results)
    if (res.status == Outcome::Fail || res.status == Outcome::Crash || res.status == Outcome::Timeout) return false;
  return true;
}

GlErrorReport checkGlErrors(const std::vector<Backend*>& backends, const std::vector<GlErrorCase>& cases) {
  GlErrorReport rep;
  rep.cases = cases;
  for (const GlErrorCase& c : rep.cases) rep.reference.push_back(referenceValidation(c));
  std::vector<GlCallProbe> probes;
  for (const GlErrorCase& c : rep.cases) probes.push_back(c.probe);

  for (Backend* b : backends) {
    auto* ff = gl::legacyStateProbe(b);
    if (ff == nullptr) {
      if (b->kind() != EvaluatorKind::Reference)
        rep.not_probed.push_back(b->id() + ": no legacy lighting state (its lighting is a shader's)");
      continue;
    }
    rep.backends.push_back(b->id());
    std::string renderer;
    const Attempt<std::vector<GlCallObservation>> sent =
        attempt<std::vector<GlCallObservation>>(*b, [&] { return ff->probeCalls(probes, &renderer); });
    rep.renderers.push_back(renderer);
    for (size_t k = 0; k < rep.cases.size(); ++k) {
      const GlErrorCase& c = rep.cases[k];
      GlErrorResult res;
      res.case_name = c.name;
      res.backend = b->id();
      if (!sent.rendered()) {
        res.status = sent.outcome;
        res.reason = sent.reason;
      } else {
        const GlCallObservation& o = (*sent.output)[k];
        res.observed = true;
        res.setup_error = o.setup_error;
        res.error = o.error;
        res.further_errors = o.further_errors;
        res.before = o.before;
        res.after = o.after;
        const bool must_fail = c.expected != GL_NO_ERROR;
        res.state_ok = must_fail ? sameFloat(o.after, o.before) : sameFloat(o.after, c.probe.call.value);
        std::vector<std::string> why;
        if (o.setup_error != GL_NO_ERROR)
          why.push_back("the valid setup call raised " + glErrorName(o.setup_error));
        if (o.error != c.expected) why.push_back("raised " + glErrorName(o.error) + ", expected " + glErrorName(c.expected));
        if (o.further_errors != 0) why.push_back(std::to_string(o.further_errors) + " more errors queued");
        if (!res.state_ok) {
          std::ostringstream s;
          s.precision(9);
          if (must_fail) s << "the state changed from " << o.before << " to " << o.after << " (the call must be ignored)";
          else s << "the state is " << o.after << ", not the value set";
          why.push_back(s.str());
        }
        res.status = why.empty() ? Outcome::Pass : Outcome::Fail;
        for (size_t i = 0; i < why.size(); ++i) res.reason += (i ? "; " : "") + why[i];
      }
      rep.results.push_back(res);
    }
  }
  return rep;
}

json toJson(const GlErrorReport& r) {
  json j;
  j["kind"] = "gl-errors";
  j["status"] = r.pass() ? "pass" : "fail";
  j["cases"] = json::array();
  for (size_t k = 0; k < r.cases.size(); ++k) {
    const GlErrorCase& c = r.cases[k];
    const GlErrorReference& ref = r.reference[k];
    json e = {{"name", c.name}, {"call", c.call}, {"rule", c.rule}, {"expected_error", glErrorName(c.expected)}};
    if (ref.applicable) {
      e["reference"] = {{"scene_pointer", c.scene_pointer}, {"scene_value", c.scene_value},
                        {"refused", ref.refused}, {"message", ref.message}, {"agrees", ref.agrees}};
    } else {
      e["reference"] = nullptr;
    }
    j["cases"].push_back(e);
  }
  j["backends"] = json::array();
  for (size_t i = 0; i < r.backends.size(); ++i)
    j["backends"].push_back({{"id", r.backends[i]}, {"renderer", r.renderers[i]}});
  j["not_probed"] = r.not_probed;
  j["results"] = json::array();
  for (const GlErrorResult& res : r.results) {
    json e = {{"case", res.case_name}, {"backend", res.backend}, {"status", outcomeName(res.status)}, {"reason", res.reason}};
    if (res.observed) {
      e["error"] = glErrorName(res.error);
      e["setup_error"] = glErrorName(res.setup_error);
      e["further_errors"] = res.further_errors;
      e["state_before"] = res.before;
      e["state_after"] = res.after;
      e["state_ok"] = res.state_ok;
    }
    j["results"].push_back(e);
  }
  return j;
}

std::string formatText(const GlErrorReport& r) {
  std::ostringstream o;
  o << "GL error parity: " << r.cases.size() << " calls (GL 2.1 §2.14.2 ranges, §2.5 errors), "
    << r.backends.size() << " fixed-function evaluators\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-56s %-17s %-10s", "case", "expected", "reference");
  o << line;
  for (const std::string& b : r.backends) {
    std::snprintf(line, sizeof line, " %-20s", b.c_str());
    o << line;
  }
  o << "\n";
  for (size_t k = 0; k < r.cases.size(); ++k) {
    const GlErrorCase& c = r.cases[k];
    const GlErrorReference& ref = r.reference[k];
    const std::string refs = !ref.applicable ? "n/a" : (ref.refused ? "refuses" : "accepts") + std::string(ref.agrees ? "" : "!");
    std::snprintf(line, sizeof line, "%-56s %-17s %-10s", c.name.c_str(), glErrorName(c.expected).c_str(), refs.c_str());
    o << line;
    for (size_t i = 0; i < r.backends.size(); ++i) {
      const GlErrorResult& res = r.results[i * r.cases.size() + k];
      std::string cell = res.status == Outcome::Pass ? "ok" : res.status == Outcome::Skip ? "skip" : !res.observed ? "FAIL " + outcomeName(res.status) : "FAIL " + glErrorName(res.error);
      std::snprintf(line, sizeof line, " %-20s", cell.c_str());
      o << line;
    }
    o << "\n";
  }
  for (const GlErrorResult& res : r.results)
    if (res.status != Outcome::Pass && res.status != Outcome::Skip) o << "FAIL " << res.backend << " " << res.case_name << ": " << res.reason << "\n";
  for (size_t k = 0; k < r.cases.size(); ++k)
    if (!r.reference[k].agrees)
      o << "REFERENCE " << r.cases[k].name << ": the scene reader "
        << (r.reference[k].refused ? "refuses " : "accepts ") << r.cases[k].scene_value.dump() << " at "
        << r.cases[k].scene_pointer << (r.reference[k].refused ? ": " + r.reference[k].message : std::string()) << "\n";
  std::vector<std::string> skipped;
  for (size_t i = 0; i < r.backends.size(); ++i)
    if (!r.results.empty() && r.results[i * r.cases.size()].status == Outcome::Skip)
      o << "skip " << r.backends[i] << ": " << r.results[i * r.cases.size()].reason << "\n";
  for (const std::string& n : r.not_probed) o << "not probed: " << n << "\n";
  o << "status: " << (r.pass() ? "pass" : "fail") << "\n";
  return o.str();
}

}  // namespace glp
