#include "gl/gl_api.hpp"

#include <cstdio>

namespace glp::gl {

bool Api::load(GetProc getProc, std::vector<std::string>* missing) {
  bool ok = true;
  // Each member is assigned from getProc("gl" #name); a required null fails the load.
#define GLP_GL_LOAD(ret, name, params, required)                                 \
  name = reinterpret_cast<ret(GLAPIENTRY*) params>(getProc("gl" #name));         \
  if (!name && required) {                                                      \
    ok = false;                                                                 \
    if (missing) missing->push_back("gl" #name);                                \
  }
  GLP_GL_FUNCTIONS(GLP_GL_LOAD)
#undef GLP_GL_LOAD
  return ok;
}

std::string errorName(GLenum error) {
  switch (error) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
  }
  return enumHex(error);
}

std::string enumHex(unsigned value) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X", value);
  return buf;
}

std::string getString(const Api& api, GLenum name) {
  const GLubyte* s = api.GetString ? api.GetString(name) : nullptr;
  return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace glp::gl
