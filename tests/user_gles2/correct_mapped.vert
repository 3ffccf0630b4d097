#version 100
// The emulator of correct.vert written as an uber-shader under names of its own, as a
// GLES2-based fixed-function layer generates it: one uniform array per light field, the two
// materials in one struct array, every enable a uniform (no GLP_* define is read). The
// mapping file correct_mapped.json maps glparity's contract names (docs/user-gles2.md) to
// these, so that the shader is checked unchanged.
precision highp float;

struct Material {
  vec4 ke;  // emission
  vec4 ka;  // ambient
  vec4 kd;  // diffuse
  vec4 ks;  // specular
  float exponent;
};

attribute vec4 a_position;
attribute vec3 a_normal;
attribute vec4 a_color;
uniform mat4 u_modelview;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;
uniform float u_rescale_factor;

uniform vec4 u_light_ambient[8];
uniform vec4 u_light_diffuse[8];
uniform vec4 u_light_specular[8];
uniform vec4 u_light_position[8];
uniform vec3 u_light_spot_direction[8];
uniform float u_light_spot_exponent[8];
uniform float u_light_spot_cutoff[8];
uniform float u_light_spot_cos_cutoff[8];
uniform float u_light_attenuation_const[8];
uniform float u_light_attenuation_linear[8];
uniform float u_light_attenuation_quadratic[8];
uniform bool u_light_on[8];

uniform Material u_material[2];  // 0 front, 1 back
uniform vec4 u_scene_ambient;

uniform bool u_local_viewer;
uniform bool u_two_side;
uniform bool u_separate_specular;
uniform bool u_normalize;
uniform bool u_rescale;
uniform bool u_color_material;
uniform int u_color_material_face;  // GL_FRONT, GL_BACK, GL_FRONT_AND_BACK
uniform int u_color_material_mode;  // GL_EMISSION ... GL_AMBIENT_AND_DIFFUSE

varying vec4 v_front;
varying vec4 v_back;
varying vec4 v_front_secondary;
varying vec4 v_back_secondary;

bool tracks(int face, int mode) {
  if (!u_color_material) return false;
  bool on_face = u_color_material_face == 0x0408 ||
                 (face == 0 ? u_color_material_face == 0x0404 : u_color_material_face == 0x0405);
  bool on_mode = u_color_material_mode == mode ||
                 (u_color_material_mode == 0x1602 && (mode == 0x1200 || mode == 0x1201));
  return on_face && on_mode;
}

vec4 property(int face, int mode) {
  if (tracks(face, mode)) return a_color;
  Material m = face == 0 ? u_material[0] : u_material[1];
  if (mode == 0x1600) return m.ke;
  if (mode == 0x1200) return m.ka;
  if (mode == 0x1201) return m.kd;
  return m.ks;
}

float power(float x, float e) { return e == 0.0 ? 1.0 : pow(x, e); }

void shade(vec3 V, vec3 n, int face, out vec4 primary_out, out vec4 secondary_out) {
  vec3 ka = property(face, 0x1200).rgb, kd = property(face, 0x1201).rgb, ks = property(face, 0x1202).rgb;
  float exponent = face == 0 ? u_material[0].exponent : u_material[1].exponent;
  vec3 primary = property(face, 0x1600).rgb + ka * u_scene_ambient.rgb;
  vec3 specular = vec3(0.0);
  for (int i = 0; i < 8; ++i) {
    if (!u_light_on[i]) continue;
    vec4 P = u_light_position[i];
    vec3 VP;
    float att = 1.0;
    if (P.w != 0.0) {
      vec3 d = P.xyz / P.w - V;
      float dist = length(d);
      VP = d / dist;
      att = 1.0 / (u_light_attenuation_const[i] + u_light_attenuation_linear[i] * dist +
                   u_light_attenuation_quadratic[i] * dist * dist);
    } else {
      VP = normalize(P.xyz);
    }
    float spot = 1.0;
    if (u_light_spot_cutoff[i] != 180.0) {
      float c = dot(-VP, normalize(u_light_spot_direction[i]));
      spot = c < u_light_spot_cos_cutoff[i] ? 0.0 : power(max(c, 0.0), u_light_spot_exponent[i]);
    }
    vec3 h = normalize(VP + (u_local_viewer ? normalize(-V) : vec3(0.0, 0.0, 1.0)));
    float n_vp = dot(n, VP);
    float f = n_vp > 0.0 ? power(max(dot(n, h), 0.0), exponent) : 0.0;
    float k = att * spot;
    primary += k * (ka * u_light_ambient[i].rgb + max(n_vp, 0.0) * kd * u_light_diffuse[i].rgb);
    specular += k * f * ks * u_light_specular[i].rgb;
  }
  float alpha = property(face, 0x1201).a;
  if (u_separate_specular) {
    primary_out = clamp(vec4(primary, alpha), 0.0, 1.0);
    secondary_out = clamp(vec4(specular, 1.0), 0.0, 1.0);
  } else {
    primary_out = clamp(vec4(primary + specular, alpha), 0.0, 1.0);
    secondary_out = vec4(0.0, 0.0, 0.0, 1.0);
  }
}

void main() {
  vec4 eye = u_modelview * a_position;
  gl_Position = u_projection * eye;
  vec3 V = eye.xyz / eye.w;
  vec3 n = u_normal_matrix * a_normal;
  if (u_rescale && !u_normalize) n *= u_rescale_factor;
  if (u_normalize) n = normalize(n);
  vec4 primary, secondary;
  shade(V, n, 0, primary, secondary);
  v_front = primary;
  v_front_secondary = secondary;
  if (u_two_side) shade(V, -n, 1, primary, secondary);
  v_back = primary;
  v_back_secondary = secondary;
}
