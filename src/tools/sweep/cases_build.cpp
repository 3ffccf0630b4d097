// A generated scene's geometry: the mesh from the scene reader, the matrices as a scene
// file with the same "transform" and "camera" gets them (docs/scene-format.md), so that
// a reproducer written by sceneToJson reads back as the very same Scene.
#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "tools/sweep/cases.hpp"

namespace glp::cases {

double glFloat(double x) {
  const volatile float f = float(x);
  return double(f);
}

namespace {

glm::dmat4 glFloat(const glm::dmat4& m) {
  glm::dmat4 r;
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 4; ++k) r[c][k] = cases::glFloat(m[c][k]);
  return r;
}

/// The mesh `mesh` names, built by the one scene reader (a built-in mesh needs no file).
Mesh builtMesh(const nlohmann::json& mesh, const std::string& name) {
  const nlohmann::json doc = {{"mesh", mesh}, {"image", {{"width", 1}, {"height", 1}}}};
  return std::move(parseScene(doc.dump(), name + ".json").at(0).mesh);
}

}  // namespace

Scene buildScene(const GeneratedScene& g, const std::string& name) {
  Scene s;
  s.name = name;
  s.source_path = name + ".json";
  s.width = s.height = g.image;
  s.mesh = builtMesh(g.mesh, name);
  s.sample_at_center = g.sample_at_center;

  // worldFromObject = T * R * S (no translation here).
  glm::dmat4 worldFromObject(1.0);
  if (g.scale || g.rotate_deg) {
    glm::dmat4 sc(1.0), r(1.0), t(1.0);
    if (g.scale) sc = glm::scale(glm::dmat4(1.0), glFloat(*g.scale));
    if (g.rotate_deg) {
      const glm::dvec4 a = glFloat(*g.rotate_deg);
      r = glm::rotate(glm::dmat4(1.0), glm::radians(a.w), glm::dvec3(a));
    }
    worldFromObject = t * r * sc;
  }

  // The camera: the mesh's bounding box (in world space) framed from +z, 30 degrees.
  glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  for (const glm::vec3& p : s.mesh.positions) {
    const glm::dvec3 w = glm::dvec3(worldFromObject * glm::dvec4(glm::dvec3(p), 1.0));
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  const glm::dvec3 centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const double aspect = double(s.width) / s.height;
  const double fovy = 30;
  const glm::dvec3 target = g.target ? glFloat(*g.target) : centre;
  const double tn = std::tan(glm::radians(fovy) / 2);
  double extent = std::max(half.y, half.x / aspect);
  if (extent <= 0) extent = 1;
  const double dist = half.z + extent / (0.8 * tn);
  const glm::dvec3 eye = g.eye ? glFloat(*g.eye) : target + glm::dvec3(0, 0, dist);
  const glm::dvec3 up = g.up ? glFloat(*g.up) : glm::dvec3(0, 1, 0);
  const glm::dmat4 eyeFromWorld = glm::lookAt(eye, target, up);
  // Near and far bracket the bounding box's depth range in eye space.
  double zmin = HUGE_VAL, zmax = -HUGE_VAL;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 corner(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
    const double depth = -(eyeFromWorld * glm::dvec4(corner, 1.0)).z;
    zmin = std::min(zmin, depth);
    zmax = std::max(zmax, depth);
  }
  const double zfar = zmax > 0 ? 2 * zmax : 100;
  const double znear = zmin > 0 ? 0.5 * zmin : 1e-3 * zfar;
  s.clipFromEye = glFloat(glm::perspective(glm::radians(fovy), aspect, znear, zfar));
  // GL receives the modelview as floats (glLoadMatrixf): the product is rounded once.
  s.eyeFromObject = glFloat(eyeFromWorld * worldFromObject);

  s.state = g.state;
  const glm::dmat4 eyeFromWorldF = glFloat(eyeFromWorld);
  s.state.eyeFromLight = g.light_space == LightSpace::Eye      ? glm::dmat4(1.0)
                         : g.light_space == LightSpace::Object ? eyeFromWorldF * worldFromObject
                                                               : eyeFromWorldF;
  s.state.eyeFromLight = glFloat(s.state.eyeFromLight);
  return s;
}

}  // namespace glp::cases
