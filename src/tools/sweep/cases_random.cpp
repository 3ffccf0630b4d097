// Random lighting states over the whole valid GL state space (GL 2.1 §2.14, table 2.10),
// with the edges (0, 128, 90, 180, zero colours, w not in {0, 1}) drawn often enough to
// be hit in a few hundred states. Every value is rounded to 4 decimals (a mesh object's
// numbers stay so in a reproducer), then to the float GL receives.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tools/sweep/cases.hpp"

namespace glp::cases {
namespace {

using nlohmann::json;

double round4(double x) { return std::round(x * 1e4) / 1e4; }

/// A colour rounded to 4 decimals, as GL receives it.
glm::dvec4 rgba4(const glm::dvec4& c) { return glFloat(glm::dvec4(round4(c.x), round4(c.y), round4(c.z), round4(c.w))); }

/// The same, for a mesh object's "colors" (kept as given: the reader rounds it).
json rgbaJson(const glm::dvec4& c) {
  return json::array({round4(c.x), round4(c.y), round4(c.z), round4(c.w)});
}

glm::dvec3 unitVector(Rng& r) {
  for (;;) {
    const glm::dvec3 v(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
    const double l = glm::length(v);
    if (l > 0.05 && l <= 1) return v / l;
  }
}

/// A colour: usually in [lo, hi], sometimes out of [0, 1] (legal in GL), sometimes zero.
glm::dvec4 colour(Rng& r, double lo, double hi, double p_zero) {
  if (r.chance(p_zero)) return {0, 0, 0, 1};
  const bool wild = r.chance(0.08);
  glm::dvec4 c;
  for (int k = 0; k < 3; ++k) c[k] = wild ? r.uniform(-0.5, 2.0) : r.uniform(lo, hi);
  c.w = r.chance(0.2) ? r.uniform(0, 1) : 1.0;
  return c;
}

/// An exponent in [0, 128]: 0 and 128 often, small values more often than large.
double exponent(Rng& r, double p0, double p128) {
  const double u = r.uniform();
  if (u < p0) return 0;
  if (u < p0 + p128) return 128;
  const double v = r.uniform();
  return round4(128 * v * v);
}

/// `m` (GL's defaults for its face) with random values; `shininess` gets the exponent
/// as drawn (before it is rounded to float).
Material material(Rng& r, Material m, double& shininess) {
  m.ambient = rgba4(colour(r, 0, 1, 0.1));
  m.diffuse = rgba4(colour(r, 0, 1, 0.05));
  m.specular = rgba4(colour(r, 0, 1, 0.15));
  shininess = exponent(r, 0.12, 0.08);
  m.shininess = glFloat(shininess);
  if (r.chance(0.3)) m.emission = rgba4(colour(r, 0, 0.3, 0));
  return m;
}

/// Light `l` (GL's defaults for its index) enabled with random values.
Light light(Rng& r, Light l) {
  l.enabled = true;
  l.ambient = rgba4(r.chance(0.1) ? glm::dvec4(0, 0, 0, 1) : colour(r, 0, 0.3, 0));
  l.diffuse = rgba4(colour(r, 0, 1, 0.1));
  l.specular = rgba4(colour(r, 0, 1, 0.1));
  glm::dvec3 dir = unitVector(r);
  if (dir.z < -0.3 && r.chance(0.8)) dir.z = -dir.z;  // mostly on the camera's side
  const double kind = r.uniform();
  glm::dvec3 point;  // the light's point (positional) or a point along its direction
  if (kind < 0.35) {
    point = dir * r.uniform(0.5, 3.0);
    l.position = glFloat(glm::dvec4(round4(point.x), round4(point.y), round4(point.z), 0.0));
  } else {
    const double dist = r.chance(0.15) ? r.uniform(0.2, 1.1) : r.uniform(1.1, 6.0);
    point = dir * dist;
    double w = 1;
    if (kind >= 0.8) {
      w = r.uniform(0.2, 3.0) * (r.chance(0.3) ? -1 : 1);
      w = round4(w);
    }
    l.position = glFloat(glm::dvec4(round4(point.x * w), round4(point.y * w), round4(point.z * w), w));
    // Attenuation: often none, else any non-negative factors (not all zero), sometimes weak.
    if (r.chance(0.5)) {
      double k0 = r.chance(0.2) ? 0.0 : round4(r.uniform(0, 2));
      const double k1 = r.chance(0.5) ? 0.0 : round4(r.uniform(0, 1));
      const double k2 = r.chance(0.5) ? 0.0 : round4(r.uniform(0, 0.5));
      if (r.chance(0.05)) k0 = round4(r.uniform(500, 5000));
      if (k0 == 0 && k1 == 0 && k2 == 0) k0 = 1;
      l.constant_attenuation = glFloat(k0);
      l.linear_attenuation = glFloat(k1);
      l.quadratic_attenuation = glFloat(k2);
    }
  }
  if (!r.chance(0.45)) {
    const double u = r.uniform();
    const double cutoff = u < 0.1 ? 90.0 : u < 0.13 ? 0.0 : round4(r.uniform(1, 90));
    l.spot_cutoff = glFloat(cutoff);
    l.spot_exponent = glFloat(exponent(r, 0.15, 0.1));
    // Roughly at the object (at the origin), off by a random amount.
    glm::dvec3 s = -glm::normalize(point) + 0.3 * glm::dvec3(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
    if (glm::length(s) < 1e-3) s = {0, 0, -1};
    s = glm::normalize(s) * (r.chance(0.2) ? r.uniform(0.2, 5.0) : 1.0);
    glm::dvec3 d(round4(s.x), round4(s.y), round4(s.z));
    if (d == glm::dvec3(0.0)) d = {0.0, 0.0, -1.0};
    l.spot_direction = glFloat(d);
  }
  return l;
}

GeneratedScene randomScene(Rng& r, int image) {
  GeneratedScene g;
  g.image = image;
  json mesh;
  const double m = r.uniform();
  const bool plane = m >= 0.7;
  if (m < 0.45) mesh = {{"type", "sphere"}, {"level", 4 + int(r.below(5))}};
  else if (!plane) mesh = {{"type", "sphere"}, {"level", 5 + int(r.below(4))}, {"cut_above_z", round4(r.uniform(-0.3, 0.6))}};
  else mesh = {{"type", "plane"}, {"level", 2 + int(r.below(7))}};
  const double c = r.uniform();
  if (c < 0.4) mesh["colors"] = "normal";
  else if (c < 0.7) mesh["colors"] = "position";
  else mesh["colors"] = rgbaJson(colour(r, 0, 1, 0));
  if (r.chance(0.3)) mesh["normal_length"] = round4(r.uniform(0.3, 3.0));
  g.mesh = mesh;
  double min_scale = 1;  // the object's smallest scale factor
  if (r.chance(0.6)) {
    const double k = r.uniform();
    if (k < 0.3) {
      const double sc = round4(r.uniform(0.5, 2.0));
      g.scale = glm::dvec3(sc);
      min_scale = sc;
    } else if (k < 0.6) {
      const double x = round4(r.uniform(0.4, 2)), y = round4(r.uniform(0.4, 2)), z = round4(r.uniform(0.4, 2));
      g.scale = glm::dvec3(x, y, z);
      min_scale = std::min({x, y, z});
    }
    const glm::dvec3 axis = unitVector(r);
    g.rotate_deg = glm::dvec4(round4(axis.x), round4(axis.y), round4(axis.z), round4(r.uniform(-180, 180)));
  }
  if (plane) {
    glm::dvec3 eye = unitVector(r);
    if (std::fabs(eye.z) < 0.3) eye.z = eye.z < 0 ? -0.5 : 0.5;
    eye = 4.0 * glm::normalize(eye);
    g.eye = glm::dvec3(round4(eye.x), round4(eye.y), round4(eye.z));
    g.target = glm::dvec3(0, 0, 0);
    g.up = std::fabs(eye.y) > 3.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  }

  // 1 to 8 lights at random indices, few more often than many.
  static const double kCountWeights[8] = {0.35, 0.25, 0.15, 0.08, 0.05, 0.04, 0.03, 0.05};
  double u = r.uniform();
  int n = 8;
  for (int k = 0; k < 8; ++k) {
    if (u < kCountWeights[k]) {
      n = k + 1;
      break;
    }
    u -= kCountWeights[k];
  }
  std::vector<int> idx{0, 1, 2, 3, 4, 5, 6, 7};
  for (size_t i = idx.size(); i > 1; --i) std::swap(idx[i - 1], idx[r.below(i)]);
  idx.resize(size_t(n));
  std::sort(idx.begin(), idx.end());
  LightingState& st = g.state;
  for (int i : idx) st.lights[size_t(i)] = light(r, st.lights[size_t(i)]);
  const double ls = r.uniform();
  if (ls >= 0.6) g.light_space = ls < 0.8 ? LightSpace::Eye : LightSpace::Object;

  double front_shininess = 0, back_shininess = 0;
  st.front = material(r, st.front, front_shininess);
  back_shininess = front_shininess;
  if (r.chance(0.4)) st.back = st.front;
  else st.back = material(r, st.back, back_shininess);
  const double a = r.uniform();
  if (a < 0.25) st.model.ambient = glm::dvec4(0.0, 0.0, 0.0, 1.0);
  else if (a >= 0.5) st.model.ambient = rgba4(colour(r, 0, 0.5, 0));
  st.model.local_viewer = r.chance(0.5);
  st.model.two_side = r.chance(0.5);
  st.model.separate_specular = r.chance(0.5);
  if (r.chance(0.5)) {
    static const char* kModes[] = {"emission", "ambient", "diffuse", "specular", "ambient_and_diffuse"};
    static const char* kFaces[] = {"front", "back", "front_and_back"};
    st.color_material.enabled = true;
    st.color_material.mode = colorMaterialModeOf(kModes[r.below(5)]);
    st.color_material.face = faceOf(kFaces[r.below(3)]);
  }
  st.normalize = r.chance(0.5);
  st.rescale_normal = r.chance(0.5);
  // Without GL_NORMALIZE a long eye-space normal makes (n.h)^s overflow float: its
  // lit colour is then inf, and a term pass that zeroes the colour multiplying it gets
  // 0 * inf = NaN in every float evaluator (the double reference stays finite). Such
  // states are normalized instead: the bound is the normal length over the smallest
  // scale (the normal matrix is the inverse transpose).
  const double longest = mesh.value("normal_length", 1.0) / min_scale;
  const double shininess = std::max(front_shininess, back_shininess);
  if (longest > 1 && shininess * std::log2(longest) > 100) st.normalize = true;
  if (r.chance(0.15)) st.clamp_color = false;
  return g;
}

}  // namespace

std::vector<Case> randomCases(uint64_t seed, size_t count, int image) {
  std::vector<Case> out;
  out.reserve(count);
  const int width = count > 99999 ? int(std::to_string(count - 1).size()) : 5;
  for (size_t k = 0; k < count; ++k) {
    // Case k depends only on (seed, k): one generator per case, seeded from both.
    Rng mix(seed * 0x9E3779B97F4A7C15ull + k);
    Rng r(mix.next() ^ (uint64_t(k) << 32));
    char num[32];
    std::snprintf(num, sizeof num, "%0*zu", width, k);
    const std::string name = "random.s" + std::to_string(seed) + "." + num;
    GeneratedScene g = randomScene(r, image);
    // The vertex inputs and points meshes (docs/vertex-inputs.md) from a stream of their own, so that the
    // rest of a case stays what the same seed always gave. Signed integer normals are not
    // drawn: every Mesa evaluator shows mesa-signed-normalized-gl42-rule on them, which
    // would hide whatever else a case finds (the corpus holds them).
    Rng inputs(mix.next() ^ 0xA5A5A5A5u);
    g.state.front_face_cw = inputs.chance(0.3);
    g.sample_at_center = inputs.chance(0.3);
    if (inputs.chance(0.2)) g.state.color_type = AttribType::UnsignedByte;
    // A tenth of the cases draw the mesh's vertices as points of 3 or 4 pixels.
    if (inputs.chance(0.1) && !g.mesh.contains("cut_above_z")) {
      nlohmann::json points = g.mesh;
      points["from"] = g.mesh.value("type", "sphere");
      points["type"] = "points";
      points["size"] = inputs.chance(0.5) ? 3 : 4;
      g.mesh = points;
    }
    out.push_back(Case{name, buildScene(g, name), g.mesh, ""});
  }
  return out;
}

}  // namespace glp::cases
