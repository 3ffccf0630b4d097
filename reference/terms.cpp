#include "reference/terms.hpp"

#include "reference/lighting.hpp"

namespace glp {

std::string TermId::kindName() const {
  switch (kind) {
    case TermKind::Emission: return "emission";
    case TermKind::SceneAmbient: return "scene_ambient";
    case TermKind::Ambient: return "ambient";
    case TermKind::Diffuse: return "diffuse";
    case TermKind::Specular: return "specular";
    case TermKind::Sum: return "sum";
  }
  return "?";
}

std::string TermId::label() const {
  return light >= 0 ? "light" + std::to_string(light) + "." + kindName() : kindName();
}

bool tracksColor(const LightingState& s, bool front, ColorMaterialMode property) {
  if (!s.color_material.enabled) return false;
  if (front ? !faceHasFront(s.color_material.face) : !faceHasBack(s.color_material.face)) return false;
  const ColorMaterialMode m = s.color_material.mode;
  if (m == property) return true;
  return m == ColorMaterialMode::AmbientAndDiffuse &&
         (property == ColorMaterialMode::Ambient || property == ColorMaterialMode::Diffuse);
}

std::vector<TermId> activeTerms(const LightingState& s) {
  // The plan decides; the term list is what it kept.
  const ref::Plan<double> plan = ref::makePlan<double>(s, dmat4(1.0));
  std::vector<TermId> t;
  if (plan.has_emission) t.push_back({TermKind::Emission, -1});
  if (plan.has_scene_ambient) t.push_back({TermKind::SceneAmbient, -1});
  for (const auto& L : plan.lights) {
    if (L.has_ambient) t.push_back({TermKind::Ambient, L.index});
    if (L.has_diffuse) t.push_back({TermKind::Diffuse, L.index});
    if (L.has_specular) t.push_back({TermKind::Specular, L.index});
  }
  t.push_back({TermKind::Sum, -1});
  return t;
}

std::vector<Pass> makePasses(const LightingState& s) {
  std::vector<Pass> passes;
  for (const TermId& term : activeTerms(s)) {
    Pass p;
    p.term = term;
    p.state = s;
    if (term.kind == TermKind::Sum) {
      p.clamp = s.clamp_color;
      passes.push_back(p);
      continue;
    }
    LightingState& z = p.state;
    z.clamp_color = false;
    const dvec4 black(0, 0, 0, 1);
    // Emission: zero unless this is the emission pass (vertex colour when tracked).
    if (term.kind != TermKind::Emission) {
      z.front.emission = black;
      z.back.emission = black;
      if (tracksColor(s, true, ColorMaterialMode::Emission) || tracksColor(s, false, ColorMaterialMode::Emission))
        p.zero_vertex_color = true;
    }
    if (term.kind != TermKind::SceneAmbient) z.model.ambient = black;
    for (int i = 0; i < kMaxLights; ++i) {
      Light& L = z.lights[i];
      const bool mine = term.light == i;
      if (!(mine && term.kind == TermKind::Ambient)) L.ambient = black;
      if (!(mine && term.kind == TermKind::Diffuse)) L.diffuse = black;
      if (!(mine && term.kind == TermKind::Specular)) L.specular = black;
    }
    passes.push_back(p);
  }
  return passes;
}

}  // namespace glp
