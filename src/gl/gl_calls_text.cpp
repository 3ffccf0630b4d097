// The printed form of the GL call list (gl_calls.hpp): `glparity state` and the sweep's
// `.min.c` write the calls an evaluator makes, as C.
#include "gl/gl_calls.hpp"

#include <GL/gl.h>
#include <GL/glext.h>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "gl/common_context.hpp"
#include "gl/common_draw.hpp"
#include "gl/gl_api.hpp"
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

std::string arrayText(const float* v, size_t n) {
  std::string s = "{";
  for (size_t i = 0; i < n; ++i) s += (i ? ", " : "") + f(v[i]);
  return s + "}";
}

/// The GL name of every enum the call list uses.
std::string enumName(unsigned e) {
  if (e >= GL_LIGHT0 && e < GL_LIGHT0 + unsigned(kMaxLights)) return "GL_LIGHT" + std::to_string(e - GL_LIGHT0);
  switch (e) {
#define GLP_NAME(n) \
  case n: return #n;
    GLP_NAME(GL_LIGHTING) GLP_NAME(GL_COLOR_MATERIAL) GLP_NAME(GL_NORMALIZE) GLP_NAME(GL_RESCALE_NORMAL)
    GLP_NAME(GL_PROJECTION) GLP_NAME(GL_MODELVIEW) GLP_NAME(GL_AMBIENT) GLP_NAME(GL_DIFFUSE) GLP_NAME(GL_SPECULAR)
    GLP_NAME(GL_EMISSION) GLP_NAME(GL_AMBIENT_AND_DIFFUSE) GLP_NAME(GL_SHININESS) GLP_NAME(GL_POSITION)
    GLP_NAME(GL_SPOT_DIRECTION) GLP_NAME(GL_SPOT_EXPONENT) GLP_NAME(GL_SPOT_CUTOFF)
    GLP_NAME(GL_CONSTANT_ATTENUATION) GLP_NAME(GL_LINEAR_ATTENUATION) GLP_NAME(GL_QUADRATIC_ATTENUATION)
    GLP_NAME(GL_FRONT) GLP_NAME(GL_BACK) GLP_NAME(GL_FRONT_AND_BACK) GLP_NAME(GL_LIGHT_MODEL_AMBIENT)
    GLP_NAME(GL_LIGHT_MODEL_LOCAL_VIEWER) GLP_NAME(GL_LIGHT_MODEL_TWO_SIDE) GLP_NAME(GL_LIGHT_MODEL_COLOR_CONTROL)
    GLP_NAME(GL_SINGLE_COLOR) GLP_NAME(GL_SEPARATE_SPECULAR_COLOR)
#undef GLP_NAME
    case kClampVertexColor: return "GL_CLAMP_VERTEX_COLOR";
    case kClampFragmentColor: return "GL_CLAMP_FRAGMENT_COLOR";
    case kClampReadColor: return "GL_CLAMP_READ_COLOR";
    case GL_CW: return "GL_CW";
    case GL_CCW: return "GL_CCW";
    case kFixedOnly: return "GL_FIXED_ONLY";
  }
  return enumHex(e);
}

std::string boolName(unsigned b) { return b ? "GL_TRUE" : "GL_FALSE"; }

/// The arguments before the array (or value) argument.
std::string leadingArgs(const GlCall& c) {
  using F = GlCall::Fn;
  switch (c.fn) {
    case F::Lightf: case F::Lightfv: case F::Materialf: case F::Materialfv: case F::ColorMaterial:
      return enumName(c.a) + ", " + enumName(c.b);
    case F::LightModeli: case F::LightModelfv: case F::Enable: case F::Disable: case F::MatrixMode:
    case F::ClampColor: case F::FrontFace:
      return enumName(c.a);
    case F::LoadIdentity: case F::LoadMatrixf: return "";
  }
  return "";
}

const char* fnName(GlCall::Fn fn) {
  using F = GlCall::Fn;
  switch (fn) {
    case F::Lightf: return "glLightf";
    case F::Materialf: return "glMaterialf";
    case F::LightModeli: return "glLightModeli";
    case F::ColorMaterial: return "glColorMaterial";
    case F::Enable: return "glEnable";
    case F::Disable: return "glDisable";
    case F::MatrixMode: return "glMatrixMode";
    case F::LoadIdentity: return "glLoadIdentity";
    case F::LoadMatrixf: return "glLoadMatrixf";
    case F::Lightfv: return "glLightfv";
    case F::Materialfv: return "glMaterialfv";
    case F::LightModelfv: return "glLightModelfv";
    case F::ClampColor: return "glClampColor";
    case F::FrontFace: return "glFrontFace";
  }
  return "gl";
}

/// Writes the list's items as the body of a C function.
class Printer {
 public:
  std::ostringstream o;
  void item(const GlCallItem& it) {
    switch (it.kind) {
      case GlCallItem::Kind::Comment: comment(it.text); break;
      case GlCallItem::Kind::Section: pending_ = it.text; break;
      case GlCallItem::Kind::Restore: break;  // the printed code starts from GL's initial state
      case GlCallItem::Kind::Call: call(it.call); break;
    }
  }

 private:
  void comment(const std::string& c) { o << "  /* " << c << " */\n"; }
  void call(const GlCall& c) {
    if (!pending_.empty()) comment(pending_);
    pending_.clear();
    if (c.fn == GlCall::Fn::LoadMatrixf) {
      o << "  static const GLfloat " << c.name << "[16] = {  /* column-major */\n";
      for (size_t col = 0; col < 4; ++col) {
        const std::string t = arrayText(c.values.data() + 4 * col, 4);
        o << "      " << t.substr(1, t.size() - 2) << (col < 3 ? "," : "") << "\n";
      }
      o << "  };\n";
    } else if (!c.values.empty()) {
      o << "  static const GLfloat " << c.name << "[" << c.values.size() << "] = "
        << arrayText(c.values.data(), c.values.size()) << ";\n";
    }
    o << "  " << callText(c) << ";\n";
  }
  std::string pending_;
};

}  // namespace

std::string callText(const GlCall& c) {
  using F = GlCall::Fn;
  std::string args = leadingArgs(c);
  auto then = [&](const std::string& last) { args += (args.empty() ? "" : ", ") + last; };
  switch (c.fn) {
    case F::Lightf: case F::Materialf: then(f(c.value)); break;
    case F::LightModeli:
      then(c.a == GL_LIGHT_MODEL_COLOR_CONTROL ? enumName(unsigned(c.value)) : boolName(unsigned(c.value)));
      break;
    case F::ClampColor: then(c.b == kFixedOnly ? enumName(c.b) : boolName(c.b)); break;
    case F::Lightfv: case F::Materialfv: case F::LightModelfv: case F::LoadMatrixf: then(c.name); break;
    case F::ColorMaterial: case F::Enable: case F::Disable: case F::MatrixMode: case F::LoadIdentity:
    case F::FrontFace: break;
  }
  return std::string(fnName(c.fn)) + "(" + args + ")";
}

StateCode stateCode(const Scene& scene, const std::string& function_name) {
  const GlCallList list = lightingCalls(scene);
  StateCode sc;
  sc.function_name = function_name;
  Printer w;
  w.o << "void " << function_name << "(void);\n";
  w.o << "void " << function_name << "(void) {\n";
  for (const GlCallItem& it : list.items) w.item(it);
  w.o << "}\n";
  sc.body = w.o.str();
  sc.defaults = list.defaults;
  sc.warnings = list.warnings;
  sc.needs_gl3 = list.needs_gl3;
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
