#include "reference/gl_state.hpp"

namespace glp {

LightingState defaultLightingState() {
  LightingState s;
  s.lights[0].diffuse = {1, 1, 1, 1};
  s.lights[0].specular = {1, 1, 1, 1};
  return s;
}

}  // namespace glp
