// The fixed-function evaluators make the GL call list (gl_calls.hpp) through this.
#include "gl/gl_calls.hpp"

#include "gl/gl_api.hpp"

namespace glp::gl {

void makeCall(const Api& g, const GlCall& c) {
  using F = GlCall::Fn;
  switch (c.fn) {
    case F::Lightf: g.Lightf(GLenum(c.a), GLenum(c.b), float(c.value)); break;
    case F::Materialf: g.Materialf(GLenum(c.a), GLenum(c.b), float(c.value)); break;
    case F::LightModeli: g.LightModeli(GLenum(c.a), GLint(c.value)); break;
    case F::ColorMaterial: g.ColorMaterial(GLenum(c.a), GLenum(c.b)); break;
    case F::Enable: g.Enable(GLenum(c.a)); break;
    case F::Disable: g.Disable(GLenum(c.a)); break;
    case F::MatrixMode: g.MatrixMode(GLenum(c.a)); break;
    case F::LoadIdentity: g.LoadIdentity(); break;
    case F::LoadMatrixf: g.LoadMatrixf(c.values.data()); break;
    case F::Lightfv: g.Lightfv(GLenum(c.a), GLenum(c.b), c.values.data()); break;
    case F::Materialfv: g.Materialfv(GLenum(c.a), GLenum(c.b), c.values.data()); break;
    case F::LightModelfv: g.LightModelfv(GLenum(c.a), c.values.data()); break;
    case F::ClampColor: g.ClampColor(GLenum(c.a), GLenum(c.b)); break;
    case F::FrontFace: g.FrontFace(GLenum(c.a)); break;
  }
}

void makeCalls(const Api& g, const GlCallList& list) {
  for (const GlCallItem& it : list.items)
    if (it.kind == GlCallItem::Kind::Call || it.kind == GlCallItem::Kind::Restore) makeCall(g, it.call);
}

}  // namespace glp::gl
