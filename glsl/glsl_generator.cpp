// Generates the GLSL lighting program from a lighting state (see glsl_generator.hpp).
#include "glsl/glsl_generator.hpp"

#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

#include "glsl_sources.hpp"
#include "reference/lighting.hpp"

namespace glp {

namespace {

using Type = GlslUniform::Type;

const char* typeName(Type t) {
  switch (t) {
    case Type::Bool: return "bool";
    case Type::Int: return "int";
    case Type::Float: return "float";
    case Type::Vec3: return "vec3";
    case Type::Vec4: return "vec4";
    case Type::Mat3: return "mat3";
    case Type::Mat4: return "mat4";
  }
  return "float";
}

const char* boolText(bool b) { return b ? "true" : "false"; }

/// The "//@ name" blocks of one .glsl source, in file order.
std::vector<std::pair<std::string, std::string>> splitBlocks(std::string_view src) {
  std::vector<std::pair<std::string, std::string>> blocks;
  size_t pos = src.find("//@ ");
  while (pos != std::string_view::npos) {
    const size_t name_end = src.find('\n', pos);
    const size_t next = src.find("\n//@ ", name_end);
    const std::string name(src.substr(pos + 4, name_end - pos - 4));
    const size_t end = next == std::string_view::npos ? src.size() : next + 1;
    blocks.emplace_back(name, std::string(src.substr(name_end + 1, end - name_end - 1)));
    pos = next == std::string_view::npos ? next : next + 1;
  }
  return blocks;
}

/// The twin functions of lighting.glsl, split at their "//@ name" lines, in file order.
/// The robust variant replaces the blocks lighting_robust.glsl redefines (same name)
/// in place, and puts its own helpers (names lighting.glsl lacks) first.
std::vector<std::pair<std::string, std::string>> twinBlocks(bool robust) {
  std::vector<std::pair<std::string, std::string>> blocks = splitBlocks(glsl_files::lighting);
  for (auto& b : splitBlocks(glsl_files::lighting_bugs)) blocks.push_back(std::move(b));  // planted bugs
  if (!robust) return blocks;
  std::vector<std::pair<std::string, std::string>> helpers;
  for (auto& [name, text] : splitBlocks(glsl_files::lighting_robust)) {
    bool replaced = false;
    for (auto& b : blocks)
      if (b.first == name) {
        b.second = text;
        replaced = true;
      }
    if (!replaced) helpers.emplace_back(name, text);
  }
  helpers.insert(helpers.end(), blocks.begin(), blocks.end());
  return helpers;
}

/// The twin functions `code` calls, with the ones they call, in lighting.glsl's order
/// (which defines callees before callers).
std::string twinsUsedBy(const std::string& code, bool robust) {
  const auto blocks = twinBlocks(robust);
  std::set<std::string> used;
  std::string scanned = code;
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& [name, text] : blocks) {
      if (used.count(name) || scanned.find(name + "(") == std::string::npos) continue;
      used.insert(name);
      scanned += text;
      grew = true;
    }
  }
  std::string out;
  for (const auto& [name, text] : blocks)
    if (used.count(name)) out += text.substr(0, text.find_last_not_of('\n') + 1) + "\n\n";
  return out;
}

/// Writes the program of one key; it reads nothing else (GlslStateKey).
class Generator {
 public:
  explicit Generator(const GlslStateKey& k) : k_(k) {}

  GlslProgramSource run();

 private:
  bool bug(GlslBug b) const { return k_.bug == b; }
  /// Declares `name` in the lighting stage (once) and returns it.
  std::string uni(const std::string& name, Type t) {
    if (declared_.insert(name).second) lighting_uniforms_.push_back({name, t});
    return name;
  }
  std::string shadeFunction(bool back);
  void emitLight(std::string& f, const GlslStateKey::Light& L, const std::string& face);
  std::string finishFunction(bool split_secondary) const;

  const GlslStateKey& k_;
  std::set<std::string> declared_;
  std::vector<GlslUniform> lighting_uniforms_;
  bool uses_color_ = false;
};

// Emits the three terms of one light (§2.14.1), only those the plan keeps.
void Generator::emitLight(std::string& f, const GlslStateKey::Light& L, const std::string& face) {
  const std::string p = "light" + std::to_string(L.index) + "_";
  const std::string u = "u_" + p;
  const bool attenuated = L.attenuated;
  const bool spot = L.spot;

  f += "  {  // light " + std::to_string(L.index) + "\n";
  f += "    float " + p + "d;\n";
  f += "    vec3 " + p + "vp = lightVector(" + uni(u + "position", Type::Vec4) + ", V, " + p + "d);\n";
  if (attenuated) {
    const std::string k = uni(u + "k", Type::Vec3);
    f += "    float " + p + "att = attenuationFactor(true, " + k + ".x, " + k + ".y, " + k + ".z, " + p + "d);\n";
  }
  if (spot) {
    f += "    float " + p + "spot = " + (bug(GlslBug::UnguardedPow) ? "spotFactorUnguarded" : "spotFactor") + "(dot(-" + p + "vp, " + uni(u + "spot_direction", Type::Vec3) +
         "), " + uni(u + "cos_cutoff", Type::Float) + ", " + uni(u + "spot_exponent", Type::Float) +
         ", false);\n";
  }
  // att_i * spot_i, or nothing when both are 1 by construction.
  std::string factor;
  if (attenuated && spot) {
    f += "    float " + p + "att_spot = " + p + "att * " + p + "spot;\n";
    factor = p + "att_spot * ";
  } else if (attenuated) {
    factor = p + "att * ";
  } else if (spot) {
    factor = p + "spot * ";
  }
  std::string sum;
  if (L.ambient) {
    // The planted bug leaves attenuation off the ambient term (spot still applies).
    const std::string amb_factor =
        bug(GlslBug::AttenuationOffAmbient) && attenuated ? (spot ? p + "spot * " : "") : factor;
    f += "    vec3 " + p + "ambient = " + amb_factor + "(a_cm * " + uni(u + "ambient", Type::Vec3) + ");\n";
    sum = p + "ambient";
  }
  if (L.diffuse || L.specular) f += "    float " + p + "n_dot_vp = dot(n, " + p + "vp);\n";
  if (L.diffuse) {
    // The planted bug scales the term by 1.005.
    const std::string scale = bug(GlslBug::DiffuseHalfPercentHigh) ? "1.005 * " : "";
    f += "    vec3 " + p + "diffuse = " + scale + factor + "max(" + p + "n_dot_vp, 0.0) * (d_cm * " +
         uni(u + "diffuse", Type::Vec3) + ");\n";
    sum += (sum.empty() ? "" : " + ") + p + "diffuse";
  }
  if (!sum.empty()) f += "    pri += " + sum + ";\n";
  if (L.specular) {
    if (k_.phong) {
      f += "    vec3 " + p + "r = reflectVector(n, " + p + "vp);\n";
      f += "    float " + p + "n_dot_h = dot(" + p + "r, to_eye);\n";
    } else {
      const bool local = k_.local_viewer != bug(GlslBug::HalfVectorWrongViewer);
      f += "    vec3 " + p + "h = halfVector(" + p + "vp, V, " + boolText(local) + ");\n";
      f += "    float " + p + "n_dot_h = dot(n, " + p + "h);\n";
    }
    // The planted bug drops f_i: the facing argument is forced positive.
    const std::string facing = bug(GlslBug::SpecularWithoutFacingTest) ? "1.0" : p + "n_dot_vp";
    f += "    vec3 " + p + "specular = " + factor + (bug(GlslBug::UnguardedPow) ? "specularFactorUnguarded(" : "specularFactor(") + facing + ", max(" + p +
         "n_dot_h, 0.0), " + uni("u_" + face + "_shininess", Type::Float) + ") * (s_cm * " +
         uni(u + "specular", Type::Vec3) + ");\n";
    f += std::string("    ") + (k_.separate_specular ? "sec" : "pri") + " += " + p + "specular;\n";
  }
  f += "  }\n";
}

// One face's lighting: returns the colour that leaves the vertex (or fragment) stage.
std::string Generator::shadeFunction(bool back) {
  const GlslStateKey::Face& m = back ? k_.back : k_.front;
  const std::string face = back ? "back" : "front";
  const std::string mat = "u_" + face + "_";
  bool need_ambient = k_.scene_ambient, need_diffuse = false, need_specular = false;
  for (const auto& L : k_.lights) {
    need_ambient = need_ambient || L.ambient;
    need_diffuse = need_diffuse || L.diffuse;
    need_specular = need_specular || L.specular;
  }
  auto pick = [&](bool tracked, const std::string& name, Type t, const char* swizzle) {
    if (tracked) {
      uses_color_ = true;
      return std::string("color") + swizzle;
    }
    return uni(mat + name, t) + (t == Type::Vec4 ? swizzle : "");
  };

  std::string f = "vec4 shade_" + face + "(vec3 V, vec3 n" + (k_.color_material ? ", vec4 color" : "") + ") {\n";
  std::string body;
  // Lit alpha is d_cm's alpha (§2.14.1).
  body += "  float alpha = " + pick(m.diffuse, "diffuse", Type::Vec4, ".a") + ";\n";
  body += "  vec3 pri = vec3(0.0);\n";
  if (k_.separate_specular) body += "  vec3 sec = vec3(0.0);\n";
  if (need_ambient) body += "  vec3 a_cm = " + pick(m.ambient, "ambient", Type::Vec3, ".rgb") + ";\n";
  if (need_diffuse) body += "  vec3 d_cm = " + pick(m.diffuse, "diffuse", Type::Vec4, ".rgb") + ";\n";
  if (need_specular) body += "  vec3 s_cm = " + pick(m.specular, "specular", Type::Vec3, ".rgb") + ";\n";
  if (k_.emission)
    body += "  pri += " + pick(m.emission, "emission", Type::Vec3, ".rgb") + ";  // e_cm\n";
  if (k_.scene_ambient) body += "  pri += a_cm * " + uni("u_scene_ambient", Type::Vec3) + ";  // a_cm a_cs\n";
  if (need_specular && k_.phong) {
    const bool local = k_.local_viewer != bug(GlslBug::HalfVectorWrongViewer);
    body += std::string("  vec3 to_eye = ") + (local ? "normalizeVec(-V)" : "vec3(0.0, 0.0, 1.0)") + ";\n";
  }
  for (const auto& L : k_.lights) emitLight(body, L, face);
  body += std::string("  return finishColor(pri, ") + (k_.separate_specular ? "sec, " : "") + "alpha);\n";
  return f + body + "}\n\n";
}

// Per-term passes are unclamped; the Sum pass clamps as GL does: clamp(clamp(pri) +
// clamp(sec)) with the clamped lit alpha (reference/lighting_impl.hpp).
std::string Generator::finishFunction(bool split_secondary) const {
  if (split_secondary) {
    // Smooth per-vertex with separate specular: the vertex stage clamps primary and
    // secondary apart (GL_CLAMP_VERTEX_COLOR) and hands the secondary over in
    // g_secondary; the fragment stage adds them after interpolation and clamps.
    return "vec3 g_secondary;\n"
           "vec4 finishColor(vec3 pri, vec3 sec, float alpha) {\n"
           "  if (u_clamp) {\n"
           "    g_secondary = clamp(sec, 0.0, 1.0);\n"
           "    return vec4(clamp(pri, 0.0, 1.0), clamp(alpha, 0.0, 1.0));\n"
           "  }\n"
           "  g_secondary = sec;\n"
           "  return vec4(pri, alpha);\n"
           "}\n\n";
  }
  if (k_.separate_specular) {
    return "vec4 finishColor(vec3 pri, vec3 sec, float alpha) {\n"
           "  if (u_clamp) return vec4(clamp(clamp(pri, 0.0, 1.0) + clamp(sec, 0.0, 1.0), 0.0, 1.0),\n"
           "                           clamp(alpha, 0.0, 1.0));\n"
           "  return vec4(pri + sec, alpha);\n"
           "}\n\n";
  }
  return "vec4 finishColor(vec3 pri, float alpha) {\n"
         "  if (u_clamp) return clamp(vec4(pri, alpha), 0.0, 1.0);\n"
         "  return vec4(pri, alpha);\n"
         "}\n\n";
}

std::string declare(const std::vector<GlslUniform>& us) {
  std::string out;
  for (const auto& u : us) out += std::string("uniform ") + typeName(u.type) + " " + u.name + ";\n";
  return out;
}

GlslProgramSource Generator::run() {
  const bool per_vertex = k_.stage == GlslOptions::Stage::PerVertex;
  const bool two = k_.two_side;
  const bool smooth = k_.interpolation == GlslOptions::Interpolation::Smooth;
  const bool split = smooth && per_vertex && k_.separate_specular;
  const std::string q = smooth ? "smooth " : "flat ";  // interpolation qualifier
  uni("u_clamp", Type::Bool);
  std::string shade = finishFunction(split) + shadeFunction(false);
  if (two) shade += shadeFunction(true);
  const std::string color_arg = k_.color_material ? ", color" : "";
  // Back faces use the back material and -n (§2.14.1); the planted bug keeps +n.
  const std::string back_n = bug(GlslBug::BackFaceFrontNormal) ? "n" : "-n";

  const std::vector<GlslUniform> vertex_uniforms = {{"u_clipFromObject", Type::Mat4},
                                                    {"u_eyeFromObject", Type::Mat4},
                                                    {"u_eyeFromObjectInv", Type::Mat3}};
  const bool rescale = k_.rescale && !k_.normalize;
  const bool normalize = k_.normalize || (rescale && bug(GlslBug::RescaleAsNormalize));
  std::string vs_main =
      "void main() {\n"
      "  vec4 V4 = u_eyeFromObject * vec4(in_position_obj, 1.0);\n"
      "  vec3 V = V4.xyz / V4.w;\n"
      "  vec3 n = eyeNormal(u_eyeFromObjectInv, in_normal_obj, " +
      std::string(boolText(rescale && !normalize)) + ", " + boolText(normalize) + ");\n";
  std::string vs_io =
      "layout(location = 0) in vec3 in_position_obj;\n"
      "layout(location = 1) in vec3 in_normal_obj;\n";
  if (uses_color_) vs_io += "layout(location = 2) in vec4 in_color;\n";
  const std::string vcolor = uses_color_ ? "in_color" : "vec4(0.0)";
  std::string fs_io, fs_main = "void main() {\n";
  std::string vs_body, fs_body;
  std::string fs_uniforms;  // vertex-stage uniforms the fragment stage also reads
  if (per_vertex) {
    vs_io += q + "out vec4 v_front;\n";
    fs_io += q + "in vec4 v_front;\n";
    vs_main += "  v_front = shade_front(V, n" + (color_arg.empty() ? "" : ", " + vcolor) + ");\n";
    if (split) {
      vs_io += q + "out vec3 v_front_sec;\n";
      fs_io += q + "in vec3 v_front_sec;\n";
      vs_main += "  v_front_sec = g_secondary;\n";
    }
    if (two) {
      vs_io += q + "out vec4 v_back;\n";
      fs_io += q + "in vec4 v_back;\n";
      vs_main += "  v_back = shade_back(V, " + back_n + (color_arg.empty() ? "" : ", " + vcolor) + ");\n";
      if (split) {
        vs_io += q + "out vec3 v_back_sec;\n";
        fs_io += q + "in vec3 v_back_sec;\n";
        vs_main += "  v_back_sec = g_secondary;\n";
      }
    }
    if (split) {
      // GL's colour sum after interpolation, clamped by the fragment clamp.
      fs_uniforms = "uniform bool u_clamp;\n";
      fs_main += std::string("  vec4 pri = ") + (two ? "gl_FrontFacing ? v_front : v_back" : "v_front") + ";\n";
      fs_main += std::string("  vec3 sec = ") + (two ? "gl_FrontFacing ? v_front_sec : v_back_sec" : "v_front_sec") + ";\n";
      fs_main += "  out_color = u_clamp ? vec4(clamp(pri.rgb + sec, 0.0, 1.0), pri.a) : vec4(pri.rgb + sec, pri.a);\n";
    } else if (two) {
      fs_main += "  out_color = gl_FrontFacing ? v_front : v_back;\n";
    } else {
      fs_main += "  out_color = v_front;\n";
    }
    vs_body = shade;
  } else if (smooth) {
    // Mesh mode per fragment: interpolate object-space inputs, transform per fragment.
    vs_io += "smooth out vec3 v_position_obj;\nsmooth out vec3 v_normal_obj;\nsmooth out float v_normal_len;\n";
    fs_io += "smooth in vec3 v_position_obj;\nsmooth in vec3 v_normal_obj;\nsmooth in float v_normal_len;\n";
    vs_main += "  v_position_obj = in_position_obj;\n  v_normal_obj = in_normal_obj;\n"
               "  v_normal_len = length(in_normal_obj);\n";
    if (!color_arg.empty()) {
      vs_io += "smooth out vec4 v_color;\n";
      fs_io += "smooth in vec4 v_color;\n";
      vs_main += "  v_color = " + vcolor + ";\n";
    }
    fs_uniforms = "uniform mat4 u_eyeFromObject;\nuniform mat3 u_eyeFromObjectInv;\n";
    const std::string c = color_arg.empty() ? "" : ", v_color";
    fs_main += "  vec4 V4 = u_eyeFromObject * vec4(v_position_obj, 1.0);\n"
               "  vec3 V = V4.xyz / V4.w;\n"
               "  float n_len = length(v_normal_obj);\n"
               "  vec3 n_obj = n_len > 0.0 ? v_normal_obj * (v_normal_len / n_len) : v_normal_obj;\n"
               "  vec3 n = eyeNormal(u_eyeFromObjectInv, n_obj, " +
               std::string(boolText(rescale && !normalize)) + ", " + boolText(normalize) + ");\n";
    if (two) {
      fs_main += "  out_color = gl_FrontFacing ? shade_front(V, n" + c + ") : shade_back(V, " + back_n + c + ");\n";
    } else {
      fs_main += "  out_color = shade_front(V, n" + c + ");\n";
    }
    fs_body = shade;
  } else {
    vs_io += "flat out vec3 v_position_eye;\nflat out vec3 v_normal_eye;\n";
    fs_io += "flat in vec3 v_position_eye;\nflat in vec3 v_normal_eye;\n";
    vs_main += "  v_position_eye = V;\n  v_normal_eye = n;\n";
    if (!color_arg.empty()) {
      vs_io += "flat out vec4 v_color;\n";
      fs_io += "flat in vec4 v_color;\n";
      vs_main += "  v_color = " + vcolor + ";\n";
    }
    const std::string c = color_arg.empty() ? "" : ", v_color";
    fs_main += "  vec3 V = v_position_eye, n = v_normal_eye;\n";
    if (two) {
      fs_main += "  out_color = gl_FrontFacing ? shade_front(V, n" + c + ") : shade_back(V, " + back_n + c + ");\n";
    } else {
      fs_main += "  out_color = shade_front(V, n" + c + ");\n";
    }
    fs_body = shade;
  }
  vs_main += "  gl_Position = u_clipFromObject * vec4(in_position_obj, 1.0);\n}\n";
  fs_main += "}\n";
  fs_io += "layout(location = 0) out vec4 out_color;\n";

  const std::string header = "#version 330 core\n// Generated by glparity (glsl/glsl_generator.cpp).\n";
  GlslProgramSource out;
  std::vector<GlslUniform> vs_uniforms = vertex_uniforms;
  if (per_vertex) vs_uniforms.insert(vs_uniforms.end(), lighting_uniforms_.begin(), lighting_uniforms_.end());
  const std::string vs_code = vs_body + vs_main;
  out.vertex = header + vs_io + declare(vs_uniforms) + "\n" + twinsUsedBy(vs_code, k_.robust) + vs_code;
  const std::string fs_code = fs_body + fs_main;
  out.fragment = header + fs_io + fs_uniforms + (per_vertex ? "" : declare(lighting_uniforms_)) + "\n" +
                 twinsUsedBy(fs_code, k_.robust) + fs_code;
  out.uniforms = vertex_uniforms;
  out.uniforms.insert(out.uniforms.end(), lighting_uniforms_.begin(), lighting_uniforms_.end());
  out.uses_color = uses_color_;
  out.key = k_.text();
  return out;
}

// ---- the uber-shader variant (GlslOptions::uber) -----------------------------------
//
// The same twins of lighting.glsl; every choice the specialized generator makes from
// the state is a uniform here (the names of glsl_uniforms.cpp). The lights of a pass
// are packed into u_L[0 .. u_nlights-1] and lit in a loop (GlslOptions::uber). The
// state never changes the source, so every scene and pass shares one program.

GlslProgramSource uberProgram(const GlslStateKey& o) {
  if (o.interpolation != GlslOptions::Interpolation::Flat)
    throw std::invalid_argument("the uber-shader variant has no mesh mode (smooth interpolation)");
  const bool per_vertex = o.stage == GlslOptions::Stage::PerVertex;
  std::vector<GlslUniform> lighting = {
      {"u_clamp", Type::Bool}, {"u_rescale", Type::Bool}, {"u_normalize", Type::Bool},
      {"u_two_side", Type::Bool}, {"u_local_viewer", Type::Bool}, {"u_phong", Type::Bool},
      {"u_separate_specular", Type::Bool}, {"u_scene_ambient", Type::Vec3}, {"u_nlights", Type::Int}};
  for (const char* face : {"front", "back"}) {
    const std::string f = std::string("u_") + face + "_";
    for (auto [name, t] : {std::pair{"ambient", Type::Vec3}, {"diffuse", Type::Vec4}, {"specular", Type::Vec3},
                           {"emission", Type::Vec3}, {"shininess", Type::Float}, {"track_ambient", Type::Bool},
                           {"track_diffuse", Type::Bool}, {"track_specular", Type::Bool},
                           {"track_emission", Type::Bool}})
      lighting.push_back({f + name, t});
  }
  // The light slots: declared as one array of structs (light_decl), valued per member.
  const std::vector<std::pair<const char*, Type>> members = {
      {"position", Type::Vec4}, {"spot_direction", Type::Vec3}, {"cutoff180", Type::Bool},
      {"cos_cutoff", Type::Float}, {"spot_exponent", Type::Float}, {"k", Type::Vec3},
      {"ambient", Type::Vec3}, {"diffuse", Type::Vec3}, {"specular", Type::Vec3}};
  std::string light_decl = "struct UberLight {\n";
  for (auto [name, t] : members) light_decl += std::string("  ") + typeName(t) + " " + name + ";\n";
  light_decl += "};\nuniform UberLight u_L[" + std::to_string(kMaxLights) + "];\n";
  std::vector<GlslUniform> slots;
  for (int i = 0; i < kMaxLights; ++i)
    for (auto [name, t] : members) slots.push_back({"u_L[" + std::to_string(i) + "]." + name, t});
  std::string shade =
      "struct Face { vec3 a_cm; vec3 d_cm; vec3 s_cm; float shininess; };\n\n"
      "void uberLight(vec3 V, vec3 n, vec3 to_eye, Face f, UberLight L, inout vec3 pri, inout vec3 sec) {\n"
      "  float d;\n"
      "  vec3 vp = lightVector(L.position, V, d);\n"
      "  float att_spot = attenuationFactor(L.position.w != 0.0, L.k.x, L.k.y, L.k.z, d) *\n"
      "                   spotFactor(dot(-vp, L.spot_direction), L.cos_cutoff, L.spot_exponent, L.cutoff180);\n"
      "  float n_dot_vp = dot(n, vp);\n"
      "  pri += att_spot * (f.a_cm * L.ambient) + att_spot * max(n_dot_vp, 0.0) * (f.d_cm * L.diffuse);\n"
      "  float n_dot_h = u_phong ? dot(reflectVector(n, vp), to_eye) : dot(n, halfVector(vp, V, u_local_viewer));\n"
      "  vec3 s = att_spot * specularFactor(n_dot_vp, max(n_dot_h, 0.0), f.shininess) * (f.s_cm * L.specular);\n"
      "  if (u_separate_specular) sec += s; else pri += s;\n"
      "}\n\n"
      "vec4 shade(vec3 V, vec3 n, vec4 color, bool back) {\n"
      "  bool ta = back ? u_back_track_ambient : u_front_track_ambient;\n"
      "  bool td = back ? u_back_track_diffuse : u_front_track_diffuse;\n"
      "  bool ts = back ? u_back_track_specular : u_front_track_specular;\n"
      "  bool te = back ? u_back_track_emission : u_front_track_emission;\n"
      "  vec4 m_diffuse = back ? u_back_diffuse : u_front_diffuse;\n"
      "  Face f;\n"
      "  f.a_cm = ta ? color.rgb : (back ? u_back_ambient : u_front_ambient);\n"
      "  f.d_cm = td ? color.rgb : m_diffuse.rgb;\n"
      "  f.s_cm = ts ? color.rgb : (back ? u_back_specular : u_front_specular);\n"
      "  f.shininess = back ? u_back_shininess : u_front_shininess;\n"
      "  float alpha = td ? color.a : m_diffuse.a;\n"
      "  vec3 pri = (te ? color.rgb : (back ? u_back_emission : u_front_emission)) + f.a_cm * u_scene_ambient;\n"
      "  vec3 sec = vec3(0.0);\n"
      "  vec3 to_eye = u_local_viewer ? normalizeVec(-V) : vec3(0.0, 0.0, 1.0);\n"
      "  for (int i = 0; i < u_nlights; ++i) uberLight(V, n, to_eye, f, u_L[i], pri, sec);\n"
      "  if (u_clamp) return vec4(clamp(clamp(pri, 0.0, 1.0) + clamp(sec, 0.0, 1.0), 0.0, 1.0), clamp(alpha, 0.0, 1.0));\n"
      "  return vec4(pri + sec, alpha);\n"
      "}\n\n";
  const std::vector<GlslUniform> vertex_uniforms = {{"u_clipFromObject", Type::Mat4},
                                                    {"u_eyeFromObject", Type::Mat4},
                                                    {"u_eyeFromObjectInv", Type::Mat3}};
  std::string vs_io =
      "layout(location = 0) in vec3 in_position_obj;\n"
      "layout(location = 1) in vec3 in_normal_obj;\n"
      "layout(location = 2) in vec4 in_color;\n";
  std::string vs_main =
      "void main() {\n"
      "  vec4 V4 = u_eyeFromObject * vec4(in_position_obj, 1.0);\n"
      "  vec3 V = V4.xyz / V4.w;\n"
      "  vec3 n = eyeNormal(u_eyeFromObjectInv, in_normal_obj, u_rescale && !u_normalize, u_normalize);\n";
  std::string fs_io, fs_main = "void main() {\n", vs_body, fs_body, fs_two_side;
  if (per_vertex) {
    vs_io += "flat out vec4 v_front;\nflat out vec4 v_back;\n";
    fs_io += "flat in vec4 v_front;\nflat in vec4 v_back;\n";
    // The back colour in a loop that turns only with two-sided lighting (see uber).
    vs_main += "  v_front = shade(V, n, in_color, false);\n"
               "  v_back = v_front;\n"
               "  for (int side = 0; side < int(u_two_side); ++side) v_back = shade(V, -n, in_color, true);\n";
    fs_two_side = "uniform bool u_two_side;\n";
    fs_main += "  out_color = (u_two_side && !gl_FrontFacing) ? v_back : v_front;\n";
    vs_body = shade;
  } else {
    vs_io += "flat out vec3 v_position_eye;\nflat out vec3 v_normal_eye;\nflat out vec4 v_color;\n";
    fs_io += "flat in vec3 v_position_eye;\nflat in vec3 v_normal_eye;\nflat in vec4 v_color;\n";
    vs_main += "  v_position_eye = V;\n  v_normal_eye = n;\n  v_color = in_color;\n";
    fs_main += "  vec3 V = v_position_eye, n = v_normal_eye;\n"
               "  bool back = u_two_side && !gl_FrontFacing;\n"
               "  out_color = shade(V, back ? -n : n, v_color, back);\n";
    fs_body = shade;
  }
  vs_main += "  gl_Position = u_clipFromObject * vec4(in_position_obj, 1.0);\n}\n";
  fs_main += "}\n";
  fs_io += "layout(location = 0) out vec4 out_color;\n";

  const std::string header =
      "#version 330 core\n// Generated by glparity (glsl/glsl_generator.cpp), uber-shader variant.\n";
  std::vector<GlslUniform> vs_uniforms = vertex_uniforms;
  if (per_vertex) vs_uniforms.insert(vs_uniforms.end(), lighting.begin(), lighting.end());
  GlslProgramSource out;
  const std::string vs_code = vs_body + vs_main;
  // Per fragment the vertex stage still transforms the normal: its two switches too.
  const std::string vs_normal_switches = per_vertex ? "" : "uniform bool u_rescale;\nuniform bool u_normalize;\n";
  out.vertex = header + vs_io + declare(vs_uniforms) + (per_vertex ? light_decl : "") + vs_normal_switches + "\n" +
               twinsUsedBy(vs_code, o.robust) + vs_code;
  const std::string fs_code = fs_body + fs_main;
  out.fragment = header + fs_io + (per_vertex ? fs_two_side : declare(lighting) + light_decl) + "\n" +
                 twinsUsedBy(fs_code, o.robust) + fs_code;
  out.uniforms = vertex_uniforms;
  out.uniforms.insert(out.uniforms.end(), lighting.begin(), lighting.end());
  out.uniforms.insert(out.uniforms.end(), slots.begin(), slots.end());
  out.uses_color = true;
  out.key = o.text();
  return out;
}

}  // namespace

GlslStateKey glslStateKey(const LightingState& state, const GlslOptions& options) {
  GlslStateKey k;
  k.stage = options.stage;
  k.interpolation = options.interpolation;
  k.bug = options.bug;
  k.robust = options.robust;
  k.uber = options.uber;
  if (k.uber) return k;  // one program for every state
  const ref::Plan<double> plan = ref::makePlan<double>(state, dmat4(1.0));
  // Only what changes the source: GL_RESCALE_NORMAL does nothing under GL_NORMALIZE,
  // and the viewer and the specular model matter only where a specular term exists.
  k.normalize = plan.normalize;
  k.rescale = plan.rescale && !plan.normalize;
  k.two_side = plan.two_side;
  k.separate_specular = plan.separate_specular;
  k.emission = plan.has_emission;
  k.scene_ambient = plan.has_scene_ambient;
  k.color_material = state.color_material.enabled;
  bool need_ambient = plan.has_scene_ambient, need_specular = false;
  for (const ref::LightPlan<double>& L : plan.lights) {
    if (!L.has_ambient && !L.has_diffuse && !L.has_specular) continue;  // no code at all
    GlslStateKey::Light l;
    l.index = L.index;
    // Directional or not as glLight stores the position: eye space, in float.
    const bool positional = lightPositionEye(state.lights[L.index], state.eyeFromLight).w != 0.0f;
    l.attenuated = positional && !(L.k0 == 1.0 && L.k1 == 0.0 && L.k2 == 0.0);  // k = (1,0,0) gives 1
    l.spot = !L.cutoff180 && !(options.bug == GlslBug::SpotIgnoredOnDirectional && !positional);
    l.ambient = L.has_ambient;
    l.diffuse = L.has_diffuse;
    l.specular = L.has_specular;
    need_ambient = need_ambient || l.ambient;
    need_specular = need_specular || l.specular;
    k.lights.push_back(l);
  }
  // A tracked property counts only where a term reads it (the lit alpha always reads
  // the diffuse colour, §2.14.1).
  auto face = [&](const ref::FaceMaterial<double>& m) {
    GlslStateKey::Face f;
    f.ambient = m.track_ambient && need_ambient;
    f.diffuse = m.track_diffuse;
    f.specular = m.track_specular && need_specular;
    f.emission = m.track_emission && k.emission;
    return f;
  };
  k.local_viewer = plan.local_viewer && need_specular;
  k.phong = plan.phong && need_specular;
  k.front = face(plan.front);
  if (k.two_side) k.back = face(plan.back);
  return k;
}

std::string GlslStateKey::text() const {
  std::string t = std::string(stage == GlslOptions::Stage::PerVertex ? "vertex" : "fragment") +
                  (interpolation == GlslOptions::Interpolation::Smooth ? "-smooth" : "-flat");
  if (uber) t += "-uber";
  if (robust) t += "-robust";
  if (bug != GlslBug::None) t += "+bug-" + glslBugName(bug);
  if (uber) return t;
  auto flag = [&](bool on, const char* name) {
    if (on) t += std::string("/") + name;
  };
  flag(normalize, "normalize");
  flag(rescale, "rescale");
  flag(local_viewer, "local-viewer");
  flag(two_side, "two-side");
  flag(separate_specular, "separate-specular");
  flag(phong, "phong");
  flag(emission, "emission");
  flag(scene_ambient, "scene-ambient");
  flag(color_material, "color-material");
  auto faceText = [](const Face& f) {
    return std::string(f.ambient ? "a" : "") + (f.diffuse ? "d" : "") + (f.specular ? "s" : "") +
           (f.emission ? "e" : "");
  };
  if (color_material) t += "/track:" + faceText(front) + (two_side ? "," + faceText(back) : "");
  for (const Light& L : lights) {
    t += "/L" + std::to_string(L.index) + ":" + (L.ambient ? "a" : "") + (L.diffuse ? "d" : "") +
         (L.specular ? "s" : "") + (L.attenuated ? "+att" : "") + (L.spot ? "+spot" : "");
  }
  return t;
}

GlslProgramSource generateGlsl(const GlslStateKey& key) {
  if (key.uber) return uberProgram(key);
  return Generator(key).run();
}

GlslProgramSource generateGlsl(const LightingState& state, const GlslOptions& options) {
  return generateGlsl(glslStateKey(state, options));
}

}  // namespace glp
