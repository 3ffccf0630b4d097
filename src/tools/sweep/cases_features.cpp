// The features the generated families vary, and the scene one choice of levels makes.
#include <cmath>
#include <map>

#include "tools/sweep/cases.hpp"
#include "core/errors.hpp"

namespace glp::cases {
namespace {

using nlohmann::json;

Feature f(const char* name, std::initializer_list<const char*> levels) {
  Feature ft{name, {}};
  for (const char* l : levels) ft.levels.push_back(Level{l});
  return ft;
}

/// A colour or position as GL receives it (floats).
glm::dvec4 rgba(double r, double g, double b, double a = 1) { return glFloat(glm::dvec4(r, g, b, a)); }

/// Where light k of n sits (before the position feature decides w): around the
/// object, tilted up, a different colour each.
glm::dvec3 lightPoint(int k, int n) {
  const double a = glm::radians(360.0 * k / n + 20.0 * (k % 2));
  const glm::dvec3 p(1.5, 2.0, 3.0);
  return {p.x * std::cos(a) + p.z * std::sin(a), p.y - 0.4 * k, -p.x * std::sin(a) + p.z * std::cos(a)};
}

}  // namespace

const std::vector<Feature>& features() {
  static const std::vector<Feature> v = {
      f("geometry", {"sphere", "hemisphere", "plane_back"}),
      f("lights.count", {"n1", "n2", "n3", "n8"}),
      f("light.position", {"positional", "directional", "w2", "near", "grazing"}),
      f("spot.cutoff", {"c180", "c90", "c45", "c15"}),
      f("spot.exponent", {"e0", "e1", "e20", "e128"}),
      f("spot.direction", {"unit", "nonunit", "away"}),
      f("attenuation", {"none", "constant", "linear", "quadratic", "weak"}),
      f("shininess", {"s23", "s0", "s1", "s128"}),
      f("viewer", {"infinite", "local"}),
      f("two_side", {"off", "on"}),
      f("separate_specular", {"off", "on"}),
      f("color_material.mode", {"off", "ambient", "diffuse", "ambient_and_diffuse", "specular", "emission"}),
      f("color_material.face", {"front_and_back", "front", "back"}),
      f("normals.mode", {"plain", "normalize", "rescale", "both"}),
      f("normals.length", {"unit", "long", "short"}),
      f("transform", {"identity", "uniform_scale", "nonuniform"}),
      f("emission", {"zero", "nonzero"}),
      f("scene_ambient", {"default", "zero", "bright"}),
      f("light_space", {"world", "eye", "object"}),
      f("colors", {"in_range", "out_of_range"}),
      f("clamp", {"on", "off"}),
      f("alpha", {"opaque", "translucent", "out_of_range"}),
  };
  return v;
}

std::vector<int> oneFeatureLevels(size_t feature, size_t level) {
  const std::vector<Feature>& fs = features();
  std::vector<int> lv(fs.size(), 0);
  auto set = [&](const char* name, const char* value) {
    for (size_t k = 0; k < fs.size(); ++k)
      if (fs[k].name == name)
        for (size_t l = 0; l < fs[k].levels.size(); ++l)
          if (fs[k].levels[l].name == value) lv[k] = int(l);
  };
  // Features that do nothing at the baseline get the companion that makes them matter.
  const std::string& f = fs.at(feature).name;
  if (f == "spot.exponent" || f == "spot.direction") set("spot.cutoff", "c45");
  if (f == "spot.direction") set("spot.exponent", "e20");
  if (f == "color_material.face") set("color_material.mode", "diffuse");
  if (f == "normals.mode") set("normals.length", "long"), set("transform", "uniform_scale");
  if (f == "two_side") set("geometry", "hemisphere");
  // A directional light in the plane's own plane: n·VP = 0 at every sample, the
  // specular switch's step (on a curved surface no sample lands that close to it). The
  // view turns x and z only, so n·VP = 0 exactly for every float implementation and the
  // samples are judged (docs/tolerance.md); shininess 0 makes f_i matter there: seen
  // from behind, n·ĥ < 0, and f_i (n ⊙ ĥ)^0 is 0 or 1 as f_i is.
  if (f == "light.position" && fs[feature].levels.at(level).name == "grazing")
    set("geometry", "plane_back"), set("shininess", "s0");
  lv[feature] = int(level);
  return lv;
}

ColorMaterialMode colorMaterialModeOf(const std::string& m) {
  return m == "ambient"    ? ColorMaterialMode::Ambient
         : m == "diffuse"  ? ColorMaterialMode::Diffuse
         : m == "specular" ? ColorMaterialMode::Specular
         : m == "emission" ? ColorMaterialMode::Emission
                           : ColorMaterialMode::AmbientAndDiffuse;
}

Face faceOf(const std::string& f) { return f == "front" ? Face::Front : f == "back" ? Face::Back : Face::FrontAndBack; }

GeneratedScene generatedScene(const std::vector<int>& lv, int image) {
  const std::vector<Feature>& fs = features();
  if (lv.size() != fs.size()) throw std::invalid_argument("generatedScene: one level per feature expected");
  std::map<std::string, std::string> L;
  for (size_t k = 0; k < fs.size(); ++k) {
    if (lv[k] < 0 || size_t(lv[k]) >= fs[k].levels.size()) throw std::invalid_argument("generatedScene: bad level");
    L[fs[k].name] = fs[k].levels[size_t(lv[k])].name;
  }

  GeneratedScene g;
  g.image = image;
  // Geometry: a sphere seen from outside, an open hemisphere whose inside (back faces)
  // shows, or a plane seen from behind (every sample a back face).
  json mesh = {{"type", "sphere"}, {"level", 6}, {"colors", "normal"}};
  if (L["geometry"] == "hemisphere") mesh["cut_above_z"] = 0.3;
  if (L["geometry"] == "plane_back") mesh = {{"type", "plane"}, {"level", 6}, {"colors", "position"}};
  // Long normals stay short enough that (n.h)^128 cannot overflow float under any
  // transform level (1.4 / 0.8 = 1.75, 1.75^128 = 1e31): an overflowed power times a
  // colour that a term pass zeroes would be 0 * inf = NaN in every float evaluator.
  if (L["normals.length"] == "long") mesh["normal_length"] = 1.4;
  if (L["normals.length"] == "short") mesh["normal_length"] = 0.5;
  g.mesh = mesh;
  const bool back_view = L["geometry"] == "plane_back";
  if (back_view) g.eye = glm::dvec3(0, 0, -4), g.target = glm::dvec3(0, 0, 0);
  if (L["transform"] == "uniform_scale") g.scale = glm::dvec3(0.8);
  if (L["transform"] == "nonuniform") g.scale = glm::dvec3(1.0, 0.8, 1.25), g.rotate_deg = glm::dvec4(1, 1, 0, 35);

  // Lights.
  LightingState& st = g.state;
  const std::string count = L["lights.count"];
  const int n = count == "n1" ? 1 : count == "n2" ? 2 : count == "n3" ? 3 : 8;
  const bool loud = L["colors"] == "out_of_range";
  for (int k = 0; k < n; ++k) {
    glm::dvec3 p = lightPoint(k, n);
    if (back_view) p.z = -p.z;
    const std::string pos = L["light.position"];
    Light& light = st.lights[size_t(k)];
    light.enabled = true;
    const double scale = 1.0 / std::sqrt(double(n));  // several lights share the brightness
    const glm::dvec3 tint(1.0 - 0.15 * (k % 3), 0.9 - 0.1 * (k % 2), 0.8 + 0.05 * (k % 4));
    const glm::dvec3 d = tint * scale * (loud ? 1.8 : 1.0);
    light.ambient = loud ? rgba(-0.2, 0.3, 1.5) : rgba(0.1, 0.1, 0.1);
    light.diffuse = rgba(d.x, d.y, d.z);
    light.specular = rgba(scale, scale, scale * 0.9);
    glm::dvec3 point = p;
    if (pos == "near") point = 1.25 * glm::normalize(p);
    if (pos == "directional") light.position = rgba(p.x, p.y, p.z, 0);
    else if (pos == "grazing") light.position = rgba(p.x, p.y, 0, 0);
    else if (pos == "w2") light.position = rgba(2 * point.x, 2 * point.y, 2 * point.z, 2);
    else light.position = rgba(point.x, point.y, point.z, 1);
    const std::string cutoff = L["spot.cutoff"];
    if (cutoff != "c180") {
      light.spot_cutoff = glFloat(std::stod(cutoff.substr(1)));
      light.spot_exponent = glFloat(std::stod(L["spot.exponent"].substr(1)));
      // Aimed at the object's centre, a little off, so that narrow cones cut across it.
      glm::dvec3 dir = glm::normalize(-point) + glm::dvec3(0.05, 0.03, 0.0);
      if (L["spot.direction"] == "nonunit") dir *= 3.0;
      // Aimed away from the object: every sample is behind the light (−VP·ŝ < 0), those
      // within the cutoff of straight behind it where |−VP·ŝ| would be inside the cone.
      if (L["spot.direction"] == "away") dir = -dir;
      light.spot_direction = glFloat(dir);
    }
    const std::string att = L["attenuation"];
    if (att == "constant") light.constant_attenuation = glFloat(2.0);
    if (att == "linear") light.constant_attenuation = glFloat(0.5), light.linear_attenuation = glFloat(0.3);
    if (att == "quadratic") light.constant_attenuation = glFloat(0.2), light.quadratic_attenuation = glFloat(0.15);
    if (att == "weak") light.constant_attenuation = glFloat(1500.0);  // att < 1e-3: still lit (§2.14.1)
  }
  if (L["light_space"] == "eye") g.light_space = LightSpace::Eye;
  if (L["light_space"] == "object") g.light_space = LightSpace::Object;

  // Materials: distinct faces, so that two-sided lighting shows which one is used.
  const double shininess = glFloat(std::stod(L["shininess"].substr(1)));
  // Out of range: the lit alpha (d_cm's) above 1 on the front, below 0 on the back,
  // which GL_CLAMP_VERTEX_COLOR clamps.
  const double alpha_front = L["alpha"] == "translucent" ? 0.5 : L["alpha"] == "out_of_range" ? 1.5 : 1.0;
  const double alpha_back = L["alpha"] == "translucent" ? 0.25 : L["alpha"] == "out_of_range" ? -0.5 : 1.0;
  st.front.ambient = rgba(0.2, 0.2, 0.2);
  st.front.diffuse = rgba(0.7, 0.5, 0.3, alpha_front);
  st.front.specular = loud ? rgba(1.4, 0.9, -0.3) : rgba(0.8, 0.8, 0.8);
  st.front.shininess = shininess;
  st.back.ambient = rgba(0.3, 0.1, 0.1);
  st.back.diffuse = rgba(0.2, 0.4, 0.9, alpha_back);
  st.back.specular = rgba(0.9, 0.9, 0.5);
  st.back.shininess = shininess;
  if (L["emission"] == "nonzero") {
    st.front.emission = rgba(0.1, 0.05, 0.0);
    st.back.emission = rgba(0.0, 0.05, 0.1);
  }

  if (L["scene_ambient"] == "zero") st.model.ambient = rgba(0, 0, 0);
  if (L["scene_ambient"] == "bright") st.model.ambient = rgba(0.6, 0.5, 0.4);
  if (L["viewer"] == "local") st.model.local_viewer = true;
  if (L["two_side"] == "on") st.model.two_side = true;
  if (L["separate_specular"] == "on") st.model.separate_specular = true;
  if (L["color_material.mode"] != "off") {
    st.color_material.enabled = true;
    st.color_material.mode = colorMaterialModeOf(L["color_material.mode"]);
    st.color_material.face = faceOf(L["color_material.face"]);
  }
  const std::string nm = L["normals.mode"];
  if (nm == "normalize" || nm == "both") st.normalize = true;
  if (nm == "rescale" || nm == "both") st.rescale_normal = true;
  if (L["clamp"] == "off") st.clamp_color = false;
  return g;
}

}  // namespace glp::cases
