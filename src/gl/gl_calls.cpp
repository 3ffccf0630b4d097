// The one list of GL calls per lighting state (gl_calls.hpp). Only what differs from
// GL's initial state (GL 2.1 tables 6.x) is a Call; every initial value the scene keeps
// is a ReliedDefault, with the Restore calls that put it back in a used context.
#include "gl/gl_calls.hpp"

#include <GL/gl.h>
#include <GL/glext.h>

#include "gl/common_context.hpp"
#include "core/format.hpp"

namespace glp::gl {

using fmt::floatText;

namespace {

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

GlCall cap(GlCall::Fn fn, unsigned what) {
  GlCall c;
  c.fn = fn;
  c.a = what;
  return c;
}
GlCall vector(GlCall::Fn fn, unsigned a, unsigned b, const double* v, int n, std::string name) {
  GlCall c;
  c.fn = fn;
  c.a = a;
  c.b = b;
  for (int i = 0; i < n; ++i) c.values.push_back(float(v[i]));
  c.name = std::move(name);
  return c;
}
GlCall matrix(const glm::dmat4& m, std::string name) {
  GlCall c;
  c.fn = GlCall::Fn::LoadMatrixf;
  for (int col = 0; col < 4; ++col)
    for (int r = 0; r < 4; ++r) c.values.push_back(float(m[col][r]));  // GL stores matrices in float
  c.name = std::move(name);
  return c;
}

class Builder {
 public:
  GlCallList list;
  void comment(std::string text) { list.items.push_back({GlCallItem::Kind::Comment, {}, std::move(text)}); }
  void section(std::string text) { list.items.push_back({GlCallItem::Kind::Section, {}, std::move(text)}); }
  void call(GlCall c) { list.items.push_back({GlCallItem::Kind::Call, std::move(c), {}}); }
  void restore(GlCall c) { list.items.push_back({GlCallItem::Kind::Restore, std::move(c), {}}); }
  /// An initial value the scene keeps: listed, and restored by `restores` in a used context.
  void rely(std::string what, std::string value, std::string note, std::vector<GlCall> restores) {
    list.defaults.push_back({std::move(what), std::move(value), std::move(note)});
    for (GlCall& c : restores) restore(std::move(c));
  }
  void loadMatrix(const glm::dmat4& m, const std::string& name) {
    if (isIdentity(m)) call(cap(GlCall::Fn::LoadIdentity, 0));
    else call(matrix(m, name));
  }
};

void addLight(Builder& w, const Light& L, const Light& D, int i, bool identity_light_space) {
  using F = GlCall::Fn;
  const unsigned id = unsigned(GL_LIGHT0 + i);
  const std::string name = "GL_LIGHT" + std::to_string(i);
  const std::string p = "light" + std::to_string(i) + "_";
  w.section(name);
  w.call(cap(F::Enable, id));
  auto color = [&](const char* pname_text, GLenum pname, const char* suffix, const dvec4& v, const dvec4& d) {
    if (sameFloat(v, d)) {
      const bool white_or_black = pname != GL_AMBIENT;
      w.rely(name + " " + pname_text, tupleText(&d.x, 4),
             !white_or_black ? ""
             : i == 0        ? "GL_LIGHT0's default; GL_LIGHT1..7 start at (0, 0, 0, 1)"
                             : "the default of GL_LIGHT1..7; only GL_LIGHT0 starts white",
             {vector(F::Lightfv, id, pname, &d.x, 4, p + suffix)});
      return;
    }
    w.call(vector(F::Lightfv, id, pname, &v.x, 4, p + suffix));
  };
  color("GL_AMBIENT", GL_AMBIENT, "ambient", L.ambient, D.ambient);
  color("GL_DIFFUSE", GL_DIFFUSE, "diffuse", L.diffuse, D.diffuse);
  color("GL_SPECULAR", GL_SPECULAR, "specular", L.specular, D.specular);
  // GL stores the position and the spot direction in eye coordinates, through the
  // modelview current at the call: their initial values hold only under the identity.
  if (identity_light_space && sameFloat(L.position, D.position))
    w.rely(name + " GL_POSITION", tupleText(&D.position.x, 4), "a directional light along +z, towards the viewer",
           {vector(F::Lightfv, id, GL_POSITION, &D.position.x, 4, p + "position")});
  else
    w.call(vector(F::Lightfv, id, GL_POSITION, &L.position.x, 4, p + "position"));
  const GlCall default_direction = vector(F::Lightfv, id, GL_SPOT_DIRECTION, &D.spot_direction.x, 3, p + "spot_direction");
  if (L.spot_cutoff == 180)
    w.rely(name + " GL_SPOT_DIRECTION", tupleText(&D.spot_direction.x, 3), "unused: cutoff 180 has no cone",
           {default_direction});
  else if (identity_light_space && sameFloat(L.spot_direction, D.spot_direction))
    w.rely(name + " GL_SPOT_DIRECTION", tupleText(&D.spot_direction.x, 3), "", {default_direction});
  else
    w.call(vector(F::Lightfv, id, GL_SPOT_DIRECTION, &L.spot_direction.x, 3, p + "spot_direction"));
  auto number = [&](const char* pname_text, GLenum pname, double v, double d, const char* note) {
    if (sameFloat(v, d)) w.rely(name + " " + pname_text, floatText(float(d)), note, {GlCall::scalar(F::Lightf, id, pname, float(d))});
    else w.call(GlCall::scalar(F::Lightf, id, pname, float(v)));
  };
  number("GL_SPOT_EXPONENT", GL_SPOT_EXPONENT, L.spot_exponent, D.spot_exponent, "");
  number("GL_SPOT_CUTOFF", GL_SPOT_CUTOFF, L.spot_cutoff, D.spot_cutoff, "180: no cone, spot_i = 1");
  number("GL_CONSTANT_ATTENUATION", GL_CONSTANT_ATTENUATION, L.constant_attenuation, D.constant_attenuation, "");
  number("GL_LINEAR_ATTENUATION", GL_LINEAR_ATTENUATION, L.linear_attenuation, D.linear_attenuation, "");
  number("GL_QUADRATIC_ATTENUATION", GL_QUADRATIC_ATTENUATION, L.quadratic_attenuation, D.quadratic_attenuation,
         L.position.w == 0 ? "a directional light is not attenuated anyway" : "");
}

void addMaterial(Builder& w, const Material& front, const Material& back) {
  using F = GlCall::Fn;
  const Material D;  // GL's initial material (both faces)
  w.section("Material (GL 2.1 table 2.10); one call for both faces where they agree");
  auto color = [&](const char* pname_text, GLenum pname, const char* suffix, const dvec4& fv, const dvec4& bv,
                   const dvec4& d) {
    const std::string text = pname_text;
    const bool fd = sameFloat(fv, d), bd = sameFloat(bv, d);
    if (fd && bd) {
      w.rely("material " + text, tupleText(&d.x, 4), "both faces",
             {vector(F::Materialfv, GL_FRONT_AND_BACK, pname, &d.x, 4, std::string("material_") + suffix)});
      return;
    }
    if (sameFloat(fv, bv)) {
      w.call(vector(F::Materialfv, GL_FRONT_AND_BACK, pname, &fv.x, 4, std::string("material_") + suffix));
      return;
    }
    const GlCall front_default = vector(F::Materialfv, GL_FRONT, pname, &d.x, 4, std::string("front_") + suffix);
    const GlCall back_default = vector(F::Materialfv, GL_BACK, pname, &d.x, 4, std::string("back_") + suffix);
    if (fd) w.rely("front material " + text, tupleText(&d.x, 4), "", {front_default});
    else w.call(vector(F::Materialfv, GL_FRONT, pname, &fv.x, 4, std::string("front_") + suffix));
    if (bd) w.rely("back material " + text, tupleText(&d.x, 4), "", {back_default});
    else w.call(vector(F::Materialfv, GL_BACK, pname, &bv.x, 4, std::string("back_") + suffix));
  };
  color("GL_AMBIENT", GL_AMBIENT, "ambient", front.ambient, back.ambient, D.ambient);
  color("GL_DIFFUSE", GL_DIFFUSE, "diffuse", front.diffuse, back.diffuse, D.diffuse);
  color("GL_SPECULAR", GL_SPECULAR, "specular", front.specular, back.specular, D.specular);
  color("GL_EMISSION", GL_EMISSION, "emission", front.emission, back.emission, D.emission);
  const bool fd = sameFloat(front.shininess, D.shininess), bd = sameFloat(back.shininess, D.shininess);
  const double d = float(D.shininess);
  if (fd && bd)
    w.rely("material GL_SHININESS", "0", "both faces; x^0 = 1, so the highlight is flat",
           {GlCall::scalar(F::Materialf, GL_FRONT_AND_BACK, GL_SHININESS, d)});
  else if (sameFloat(front.shininess, back.shininess))
    w.call(GlCall::scalar(F::Materialf, GL_FRONT_AND_BACK, GL_SHININESS, float(front.shininess)));
  else {
    if (!fd) w.call(GlCall::scalar(F::Materialf, GL_FRONT, GL_SHININESS, float(front.shininess)));
    else w.restore(GlCall::scalar(F::Materialf, GL_FRONT, GL_SHININESS, d));
    if (!bd) w.call(GlCall::scalar(F::Materialf, GL_BACK, GL_SHININESS, float(back.shininess)));
    else w.restore(GlCall::scalar(F::Materialf, GL_BACK, GL_SHININESS, d));
  }
}

}  // namespace

unsigned glFaceEnum(Face fc) {
  switch (fc) {
    case Face::Front: return GL_FRONT;
    case Face::Back: return GL_BACK;
    case Face::FrontAndBack: return GL_FRONT_AND_BACK;
  }
  return GL_FRONT_AND_BACK;
}

unsigned glColorMaterialModeEnum(ColorMaterialMode m) {
  switch (m) {
    case ColorMaterialMode::Emission: return GL_EMISSION;
    case ColorMaterialMode::Ambient: return GL_AMBIENT;
    case ColorMaterialMode::Diffuse: return GL_DIFFUSE;
    case ColorMaterialMode::Specular: return GL_SPECULAR;
    case ColorMaterialMode::AmbientAndDiffuse: return GL_AMBIENT_AND_DIFFUSE;
  }
  return GL_AMBIENT_AND_DIFFUSE;
}

GlCallList lightingCalls(const LightingState& s, const dmat4& clipFromEye, const dmat4& eyeFromObject) {
  using F = GlCall::Fn;
  const LightingState D = defaultLightingState();
  Builder w;
  w.comment("The projection: not lighting state, but the image needs it.");
  w.call(cap(F::MatrixMode, GL_PROJECTION));
  w.loadMatrix(clipFromEye, "clip_from_eye");
  w.comment("The modelview current when GL_POSITION and GL_SPOT_DIRECTION are given: GL stores both in eye "
            "coordinates at that call (GL 2.1 §2.14.2), so this matrix, not the draw-time one, places the lights.");
  w.call(cap(F::MatrixMode, GL_MODELVIEW));
  const bool identity_light_space = isIdentity(s.eyeFromLight);
  w.loadMatrix(s.eyeFromLight, "eye_from_light");
  w.call(cap(F::Enable, GL_LIGHTING));
  std::string disabled;
  std::vector<GlCall> disables;
  for (int i = 0; i < kMaxLights; ++i) {
    if (s.lights[size_t(i)].enabled) {
      addLight(w, s.lights[size_t(i)], D.lights[size_t(i)], i, identity_light_space);
    } else {
      disabled += (disabled.empty() ? "GL_LIGHT" : ", GL_LIGHT") + std::to_string(i);
      disables.push_back(cap(F::Disable, unsigned(GL_LIGHT0 + i)));
    }
  }
  if (!disabled.empty()) w.rely(disabled, "disabled", "lights start disabled", std::move(disables));
  // Colour material stays off while glMaterial runs (its initial state), so no material
  // call is overridden by the current colour; glColorMaterial comes before the enable,
  // so tracking starts with the right property.
  w.restore(cap(F::Disable, GL_COLOR_MATERIAL));
  addMaterial(w, s.front, s.back);
  if (s.color_material.enabled) {
    w.section("Colour material: the current colour (glColor) replaces the tracked material property (GL 2.1 §2.14.3)");
    GlCall cm = GlCall::scalar(F::ColorMaterial, glFaceEnum(s.color_material.face),
                               glColorMaterialModeEnum(s.color_material.mode), 0);
    if (s.color_material.face == D.color_material.face && s.color_material.mode == D.color_material.mode)
      w.rely("glColorMaterial", "(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE)", "its initial face and mode", {cm});
    else
      w.call(cm);
    w.call(cap(F::Enable, GL_COLOR_MATERIAL));
  } else {
    w.rely("GL_COLOR_MATERIAL", "disabled", "materials come from glMaterial only", {});
  }
  w.section("Light model");
  if (sameFloat(s.model.ambient, D.model.ambient))
    w.rely("GL_LIGHT_MODEL_AMBIENT", tupleText(&D.model.ambient.x, 4), "the scene ambient a_cs",
           {vector(F::LightModelfv, GL_LIGHT_MODEL_AMBIENT, 0, &D.model.ambient.x, 4, "scene_ambient")});
  else
    w.call(vector(F::LightModelfv, GL_LIGHT_MODEL_AMBIENT, 0, &s.model.ambient.x, 4, "scene_ambient"));
  auto model = [&](bool set, GLenum pname, GLint on, const char* what, const char* initial, const char* note) {
    if (set) w.call(GlCall::scalar(F::LightModeli, pname, 0, on));
    else w.rely(what, initial, note, {GlCall::scalar(F::LightModeli, pname, 0, pname == GL_LIGHT_MODEL_COLOR_CONTROL ? GL_SINGLE_COLOR : GL_FALSE)});
  };
  model(s.model.local_viewer, GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE, "GL_LIGHT_MODEL_LOCAL_VIEWER", "GL_FALSE",
        "infinite viewer: h_i = VP_i + (0,0,1)");
  model(s.model.two_side, GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE, "GL_LIGHT_MODEL_TWO_SIDE", "GL_FALSE",
        "back faces are lit like front faces, with n and the front material");
  model(s.model.separate_specular, GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR,
        "GL_LIGHT_MODEL_COLOR_CONTROL", "GL_SINGLE_COLOR", "the specular sum is part of c_pri");
  if (s.front_face_cw) {
    w.section("Polygon facing: clockwise polygons face front, which picks the material and the normal's sign under "
              "two-sided lighting (GL 2.1 §2.14.1)");
    w.call(GlCall::scalar(F::FrontFace, GL_CW, 0, 0));
  } else {
    w.restore(GlCall::scalar(F::FrontFace, GL_CCW, 0, 0));
  }
  w.section("Normals (GL 2.1 §2.11.3)");
  if (s.normalize) w.call(cap(F::Enable, GL_NORMALIZE));
  else w.rely("GL_NORMALIZE", "disabled", "normals are used with the length M⁻¹ gives them", {cap(F::Disable, GL_NORMALIZE)});
  if (s.rescale_normal) w.call(cap(F::Enable, GL_RESCALE_NORMAL));
  else w.rely("GL_RESCALE_NORMAL", "disabled", "", {cap(F::Disable, GL_RESCALE_NORMAL)});
  if (!s.clamp_color) {
    w.list.needs_gl3 = true;
    w.comment("Unclamped colours (GL 3.0 glClampColor): lit colours keep values outside [0,1]; a float colour "
              "buffer keeps them and glReadPixels returns them");
    for (GLenum target : {kClampVertexColor, kClampFragmentColor, kClampReadColor})
      w.call(GlCall::scalar(F::ClampColor, target, GL_FALSE, 0));
  } else {
    w.rely("GL_CLAMP_VERTEX_COLOR", "GL_TRUE", "lit colours are clamped to [0,1]",
           {GlCall::scalar(F::ClampColor, kClampVertexColor, GL_TRUE, 0)});
    w.restore(GlCall::scalar(F::ClampColor, kClampFragmentColor, kFixedOnly, 0));
    w.restore(GlCall::scalar(F::ClampColor, kClampReadColor, kFixedOnly, 0));
  }
  if (s.normal_type != AttribType::Float || s.color_type != AttribType::Float)
    w.comment("Draw with vertex arrays: normals as " + std::string(attribTypeGlName(s.normal_type)) +
              " (glNormalPointer), colours as " + std::string(attribTypeGlName(s.color_type)) +
              " (glColorPointer, 4 components); GL converts integer components as GL 2.1 Table 2.9 says, "
              "signed ones to (2c + 1) / (2^b - 1)");
  w.section("The modelview at draw time (eye from object): vertices and normals go through it.");
  w.loadMatrix(eyeFromObject, "eye_from_object");
  if (s.specular_model == SpecularModel::Phong)
    w.list.warnings.push_back("the scene uses the article's Phong specular (R·V), which fixed-function GL cannot "
                              "compute: these calls give GL's Blinn specular (n·ĥ) with the same shininess");
  return std::move(w.list);
}

GlCallList lightingCalls(const Scene& scene) {
  return lightingCalls(scene.state, scene.clipFromEye, scene.eyeFromObject);
}

}  // namespace glp::gl
