#version 100
// A fixed-function lighting emulator for OpenGL ES 2.0, under glparity's user-GLES2 contract
// (docs/user-gles2.md): GL 2.1 §2.14.1 per vertex, term by term, from the contract's
// attributes and uniforms (the GL built-ins' twins, glp_ for gl_). glparity inserts the GLP_*
// defines after the #version line and supplies the fragment shader.
//
// The planted-bug shaders beside this file are this one with one change each.
precision highp float;

struct glp_LightSourceParameters {
  vec4 ambient;
  vec4 diffuse;
  vec4 specular;
  vec4 position;
  vec4 halfVector;
  vec3 spotDirection;
  float spotExponent;
  float spotCutoff;
  float spotCosCutoff;
  float constantAttenuation;
  float linearAttenuation;
  float quadraticAttenuation;
};
struct glp_MaterialParameters {
  vec4 emission;
  vec4 ambient;
  vec4 diffuse;
  vec4 specular;
  float shininess;
};
struct glp_LightModelParameters {
  vec4 ambient;
};

attribute vec4 glp_Vertex;
attribute vec3 glp_Normal;
attribute vec4 glp_Color;
uniform mat4 glp_ModelViewMatrix;
uniform mat4 glp_ModelViewProjectionMatrix;
uniform mat3 glp_NormalMatrix;
uniform float glp_NormalScale;
uniform glp_LightSourceParameters glp_LightSource[8];
uniform glp_MaterialParameters glp_FrontMaterial;
uniform glp_MaterialParameters glp_BackMaterial;
uniform glp_LightModelParameters glp_LightModel;

varying vec4 glp_FrontColor;
varying vec4 glp_BackColor;
varying vec4 glp_FrontSecondaryColor;
varying vec4 glp_BackSecondaryColor;

// Colour material: whether `face` (0 front, 1 back) takes property `mode` from glp_Color.
bool tracks(int face, int mode) {
#if GLP_COLOR_MATERIAL
  bool on_face = GLP_COLOR_MATERIAL_FACE == 0x0408 ||
                 (face == 0 ? GLP_COLOR_MATERIAL_FACE == 0x0404 : GLP_COLOR_MATERIAL_FACE == 0x0405);
  bool on_mode = GLP_COLOR_MATERIAL_MODE == mode ||
                 (GLP_COLOR_MATERIAL_MODE == 0x1602 && (mode == 0x1200 || mode == 0x1201));
  return on_face && on_mode;
#else
  return false;
#endif
}

vec4 material(int face, int mode) {
  if (tracks(face, mode)) return glp_Color;
  if (mode == 0x1600) return face == 0 ? glp_FrontMaterial.emission : glp_BackMaterial.emission;
  if (mode == 0x1200) return face == 0 ? glp_FrontMaterial.ambient : glp_BackMaterial.ambient;
  if (mode == 0x1201) return face == 0 ? glp_FrontMaterial.diffuse : glp_BackMaterial.diffuse;
  return face == 0 ? glp_FrontMaterial.specular : glp_BackMaterial.specular;
}

// x^e with GL's 0^0 = 1 (GLSL ES's pow(0, 0) is undefined).
float powGL(float x, float e) { return e == 0.0 ? 1.0 : pow(x, e); }

// Adds light i's terms (attenuation and spot applied) to the primary and specular sums.
void addLight(glp_LightSourceParameters L, vec3 V, vec3 n, int face, inout vec3 primary, inout vec3 specular) {
  vec4 P = L.position;
  vec3 VP;
  float att = 1.0;
  if (P.w != 0.0) {
    vec3 d = P.xyz / P.w - V;
    float dist = length(d);
    VP = d / dist;
    att = 1.0 / (L.constantAttenuation + L.linearAttenuation * dist + L.quadraticAttenuation * dist * dist);
  } else {
    VP = normalize(P.xyz);
  }
  float spot = 1.0;
  if (L.spotCutoff != 180.0) {
    float c = dot(-VP, normalize(L.spotDirection));
    spot = c < L.spotCosCutoff ? 0.0 : powGL(max(c, 0.0), L.spotExponent);
  }
#if GLP_LOCAL_VIEWER
  vec3 h = normalize(VP + normalize(-V));
#else
  vec3 h = normalize(VP + vec3(0.0, 0.0, 1.0));
#endif
  float n_vp = dot(n, VP);
  float shininess = face == 0 ? glp_FrontMaterial.shininess : glp_BackMaterial.shininess;
  float f = n_vp > 0.0 ? powGL(max(dot(n, h), 0.0), shininess) : 0.0;
  float k = att * spot;
  primary += k * (material(face, 0x1200).rgb * L.ambient.rgb + max(n_vp, 0.0) * material(face, 0x1201).rgb * L.diffuse.rgb);
  specular += k * f * material(face, 0x1202).rgb * L.specular.rgb;
}

// The lit colours of one face, clamped as GL_CLAMP_VERTEX_COLOR does: primary (alpha = the
// diffuse alpha) and secondary.
void shade(vec3 V, vec3 n, int face, out vec4 primary_out, out vec4 secondary_out) {
  vec3 primary = material(face, 0x1600).rgb + material(face, 0x1200).rgb * glp_LightModel.ambient.rgb;
  vec3 specular = vec3(0.0);
#if GLP_LIGHT0
  addLight(glp_LightSource[0], V, n, face, primary, specular);
#endif
#if GLP_LIGHT1
  addLight(glp_LightSource[1], V, n, face, primary, specular);
#endif
#if GLP_LIGHT2
  addLight(glp_LightSource[2], V, n, face, primary, specular);
#endif
#if GLP_LIGHT3
  addLight(glp_LightSource[3], V, n, face, primary, specular);
#endif
#if GLP_LIGHT4
  addLight(glp_LightSource[4], V, n, face, primary, specular);
#endif
#if GLP_LIGHT5
  addLight(glp_LightSource[5], V, n, face, primary, specular);
#endif
#if GLP_LIGHT6
  addLight(glp_LightSource[6], V, n, face, primary, specular);
#endif
#if GLP_LIGHT7
  addLight(glp_LightSource[7], V, n, face, primary, specular);
#endif
  float alpha = material(face, 0x1201).a;
#if GLP_SEPARATE_SPECULAR
  primary_out = clamp(vec4(primary, alpha), 0.0, 1.0);
  secondary_out = clamp(vec4(specular, 1.0), 0.0, 1.0);
#else
  primary_out = clamp(vec4(primary + specular, alpha), 0.0, 1.0);
  secondary_out = vec4(0.0, 0.0, 0.0, 1.0);
#endif
}

void main() {
  gl_Position = glp_ModelViewProjectionMatrix * glp_Vertex;
  vec4 V4 = glp_ModelViewMatrix * glp_Vertex;
  vec3 V = V4.xyz / V4.w;
  vec3 n = glp_NormalMatrix * glp_Normal;
#if GLP_RESCALE_NORMAL && !GLP_NORMALIZE
  n *= glp_NormalScale;
#endif
#if GLP_NORMALIZE
  n = normalize(n);
#endif
  vec4 primary, secondary;
  shade(V, n, 0, primary, secondary);
  glp_FrontColor = primary;
  glp_FrontSecondaryColor = secondary;
#if GLP_TWO_SIDE
  shade(V, -n, 1, primary, secondary);
#endif
  glp_BackColor = primary;
  glp_BackSecondaryColor = secondary;
}
