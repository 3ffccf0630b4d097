#include "tools/sweep/coverage.hpp"
#include "tools/sweep/coverage_index.hpp"

#include <cstdio>
#include <sstream>


namespace glp::coverage {
namespace {

using namespace index;

const char* const kModes[] = {"emission", "ambient", "diffuse", "specular", "ambient_and_diffuse"};
const char* const kFaces[] = {"front", "back", "front_and_back"};

std::vector<Decision> makeDecisions() {
  const std::string pl = "sample x light", ps = "sample";
  std::vector<Decision> v(kDecisionCount);
  v[kLightType] = {"light.type", {"directional", "positional"}, pl, "P_i's w = 0 or not: VP = P̂ or P/w − V (every light)"};
  v[kLightW] = {"light.position_w", {"one", "other"}, pl, "a positional light's w: 1, or a homogeneous P that P/w divides"};
  v[kAttenuation] = {"light.attenuation", {"off", "on"}, pl,
                     "att_i = 1 (directional, or k = (1, 0, 0)) or 1/(k0 + k1 d + k2 d²)"};
  v[kSpotCutoff] = {"spot.cutoff", {"180", "cone"}, pl, "spot_i = 1 (cutoff 180) or the cone's factor"};
  v[kSpotCone] = {"spot.cone", {"inside", "edge", "outside"}, pl,
                  "−VP·ŝ ≥ cos cutoff (spot = (−VP·ŝ)^e), within the tolerance model's cone-edge band, or below "
                  "(spot = 0); lights with a cone"};
  v[kSpotFacing] = {"spot.facing", {"front", "behind", "behind_in_mirrored_cone"}, pl,
                    "−VP·ŝ ≥ 0, < 0, or ≤ −cos cutoff (behind the light, where |−VP·ŝ| would be inside the cone); "
                    "lights with a cone"};
  v[kSpotExponent] = {"spot.exponent", {"zero", "nonzero"}, pl,
                      "e = 0 ((−VP·ŝ)^0 = 1) or not; samples inside the cone (not on its edge)"};
  v[kDiffuseNdotVP] = {"diffuse.n_dot_vp", {"positive", "zero", "negative"}, pl,
                       "n ⊙ VP: n·VP > 0, within the tolerance model's band around 0, or < 0 (clamped to 0); lights "
                       "with a diffuse term"};
  v[kSpecularNdotVP] = {"specular.n_dot_vp", {"positive", "zero", "negative"}, pl,
                        "f_i = 1 or 0: n·VP > 0, within the band around 0, or < 0; lights with a specular term"};
  v[kSpecularNdotH] = {"specular.n_dot_h", {"positive", "nonpositive"}, pl,
                       "n ⊙ ĥ (Blinn) or R·VP_e (Phong) > 0 or clamped to 0; where f_i = 1"};
  v[kSpecularShininess] = {"specular.shininess", {"zero", "nonzero"}, pl,
                           "s_rm of the face lit: 0 ((n ⊙ ĥ)^0 = 1) or not; where f_i = 1"};
  v[kSpecularZeroBase] = {"specular.zero_base", {"shininess_zero", "shininess_nonzero"}, pl,
                          "n ⊙ ĥ = 0 raised to s: 0^0 = 1 (GL 2.1 §2.1.1) or 0^s = 0; where f_i = 1 and n·ĥ ≤ 0"};
  v[kViewer] = {"viewer", {"infinite", "local"}, pl, "VP_e = (0, 0, 1) or normalize(−V); lights with a specular term"};
  v[kModel] = {"specular.model", {"blinn", "phong"}, pl,
               "n·ĥ (GL) or the article's R·VP_e (a scene's specular_model); lights with a specular term"};
  v[kFace] = {"face", {"front_one_sided", "back_one_sided", "front_two_sided", "back_two_sided"}, ps,
              "the facing of the sample's triangle and GL_LIGHT_MODEL_TWO_SIDE: back + two-sided lights with the "
              "back material and −n"};
  Decision cm{"color_material", {"off"}, ps, "glColorMaterial(face, mode) in force, or GL_COLOR_MATERIAL off"};
  for (const char* m : kModes)
    for (const char* f : kFaces) cm.sides.push_back(std::string(m) + "/" + f);
  v[kColorMaterial] = cm;
  v[kColorMaterialFace] = {"color_material.face_lit", {"tracks", "keeps_material"}, ps,
                           "with colour material on: the face lit takes the vertex colour, or keeps its material "
                           "(colour material applies to the other face only)"};
  v[kNormals] = {"normals", {"neither", "normalize", "rescale", "both"}, ps,
                 "GL_NORMALIZE and GL_RESCALE_NORMAL (GL 2.1 §2.11.3; both: normalize wins)"};
  v[kSeparateSpecular] = {"separate_specular", {"off", "on"}, ps,
                          "GL_SEPARATE_SPECULAR_COLOR: the specular terms go to c_sec, or into c_pri"};
  v[kClamp] = {"clamp", {"on", "off"}, ps, "GL_CLAMP_VERTEX_COLOR: the colours are clamped to [0, 1], or not"};
  v[kClampPrimary] = {"clamp.primary", {"above_1", "below_0", "inside"}, "sample x channel",
                      "c_pri's R, G, B before the clamp; clamping on"};
  v[kClampSecondary] = {"clamp.secondary", {"above_1", "below_0", "inside"}, "sample x channel",
                        "c_sec's R, G, B before the clamp; separate specular and clamping on"};
  v[kClampSum] = {"clamp.sum", {"above_1", "inside"}, "sample x channel",
                  "clamp(c_pri) + clamp(c_sec) before the last clamp; separate specular and clamping on"};
  v[kClampAlpha] = {"clamp.alpha", {"above_1", "below_0", "inside"}, ps,
                    "the lit alpha (d_cm's alpha) before the clamp; clamping on"};
  for (Decision& d : v) d.unobservable.assign(d.sides.size(), "");
  auto why = [&](D d, const std::string& side, const char* reason) {
    for (size_t k = 0; k < v[d].sides.size(); ++k)
      if (v[d].sides[k] == side) v[d].unobservable[k] = reason;
  };
  why(kLightW, "one",
      "same value on every side: at w = 1, P/w is P, so dividing or not gives the same VP and distance");
  why(kSpotCone, "edge",
      "float cannot decide: −VP·ŝ within its float error of cos cutoff (and the cosine itself rounds: "
      "cos 90° is 6.1e-17 in double, −4.4e-8 in float), so a correct implementation may land inside or "
      "outside and the light's terms are not judged there");
  why(kSpotFacing, "behind",
      "same value on every side: −VP·ŝ < 0 and |−VP·ŝ| < cos cutoff, outside the cone and its mirror "
      "alike, so the spot factor is 0 whichever way the sign goes");
  why(kDiffuseNdotVP, "zero",
      "same value on every side: max(n·VP, 0) is continuous, so within the float error of n·VP = 0 "
      "(or at n·VP = 0 exactly) the clamped and the unclamped branch differ by less than the tolerance");
  return v;
}

}  // namespace

const std::vector<Decision>& decisions() {
  static const std::vector<Decision> v = makeDecisions();
  return v;
}

Counts::Counts() {
  for (const Decision& d : decisions()) {
    samples.emplace_back(d.sides.size(), 0);
    judged.emplace_back(d.sides.size(), 0);
    observable.emplace_back(d.sides.size(), 0);
  }
}


Table::Table() {
  for (const Decision& d : decisions()) {
    samples.emplace_back(d.sides.size(), 0);
    judged.emplace_back(d.sides.size(), 0);
    observable.emplace_back(d.sides.size(), 0);
    cases.emplace_back(d.sides.size(), 0);
  }
}

void Table::add(const Counts& c) {
  ++case_count;
  for (size_t d = 0; d < samples.size(); ++d)
    for (size_t k = 0; k < samples[d].size(); ++k) {
      samples[d][k] += c.samples[d][k];
      judged[d][k] += c.judged[d][k];
      observable[d][k] += c.observable[d][k];
      if (c.observable[d][k] > 0) ++cases[d][k];
    }
}

namespace {

enum class Status { Observed, Unobserved, Unobservable };

Status statusOf(const Table& t, size_t d, size_t k) {
  if (t.observable[d][k] > 0) return Status::Observed;
  return decisions()[d].unobservable[k].empty() ? Status::Unobserved : Status::Unobservable;
}

const char* statusName(Status s) {
  return s == Status::Observed ? "observed" : s == Status::Unobserved ? "UNOBSERVED" : "unobservable";
}

std::vector<std::string> sidesWith(const Table& t, Status s) {
  std::vector<std::string> out;
  const auto& ds = decisions();
  for (size_t d = 0; d < ds.size(); ++d)
    for (size_t k = 0; k < ds[d].sides.size(); ++k)
      if (statusOf(t, d, k) == s) out.push_back(ds[d].name + "/" + ds[d].sides[k]);
  return out;
}

}  // namespace

std::vector<std::string> Table::uncoveredSides() const {
  std::vector<std::string> out;
  const auto& ds = decisions();
  for (size_t d = 0; d < ds.size(); ++d)
    for (size_t k = 0; k < ds[d].sides.size(); ++k)
      if (samples[d][k] == 0) out.push_back(ds[d].name + "/" + ds[d].sides[k]);
  return out;
}

std::vector<std::string> Table::unobservedSides() const { return sidesWith(*this, Status::Unobserved); }

std::vector<std::string> Table::unobservableSides() const { return sidesWith(*this, Status::Unobservable); }

std::string tableText(const Table& t) {
  std::ostringstream o;
  const auto& ds = decisions();
  char line[512];
  std::snprintf(line, sizeof line, "%-24s %-32s %14s %14s %14s %7s  %s\n", "decision", "side", "samples", "judged",
                "observable", "cases", "counted per");
  o << "observable decision coverage over " << t.case_count << " cases (docs/coverage.md):\n" << line;
  for (size_t d = 0; d < ds.size(); ++d)
    for (size_t k = 0; k < ds[d].sides.size(); ++k) {
      const Status s = statusOf(t, d, k);
      std::snprintf(line, sizeof line, "%-24s %-32s %14llu %14llu %14llu %7llu  %s%s\n", ds[d].name.c_str(),
                    ds[d].sides[k].c_str(), static_cast<unsigned long long>(t.samples[d][k]),
                    static_cast<unsigned long long>(t.judged[d][k]),
                    static_cast<unsigned long long>(t.observable[d][k]),
                    static_cast<unsigned long long>(t.cases[d][k]), ds[d].unit.c_str(),
                    s == Status::Unobserved     ? "  UNOBSERVED"
                    : s == Status::Unobservable ? "  UNOBSERVED (unobservable, documented):"
                                                : "");
      o << line;
      if (s == Status::Unobservable) o << "    " << ds[d].unobservable[k] << "\n";
    }
  o << t.unobserved() << " unobserved decision sides (" << t.unobservableSides().size()
    << " unobservable, documented)\n";
  return o.str();
}

std::string tableCsv(const Table& t) {
  std::ostringstream o;
  const auto& ds = decisions();
  o << "decision,side,unit,samples,judged,observable,cases,status\n";
  for (size_t d = 0; d < ds.size(); ++d)
    for (size_t k = 0; k < ds[d].sides.size(); ++k)
      o << ds[d].name << "," << ds[d].sides[k] << "," << ds[d].unit << "," << t.samples[d][k] << ","
        << t.judged[d][k] << "," << t.observable[d][k] << "," << t.cases[d][k] << ","
        << statusName(statusOf(t, d, k)) << "\n";
  return o.str();
}

nlohmann::json tableJson(const Table& t) {
  using nlohmann::json;
  const auto& ds = decisions();
  json out = {{"schema_version", 1}, {"cases", t.case_count}, {"decisions", json::array()}};
  for (size_t d = 0; d < ds.size(); ++d) {
    json sides = json::array();
    for (size_t k = 0; k < ds[d].sides.size(); ++k) {
      const Status s = statusOf(t, d, k);
      sides.push_back({{"side", ds[d].sides[k]},
                       {"samples", t.samples[d][k]},
                       {"judged", t.judged[d][k]},
                       {"observable", t.observable[d][k]},
                       {"cases", t.cases[d][k]},
                       {"status", statusName(s)},
                       {"reason", s == Status::Unobservable ? json(ds[d].unobservable[k]) : json(nullptr)}});
    }
    out["decisions"].push_back({{"decision", ds[d].name}, {"unit", ds[d].unit}, {"what", ds[d].what}, {"sides", sides}});
  }
  out["unobserved"] = t.unobservedSides();
  out["unobservable"] = t.unobservableSides();
  return out;
}

}  // namespace glp::coverage
