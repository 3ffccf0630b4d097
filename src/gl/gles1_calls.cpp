#include "gl/gles1_calls.hpp"

#include <GL/gl.h>
#include <GL/glext.h>

#include "gl/gles1_api.hpp"
#include "gl/gles1_fixed.hpp"
#include "reference/terms.hpp"

namespace glp::gl {
namespace {

bool hasSpecularTerm(const LightingState& s) {
  for (const TermId& t : activeTerms(s))
    if (t.kind == TermKind::Specular) return true;
  return false;
}

bool sameFloat(double a, double b) { return float(a) == float(b); }
bool sameFloat(const dvec4& a, const dvec4& b) {
  return sameFloat(a.x, b.x) && sameFloat(a.y, b.y) && sameFloat(a.z, b.z) && sameFloat(a.w, b.w);
}
bool sameMaterial(const Material& a, const Material& b) {
  return sameFloat(a.ambient, b.ambient) && sameFloat(a.diffuse, b.diffuse) && sameFloat(a.specular, b.specular) &&
         sameFloat(a.emission, b.emission) && sameFloat(a.shininess, b.shininess);
}

std::vector<GLfixed> fixedValues(const std::vector<float>& v) {
  std::vector<GLfixed> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = toFixed(v[i]);
  return out;
}

}  // namespace

std::optional<std::string> gles1NotApplicable(const LightingState& s) {
  const bool specular = hasSpecularTerm(s);
  if (s.specular_model == SpecularModel::Phong && specular)
    return "the Phong R·V model has no fixed-function counterpart";
  if (s.model.local_viewer && specular)
    return "GLES 1.1 has no local viewer: glLightModel takes GL_LIGHT_MODEL_AMBIENT and GL_LIGHT_MODEL_TWO_SIDE "
           "only, the viewer is at infinity (OpenGL ES 1.1, \"Lighting Parameter Specification\")";
  if (s.model.separate_specular && specular)
    return "GLES 1.1 has no GL_SEPARATE_SPECULAR_COLOR (GL_LIGHT_MODEL_COLOR_CONTROL): the specular sum is always "
           "part of the one lit colour (OpenGL ES 1.1, \"Lighting Parameter Specification\")";
  if (s.color_material.enabled &&
      (s.color_material.face != Face::FrontAndBack || s.color_material.mode != ColorMaterialMode::AmbientAndDiffuse))
    return "GLES 1.1 has no glColorMaterial: GL_COLOR_MATERIAL tracks the current colour with the ambient and "
           "diffuse of both faces only (OpenGL ES 1.1, \"ColorMaterial\")";
  if (s.model.two_side && !sameMaterial(s.front, s.back))
    return "GLES 1.1 has one material for both faces: glMaterial takes GL_FRONT_AND_BACK only, and two-sided "
           "lighting lights back faces with the front material and the reversed normal (OpenGL ES 1.1, \"Lighting "
           "Parameter Specification\")";
  return std::nullopt;
}

GlCallList gles1Calls(const GlCallList& list) {
  using F = GlCall::Fn;
  GlCallList out;
  out.defaults = list.defaults;
  out.warnings = list.warnings;
  for (const GlCallItem& it : list.items) {
    if (it.kind != GlCallItem::Kind::Call && it.kind != GlCallItem::Kind::Restore) {
      out.items.push_back(it);
      continue;
    }
    GlCall c = it.call;
    switch (c.fn) {
      case F::ClampColor:
      case F::ColorMaterial: continue;
      case F::LightModeli:
        if (c.a != GL_LIGHT_MODEL_TWO_SIDE) continue;
        break;
      case F::Materialf:
      case F::Materialfv:
        if (c.a == GL_BACK) continue;
        c.a = GL_FRONT_AND_BACK;
        break;
      default: break;
    }
    out.items.push_back({it.kind, std::move(c), it.text});
  }
  return out;
}

void makeGles1Calls(const Gles1Api& g, const GlCallList& list, bool fixed) {
  using F = GlCall::Fn;
  for (const GlCallItem& it : list.items) {
    if (it.kind != GlCallItem::Kind::Call && it.kind != GlCallItem::Kind::Restore) continue;
    const GlCall& c = it.call;
    const GLenum a = GLenum(c.a), b = GLenum(c.b);
    switch (c.fn) {
      case F::Lightf:
        if (fixed) g.Lightx(a, b, toFixed(float(c.value)));
        else g.Lightf(a, b, float(c.value));
        break;
      case F::Materialf:
        if (fixed) g.Materialx(a, b, toFixed(float(c.value)));
        else g.Materialf(a, b, float(c.value));
        break;
      case F::LightModeli:  // GL_LIGHT_MODEL_TWO_SIDE: 0 or not
        if (fixed) g.LightModelx(a, c.value != 0 ? toFixed(1.0) : 0);
        else g.LightModelf(a, c.value != 0 ? 1.0f : 0.0f);
        break;
      case F::Enable: g.Enable(a); break;
      case F::Disable: g.Disable(a); break;
      case F::MatrixMode: g.MatrixMode(a); break;
      case F::FrontFace: g.FrontFace(a); break;
      case F::LoadIdentity: g.LoadIdentity(); break;
      case F::LoadMatrixf:
        if (fixed) g.LoadMatrixx(fixedValues(c.values).data());
        else g.LoadMatrixf(c.values.data());
        break;
      case F::Lightfv:
        if (fixed) g.Lightxv(a, b, fixedValues(c.values).data());
        else g.Lightfv(a, b, c.values.data());
        break;
      case F::Materialfv:
        if (fixed) g.Materialxv(a, b, fixedValues(c.values).data());
        else g.Materialfv(a, b, c.values.data());
        break;
      case F::LightModelfv:
        if (fixed) g.LightModelxv(a, fixedValues(c.values).data());
        else g.LightModelfv(a, c.values.data());
        break;
      case F::ColorMaterial:
      case F::ClampColor: break;  // not in a gles1Calls() list
    }
  }
}

}  // namespace glp::gl
