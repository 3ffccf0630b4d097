#version 120
// PLANTED BUG (glparity's tests): the local viewer always taken: the half vector with normalize(-V) although GL_LIGHT_MODEL_LOCAL_VIEWER is off.
// Plants the decision side viewer/infinite (docs/coverage.md): the wrong value there, nowhere else.
// Otherwise correct.vert, the fixed-function emulator under glparity's user-GLSL contract.

// Colour material: whether `face` (0 front, 1 back) takes property `mode` from gl_Color.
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
  if (tracks(face, mode)) return gl_Color;
  if (mode == 0x1600) return face == 0 ? gl_FrontMaterial.emission : gl_BackMaterial.emission;
  if (mode == 0x1200) return face == 0 ? gl_FrontMaterial.ambient : gl_BackMaterial.ambient;
  if (mode == 0x1201) return face == 0 ? gl_FrontMaterial.diffuse : gl_BackMaterial.diffuse;
  return face == 0 ? gl_FrontMaterial.specular : gl_BackMaterial.specular;
}

// x^e with GL's 0^0 = 1 (GLSL's pow(0, 0) is undefined).
float powGL(float x, float e) { return e == 0.0 ? 1.0 : pow(x, e); }

// Adds light i's terms (attenuation and spot applied) to the primary and specular sums.
void addLight(int i, vec3 V, vec3 n, int face, inout vec3 primary, inout vec3 specular) {
  vec4 P = gl_LightSource[i].position;
  vec3 VP;
  float att = 1.0;
  if (P.w != 0.0) {
    vec3 d = P.xyz / P.w - V;
    float dist = length(d);
    VP = d / dist;
    att = 1.0 / (gl_LightSource[i].constantAttenuation + gl_LightSource[i].linearAttenuation * dist +
                 gl_LightSource[i].quadraticAttenuation * dist * dist);
  } else {
    VP = normalize(P.xyz);
  }
  float spot = 1.0;
  if (gl_LightSource[i].spotCutoff != 180.0) {
    float c = dot(-VP, normalize(gl_LightSource[i].spotDirection));
    spot = c < gl_LightSource[i].spotCosCutoff ? 0.0 : powGL(max(c, 0.0), gl_LightSource[i].spotExponent);
  }
#if 1  // PLANTED BUG: GLP_LOCAL_VIEWER ignored
  vec3 h = normalize(VP + normalize(-V));
#else
  vec3 h = normalize(VP + vec3(0.0, 0.0, 1.0));
#endif
  float n_vp = dot(n, VP);
  float shininess = face == 0 ? gl_FrontMaterial.shininess : gl_BackMaterial.shininess;
  float f = n_vp > 0.0 ? powGL(max(dot(n, h), 0.0), shininess) : 0.0;
  float k = att * spot;
  primary += k * (material(face, 0x1200).rgb * gl_LightSource[i].ambient.rgb +
                  max(n_vp, 0.0) * material(face, 0x1201).rgb * gl_LightSource[i].diffuse.rgb);
  specular += k * f * material(face, 0x1202).rgb * gl_LightSource[i].specular.rgb;
}

// The lit colours of one face: primary (alpha = the diffuse alpha) and secondary.
void shade(vec3 V, vec3 n, int face, out vec4 primary_out, out vec4 secondary_out) {
  vec3 primary = material(face, 0x1600).rgb + material(face, 0x1200).rgb * gl_LightModel.ambient.rgb;
  vec3 specular = vec3(0.0);
#if GLP_LIGHT0
  addLight(0, V, n, face, primary, specular);
#endif
#if GLP_LIGHT1
  addLight(1, V, n, face, primary, specular);
#endif
#if GLP_LIGHT2
  addLight(2, V, n, face, primary, specular);
#endif
#if GLP_LIGHT3
  addLight(3, V, n, face, primary, specular);
#endif
#if GLP_LIGHT4
  addLight(4, V, n, face, primary, specular);
#endif
#if GLP_LIGHT5
  addLight(5, V, n, face, primary, specular);
#endif
#if GLP_LIGHT6
  addLight(6, V, n, face, primary, specular);
#endif
#if GLP_LIGHT7
  addLight(7, V, n, face, primary, specular);
#endif
  float alpha = material(face, 0x1201).a;
#if GLP_SEPARATE_SPECULAR
  primary_out = vec4(primary, alpha);
  secondary_out = vec4(specular, 1.0);
#else
  primary_out = vec4(primary + specular, alpha);
  secondary_out = vec4(0.0, 0.0, 0.0, 1.0);
#endif
}

void main() {
  gl_Position = ftransform();
  vec4 V4 = gl_ModelViewMatrix * gl_Vertex;
  vec3 V = V4.xyz / V4.w;
  vec3 n = gl_NormalMatrix * gl_Normal;
#if GLP_RESCALE_NORMAL && !GLP_NORMALIZE
  n *= gl_NormalScale;
#endif
#if GLP_NORMALIZE
  n = normalize(n);
#endif
  vec4 primary, secondary;
  shade(V, n, 0, primary, secondary);
  gl_FrontColor = primary;
  gl_FrontSecondaryColor = secondary;
#if GLP_TWO_SIDE
  shade(V, -n, 1, primary, secondary);
#endif
  gl_BackColor = primary;
  gl_BackSecondaryColor = secondary;
}
