#include "gl/gl_calls.hpp"

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "gl/common_draw.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"

namespace glp::gl {

using fmt::floatText;

namespace {

std::string f(double v) {
  std::string s = floatText(float(v) == 0.f ? 0.f : float(v));  // -0 prints as 0: same lighting
  if (s.find_first_of(".en") == std::string::npos) s += ".0";  // "1" is an int in C; "1.0f" a float
  return s + "f";
}

std::string arrayText(const double* v, int n) {
  std::string s = "{";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + f(v[i]);
  return s + "}";
}

std::string tupleText(const double* v, int n) {
  std::string s = "(";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + floatText(float(v[i]));
  return s + ")";
}

bool sameFloat(double a, double b) { return float(a) == float(b); }
bool sameFloat(const dvec4& a, const dvec4& b) {
  return sameFloat(a.x, b.x) && sameFloat(a.y, b.y) && sameFloat(a.z, b.z) && sameFloat(a.w, b.w);
}
bool sameFloat(const dvec3& a, const dvec3& b) {
  return sameFloat(a.x, b.x) && sameFloat(a.y, b.y) && sameFloat(a.z, b.z);
}
bool isIdentity(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (float(m[c][r]) != (c == r ? 1.f : 0.f)) return false;
  return true;
}

const char* faceName(Face fc) {
  switch (fc) {
    case Face::Front: return "GL_FRONT";
    case Face::Back: return "GL_BACK";
    case Face::FrontAndBack: return "GL_FRONT_AND_BACK";
  }
  return "GL_FRONT_AND_BACK";
}

const char* modeName(ColorMaterialMode m) {
  switch (m) {
    case ColorMaterialMode::Emission: return "GL_EMISSION";
    case ColorMaterialMode::Ambient: return "GL_AMBIENT";
    case ColorMaterialMode::Diffuse: return "GL_DIFFUSE";
    case ColorMaterialMode::Specular: return "GL_SPECULAR";
    case ColorMaterialMode::AmbientAndDiffuse: return "GL_AMBIENT_AND_DIFFUSE";
  }
  return "GL_AMBIENT_AND_DIFFUSE";
}

class Writer {
 public:
  std::ostringstream o;
  std::vector<ReliedDefault> defaults;
  void comment(const std::string& c) { o << "  /* " << c << " */\n"; }
  /// A comment printed only if a call follows before the next section.
  void section(const std::string& c) { pending_ = c; }
  void call(const std::string& c) {
    flush();
    o << "  " << c << ";\n";
  }
  void rely(std::string what, std::string value, std::string note = "") {
    defaults.push_back({std::move(what), std::move(value), std::move(note)});
  }
  /// `const GLfloat name[n] = {...}; call(..., name);`
  void arrayCall(const std::string& name, const double* v, int n, const std::string& fn, const std::string& args) {
    flush();
    o << "  static const GLfloat " << name << "[" << n << "] = " << arrayText(v, n) << ";\n";
    o << "  " << fn << "(" << args << ", " << name << ");\n";
  }
  void matrix(const std::string& name, const glm::dmat4& m) {
    flush();
    o << "  static const GLfloat " << name << "[16] = {  /* column-major */\n";
    for (int c = 0; c < 4; ++c) {
      const double col[4] = {m[c][0], m[c][1], m[c][2], m[c][3]};
      std::string t = arrayText(col, 4);
      o << "      " << t.substr(1, t.size() - 2) << (c < 3 ? "," : "") << "\n";
    }
    o << "  };\n";
    call("glLoadMatrixf(" + name + ")");
  }

 private:
  void flush() {
    if (!pending_.empty()) comment(pending_);
    pending_.clear();
  }
  std::string pending_;
};

void writeLight(Writer& w, const Light& L, const Light& D, int i, bool identity_light_space) {
  const std::string id = "GL_LIGHT" + std::to_string(i);
  const std::string p = "light" + std::to_string(i) + "_";
  w.section(id);
  w.call("glEnable(" + id + ")");
  auto color = [&](const char* pname, const char* suffix, const dvec4& v, const dvec4& d) {
    if (sameFloat(v, d)) {
      const bool white_or_black = std::string(pname) != "GL_AMBIENT";
      w.rely(id + " " + pname, tupleText(&d.x, 4),
             !white_or_black ? ""
             : i == 0        ? "GL_LIGHT0's default; GL_LIGHT1..7 start at (0, 0, 0, 1)"
                             : "the default of GL_LIGHT1..7; only GL_LIGHT0 starts white");
      return;
    }
    w.arrayCall(p + suffix, &v.x, 4, "glLightfv", id + ", " + pname);
  };
  color("GL_AMBIENT", "ambient", L.ambient, D.ambient);
  color("GL_DIFFUSE", "diffuse", L.diffuse, D.diffuse);
  color("GL_SPECULAR", "specular", L.specular, D.specular);
  if (identity_light_space && sameFloat(L.position, D.position))
    w.rely(id + " GL_POSITION", tupleText(&D.position.x, 4), "a directional light along +z, towards the viewer");
  else
    w.arrayCall(p + "position", &L.position.x, 4, "glLightfv", id + ", GL_POSITION");
  if (L.spot_cutoff == 180)
    w.rely(id + " GL_SPOT_DIRECTION", tupleText(&D.spot_direction.x, 3), "unused: cutoff 180 has no cone");
  else if (identity_light_space && sameFloat(L.spot_direction, D.spot_direction))
    w.rely(id + " GL_SPOT_DIRECTION", tupleText(&D.spot_direction.x, 3));
  else
    w.arrayCall(p + "spot_direction", &L.spot_direction.x, 3, "glLightfv", id + ", GL_SPOT_DIRECTION");
  auto scalar = [&](const char* pname, double v, double d, const char* note) {
    if (sameFloat(v, d)) w.rely(id + " " + pname, floatText(float(d)), note);
    else w.call("glLightf(" + id + ", " + pname + ", " + f(v) + ")");
  };
  scalar("GL_SPOT_EXPONENT", L.spot_exponent, D.spot_exponent, "");
  scalar("GL_SPOT_CUTOFF", L.spot_cutoff, D.spot_cutoff, "180: no cone, spot_i = 1");
  scalar("GL_CONSTANT_ATTENUATION", L.constant_attenuation, D.constant_attenuation, "");
  scalar("GL_LINEAR_ATTENUATION", L.linear_attenuation, D.linear_attenuation, "");
  scalar("GL_QUADRATIC_ATTENUATION", L.quadratic_attenuation, D.quadratic_attenuation,
         L.position.w == 0 ? "a directional light is not attenuated anyway" : "");
}

void writeMaterial(Writer& w, const Material& front, const Material& back) {
  const Material D;  // GL's initial material (both faces)
  w.section("Material (GL 2.1 table 2.10); one call for both faces where they agree");
  auto color = [&](const char* pname, const char* suffix, const dvec4& fv, const dvec4& bv, const dvec4& d) {
    const bool fd = sameFloat(fv, d), bd = sameFloat(bv, d);
    if (fd && bd) {
      w.rely(std::string("material ") + pname, tupleText(&d.x, 4), "both faces");
      return;
    }
    if (sameFloat(fv, bv)) {
      w.arrayCall(std::string("material_") + suffix, &fv.x, 4, "glMaterialfv", std::string("GL_FRONT_AND_BACK, ") + pname);
      return;
    }
    if (fd) w.rely(std::string("front material ") + pname, tupleText(&d.x, 4));
    else w.arrayCall(std::string("front_") + suffix, &fv.x, 4, "glMaterialfv", std::string("GL_FRONT, ") + pname);
    if (bd) w.rely(std::string("back material ") + pname, tupleText(&d.x, 4));
    else w.arrayCall(std::string("back_") + suffix, &bv.x, 4, "glMaterialfv", std::string("GL_BACK, ") + pname);
  };
  color("GL_AMBIENT", "ambient", front.ambient, back.ambient, D.ambient);
  color("GL_DIFFUSE", "diffuse", front.diffuse, back.diffuse, D.diffuse);
  color("GL_SPECULAR", "specular", front.specular, back.specular, D.specular);
  color("GL_EMISSION", "emission", front.emission, back.emission, D.emission);
  const bool fd = sameFloat(front.shininess, D.shininess), bd = sameFloat(back.shininess, D.shininess);
  if (fd && bd) w.rely("material GL_SHININESS", "0", "both faces; x^0 = 1, so the highlight is flat");
  else if (sameFloat(front.shininess, back.shininess))
    w.call("glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, " + f(front.shininess) + ")");
  else {
    if (!fd) w.call("glMaterialf(GL_FRONT, GL_SHININESS, " + f(front.shininess) + ")");
    if (!bd) w.call("glMaterialf(GL_BACK, GL_SHININESS, " + f(back.shininess) + ")");
  }
}

}  // namespace

StateCode stateCode(const Scene& scene, const std::string& function_name) {
  const LightingState& s = scene.state;
  const LightingState D = defaultLightingState();
  StateCode sc;
  sc.function_name = function_name;
  Writer w;
  w.o << "void " << function_name << "(void);\n";
  w.o << "void " << function_name << "(void) {\n";
  w.comment("The projection: not lighting state, but the image needs it.");
  w.call("glMatrixMode(GL_PROJECTION)");
  if (isIdentity(scene.clipFromEye)) w.call("glLoadIdentity()");
  else w.matrix("clip_from_eye", scene.clipFromEye);
  w.comment("The modelview current when GL_POSITION and GL_SPOT_DIRECTION are given: GL stores both in eye "
            "coordinates at that call (GL 2.1 §2.14.2), so this matrix, not the draw-time one, places the lights.");
  w.call("glMatrixMode(GL_MODELVIEW)");
  const bool identity_light_space = isIdentity(s.eyeFromLight);
  if (identity_light_space) w.call("glLoadIdentity()");
  else w.matrix("eye_from_light", s.eyeFromLight);
  w.call("glEnable(GL_LIGHTING)");
  std::string disabled;
  for (int i = 0; i < kMaxLights; ++i) {
    if (s.lights[size_t(i)].enabled) writeLight(w, s.lights[size_t(i)], D.lights[size_t(i)], i, identity_light_space);
    else disabled += (disabled.empty() ? "GL_LIGHT" : ", GL_LIGHT") + std::to_string(i);
  }
  if (!disabled.empty()) w.rely(disabled, "disabled", "lights start disabled");
  // Colour material stays off while glMaterial runs (its initial state), so no
  // material call is overridden by the current colour; glColorMaterial comes before
  // the enable, so tracking starts with the right property.
  writeMaterial(w, s.front, s.back);
  if (s.color_material.enabled) {
    w.section("Colour material: the current colour (glColor) replaces the tracked material property (GL 2.1 §2.14.3)");
    if (s.color_material.face == D.color_material.face && s.color_material.mode == D.color_material.mode)
      w.rely("glColorMaterial", "(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE)", "its initial face and mode");
    else
      w.call(std::string("glColorMaterial(") + faceName(s.color_material.face) + ", " + modeName(s.color_material.mode) + ")");
    w.call("glEnable(GL_COLOR_MATERIAL)");
  } else {
    w.rely("GL_COLOR_MATERIAL", "disabled", "materials come from glMaterial only");
  }
  w.section("Light model");
  if (sameFloat(s.model.ambient, D.model.ambient))
    w.rely("GL_LIGHT_MODEL_AMBIENT", tupleText(&D.model.ambient.x, 4), "the scene ambient a_cs");
  else
    w.arrayCall("scene_ambient", &s.model.ambient.x, 4, "glLightModelfv", "GL_LIGHT_MODEL_AMBIENT");
  if (s.model.local_viewer) w.call("glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE)");
  else w.rely("GL_LIGHT_MODEL_LOCAL_VIEWER", "GL_FALSE", "infinite viewer: h_i = VP_i + (0,0,1)");
  if (s.model.two_side) w.call("glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE)");
  else w.rely("GL_LIGHT_MODEL_TWO_SIDE", "GL_FALSE", "back faces are lit like front faces, with n and the front material");
  if (s.model.separate_specular) w.call("glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR)");
  else w.rely("GL_LIGHT_MODEL_COLOR_CONTROL", "GL_SINGLE_COLOR", "the specular sum is part of c_pri");
  w.section("Normals (GL 2.1 §2.11.3)");
  if (s.normalize) w.call("glEnable(GL_NORMALIZE)");
  else w.rely("GL_NORMALIZE", "disabled", "normals are used with the length M⁻¹ gives them");
  if (s.rescale_normal) w.call("glEnable(GL_RESCALE_NORMAL)");
  else w.rely("GL_RESCALE_NORMAL", "disabled");
  if (!s.clamp_color) {
    sc.needs_gl3 = true;
    w.comment("Unclamped colours (GL 3.0 glClampColor): lit colours keep values outside [0,1]; a float colour "
              "buffer keeps them and glReadPixels returns them");
    w.call("glClampColor(GL_CLAMP_VERTEX_COLOR, GL_FALSE)");
    w.call("glClampColor(GL_CLAMP_FRAGMENT_COLOR, GL_FALSE)");
    w.call("glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE)");
  } else {
    w.rely("GL_CLAMP_VERTEX_COLOR", "GL_TRUE", "lit colours are clamped to [0,1]");
  }
  w.section("The modelview at draw time (eye from object): vertices and normals go through it.");
  if (isIdentity(scene.eyeFromObject)) w.call("glLoadIdentity()");
  else w.matrix("eye_from_object", scene.eyeFromObject);
  w.o << "}\n";
  sc.body = w.o.str();
  sc.defaults = std::move(w.defaults);
  if (s.specular_model == SpecularModel::Phong)
    sc.warnings.push_back("the scene uses the article's Phong specular (R·V), which fixed-function GL cannot compute: "
                          "these calls give GL's Blinn specular (n·ĥ) with the same shininess");
  return sc;
}

std::string stateFunctionName(const std::vector<Scene>& scenes, size_t k) {
  if (scenes.size() <= 1) return "glparity_set_state";
  std::string v = variantName(scenes[k]);
  if (v.empty()) v = std::to_string(k);
  std::string id;
  for (char ch : v) id += (std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_');
  return "glparity_set_state_" + id;
}

std::string stateProgramText(const std::vector<Scene>& scenes) {
  std::vector<StateCode> codes;
  bool gl3 = false;
  for (size_t k = 0; k < scenes.size(); ++k) {
    codes.push_back(stateCode(scenes[k], stateFunctionName(scenes, k)));
    gl3 = gl3 || codes.back().needs_gl3;
  }
  std::ostringstream o;
  o << "/* Generated by `glparity state`: the legacy OpenGL calls (GL 2.1 §2.14) that set the lighting state of\n";
  for (const Scene& s : scenes) o << " *   " << s.name << " (" << s.source_path << ")\n";
  o << " * Call the function with a current compatibility-profile context that is still in its initial state;\n"
       " * then draw with glNormal/glColor per vertex. Every float is written exactly as glparity gives it to GL. */\n";
  if (gl3) o << "#define GL_GLEXT_PROTOTYPES 1 /* glClampColor is GL 3.0 (with a loader, fetch it from there) */\n";
  o << "#include <GL/gl.h>\n";
  if (gl3) o << "#include <GL/glext.h>\n";
  for (size_t k = 0; k < scenes.size(); ++k) {
    const StateCode& c = codes[k];
    o << "\n/* " << scenes[k].name << " */\n";
    for (const std::string& wmsg : c.warnings) o << "/* WARNING: " << wmsg << ". */\n";
    o << c.body;
    o << "/* GL defaults " << c.function_name << " relies on (initial state, not set above):\n";
    for (const ReliedDefault& d : c.defaults)
      o << " *   " << d.what << " = " << d.value << (d.note.empty() ? "" : "  (" + d.note + ")") << "\n";
    o << " */\n";
  }
  return o.str();
}

std::string osmesaHarnessText(const std::string& fn) {
  std::ostringstream o;
  o << R"(/* glparity OSMesa harness: draws the per-sample tiny triangles with the state of )" << fn << R"((). */
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

void )" << fn << R"((void);

int main(int argc, char** argv) {
  if (argc != 3) { fprintf(stderr, "usage: %s TRIANGLES OUT\n", argv[0]); return 2; }
  FILE* in = fopen(argv[1], "rb");
  if (!in) { perror(argv[1]); return 2; }
  int32_t head[3];
  if (fread(head, sizeof head[0], 3, in) != 3 || head[0] <= 0 || head[1] <= 0 || head[2] < 0) {
    fprintf(stderr, "%s: bad header\n", argv[1]); return 2;
  }
  const int w = head[0], h = head[1], n = head[2];
  float* v = malloc(sizeof(float) * 10 * (size_t)(n > 0 ? n : 1));
  if (fread(v, sizeof(float) * 10, (size_t)n, in) != (size_t)n) { fprintf(stderr, "%s: short file\n", argv[1]); return 2; }
  fclose(in);
  float* buffer = calloc((size_t)w * (size_t)h * 4, sizeof(float));
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, NULL);
  if (!ctx || !OSMesaMakeCurrent(ctx, buffer, GL_FLOAT, w, h)) { fprintf(stderr, "no OSMesa context\n"); return 3; }
  )" << fn << R"(();
  /* Read back clamped exactly when the scene clamps (as glparity's evaluator does): Mesa's
     OSMesa GL_FLOAT buffer skips the fragment clamp of primary + secondary colour. */
  GLboolean clamp_vertex = GL_TRUE;
  glGetBooleanv(GL_CLAMP_VERTEX_COLOR, &clamp_vertex);
  glClampColor(GL_CLAMP_READ_COLOR, clamp_vertex ? GL_TRUE : GL_FALSE);
  glShadeModel(GL_FLAT); /* the last vertex of each tiny triangle is the sample */
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, 10 * sizeof(float), v);
  glNormalPointer(GL_FLOAT, 10 * sizeof(float), v + 3);
  glColorPointer(4, GL_FLOAT, 10 * sizeof(float), v + 6);
  glDrawArrays(GL_TRIANGLES, 0, n);
  glFinish();
  float* rgba = malloc(sizeof(float) * 4 * (size_t)w * (size_t)h);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba);
  GLenum err = glGetError();
  if (err != GL_NO_ERROR) { fprintf(stderr, "GL error 0x%x\n", (unsigned)err); return 1; }
  FILE* out = fopen(argv[2], "wb");
  if (!out || fwrite(rgba, sizeof(float) * 4, (size_t)w * (size_t)h, out) != (size_t)w * (size_t)h) { perror(argv[2]); return 2; }
  fclose(out);
  OSMesaDestroyContext(ctx);
  free(v); free(buffer); free(rgba);
  return 0;
}
)";
  return o.str();
}

void writeHarnessTriangles(const std::string& path, const SampleSet& samples) {
  const std::vector<float> v = gl::buildInterleavedSampleTriangles(samples, false);
  static_assert(gl::kInterleavedStride == 10, "the harness reads 10 floats per vertex");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, "", "cannot write");
  const int32_t head[3] = {samples.width, samples.height, int32_t(v.size() / gl::kInterleavedStride)};
  out.write(reinterpret_cast<const char*>(head), sizeof head);
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(float)));
  if (!out) throw InputError(path, "", "writing failed");
}

}  // namespace glp::gl
