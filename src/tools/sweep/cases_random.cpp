// Random lighting states over the whole valid GL state space (GL 2.1 §2.14, table 2.10),
// with the edges (0, 128, 90, 180, zero colours, w not in {0, 1}) drawn often enough to
// be hit in a few hundred states. Every value is rounded to 4 decimals, so that a
// reproducer reads like a hand-written scene; the parser then rounds it to float.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tools/sweep/cases.hpp"

namespace glp::cases {
namespace {

using nlohmann::json;

double round4(double x) { return std::round(x * 1e4) / 1e4; }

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

json material(Rng& r) {
  json m = {{"ambient", rgbaJson(colour(r, 0, 1, 0.1))},
            {"diffuse", rgbaJson(colour(r, 0, 1, 0.05))},
            {"specular", rgbaJson(colour(r, 0, 1, 0.15))},
            {"shininess", exponent(r, 0.12, 0.08)}};
  if (r.chance(0.3)) m["emission"] = rgbaJson(colour(r, 0, 0.3, 0));
  return m;
}

json light(Rng& r) {
  json l = json::object();
  l["ambient"] = rgbaJson(r.chance(0.1) ? glm::dvec4(0, 0, 0, 1) : colour(r, 0, 0.3, 0));
  l["diffuse"] = rgbaJson(colour(r, 0, 1, 0.1));
  l["specular"] = rgbaJson(colour(r, 0, 1, 0.1));
  glm::dvec3 dir = unitVector(r);
  if (dir.z < -0.3 && r.chance(0.8)) dir.z = -dir.z;  // mostly on the camera's side
  const double kind = r.uniform();
  glm::dvec3 point;  // the light's point (positional) or a point along its direction
  if (kind < 0.35) {
    point = dir * r.uniform(0.5, 3.0);
    l["position"] = json::array({round4(point.x), round4(point.y), round4(point.z), 0.0});
  } else {
    const double dist = r.chance(0.15) ? r.uniform(0.2, 1.1) : r.uniform(1.1, 6.0);
    point = dir * dist;
    double w = 1;
    if (kind >= 0.8) {
      w = r.uniform(0.2, 3.0) * (r.chance(0.3) ? -1 : 1);
      w = round4(w);
    }
    l["position"] = json::array({round4(point.x * w), round4(point.y * w), round4(point.z * w), w});
    // Attenuation: often none, else any non-negative factors (not all zero), sometimes weak.
    if (r.chance(0.5)) {
      double k0 = r.chance(0.2) ? 0.0 : round4(r.uniform(0, 2));
      const double k1 = r.chance(0.5) ? 0.0 : round4(r.uniform(0, 1));
      const double k2 = r.chance(0.5) ? 0.0 : round4(r.uniform(0, 0.5));
      if (r.chance(0.05)) k0 = round4(r.uniform(500, 5000));
      if (k0 == 0 && k1 == 0 && k2 == 0) k0 = 1;
      l["constant_attenuation"] = k0;
      l["linear_attenuation"] = k1;
      l["quadratic_attenuation"] = k2;
    }
  }
  if (!r.chance(0.45)) {
    const double u = r.uniform();
    const double cutoff = u < 0.1 ? 90.0 : u < 0.13 ? 0.0 : round4(r.uniform(1, 90));
    l["spot_cutoff"] = cutoff;
    l["spot_exponent"] = exponent(r, 0.15, 0.1);
    // Roughly at the object (at the origin), off by a random amount.
    glm::dvec3 s = -glm::normalize(point) + 0.3 * glm::dvec3(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
    if (glm::length(s) < 1e-3) s = {0, 0, -1};
    s = glm::normalize(s) * (r.chance(0.2) ? r.uniform(0.2, 5.0) : 1.0);
    l["spot_direction"] = json::array({round4(s.x), round4(s.y), round4(s.z)});
    if (l["spot_direction"] == json::array({0.0, 0.0, 0.0})) l["spot_direction"] = json::array({0.0, 0.0, -1.0});
  }
  return l;
}

json randomScene(Rng& r, int image) {
  json s = json::object();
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
  s["mesh"] = mesh;
  s["image"] = {{"width", image}, {"height", image}};
  if (r.chance(0.6)) {
    json t = json::object();
    const double k = r.uniform();
    if (k < 0.3) t["scale"] = round4(r.uniform(0.5, 2.0));
    else if (k < 0.6) t["scale"] = json::array({round4(r.uniform(0.4, 2)), round4(r.uniform(0.4, 2)), round4(r.uniform(0.4, 2))});
    const glm::dvec3 axis = unitVector(r);
    t["rotate_deg"] = json::array({round4(axis.x), round4(axis.y), round4(axis.z), round4(r.uniform(-180, 180))});
    s["transform"] = t;
  }
  if (plane) {
    glm::dvec3 eye = unitVector(r);
    if (std::fabs(eye.z) < 0.3) eye.z = eye.z < 0 ? -0.5 : 0.5;
    eye = 4.0 * glm::normalize(eye);
    s["camera"] = {{"eye", {round4(eye.x), round4(eye.y), round4(eye.z)}},
                   {"target", {0, 0, 0}},
                   {"up", std::fabs(eye.y) > 3.6 ? json::array({1, 0, 0}) : json::array({0, 1, 0})}};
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
  json lights = json::array();
  for (int i : idx) {
    json l = light(r);
    l["index"] = i;
    lights.push_back(l);
  }
  s["lights"] = lights;
  const double ls = r.uniform();
  if (ls >= 0.6) s["light_space"] = ls < 0.8 ? "eye" : "object";

  const json front = material(r);
  s["front_material"] = front;
  s["back_material"] = r.chance(0.4) ? front : material(r);
  json model = json::object();
  const double a = r.uniform();
  if (a < 0.25) model["ambient"] = json::array({0.0, 0.0, 0.0, 1.0});
  else if (a >= 0.5) model["ambient"] = rgbaJson(colour(r, 0, 0.5, 0));
  model["local_viewer"] = r.chance(0.5);
  model["two_side"] = r.chance(0.5);
  model["separate_specular"] = r.chance(0.5);
  s["light_model"] = model;
  if (r.chance(0.5)) {
    static const char* kModes[] = {"emission", "ambient", "diffuse", "specular", "ambient_and_diffuse"};
    static const char* kFaces[] = {"front", "back", "front_and_back"};
    s["color_material"] = {{"mode", kModes[r.below(5)]}, {"face", kFaces[r.below(3)]}};
  }
  s["normalize"] = r.chance(0.5);
  s["rescale_normal"] = r.chance(0.5);
  // Without GL_NORMALIZE a long eye-space normal makes (n.h)^s overflow float: its
  // lit colour is then inf, and a term pass that zeroes the colour multiplying it gets
  // 0 * inf = NaN in every float evaluator (the double reference stays finite). Such
  // states are normalized instead: the bound is the normal length over the smallest
  // scale (the normal matrix is the inverse transpose).
  double min_scale = 1;
  if (s.contains("transform") && s["transform"].contains("scale")) {
    const json& sc = s["transform"]["scale"];
    min_scale = sc.is_number() ? sc.get<double>() : std::min({sc[0].get<double>(), sc[1].get<double>(), sc[2].get<double>()});
  }
  const double longest = mesh.value("normal_length", 1.0) / min_scale;
  const double shininess = std::max(front.value("shininess", 0.0), s["back_material"].value("shininess", 0.0));
  if (longest > 1 && shininess * std::log2(longest) > 100) s["normalize"] = true;
  if (r.chance(0.15)) s["clamp_color"] = false;
  return s;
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
    out.push_back(Case{"random.s" + std::to_string(seed) + "." + num, randomScene(r, image), ""});
  }
  return out;
}

}  // namespace glp::cases
