// The stability catalogue: hand-placed samples ON each hazard and at graded
// distances from it (see stability.hpp).
//
// Placement. The projection ignores depth: window x = eye x / sx + ax, window y =
// eye y / sy + ay (clip z = zs·eye z with zs small, w = 1). The sample of pixel (px, py)
// therefore sits at eye (sx·(px + 0.75 − ax), sy·(py + 0.75 − ay), z) with z FREE, and
// its normal and colour are free too: a case chooses z, the normal and the colour per
// sample to put it where it wants relative to the hazard, and ax, ay (the window point
// mapped to eye x = y = 0) to put a sample exactly on an axis. The tiny triangle's other
// corners lie at the sample's depth (samples.hpp), so every evaluator lights exactly the
// float inputs placed here. Modelviews keep x and y as they are (rows 0 and 1 diagonal),
// so a transform only changes depth, normals and lighting, never the pixel.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "reference/lighting.hpp"
#include "tools/stability/stability.hpp"

namespace glp::stability {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double f32(double x) { return double(float(x)); }
dvec4 f32(const dvec4& v) { return {f32(v.x), f32(v.y), f32(v.z), f32(v.w)}; }
dvec3 f32(const dvec3& v) { return {f32(v.x), f32(v.y), f32(v.z)}; }
dmat4 f32(const dmat4& m) {
  dmat4 r;
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 4; ++k) r[c][k] = f32(m[c][k]);
  return r;
}

/// Every value GL receives as a float, rounded to float (as the scene loader does).
void roundToFloat(LightingState& s) {
  for (Light& L : s.lights) {
    L.ambient = f32(L.ambient);
    L.diffuse = f32(L.diffuse);
    L.specular = f32(L.specular);
    L.position = f32(L.position);
    L.spot_direction = f32(L.spot_direction);
    L.spot_exponent = f32(L.spot_exponent);
    L.spot_cutoff = f32(L.spot_cutoff);
    L.constant_attenuation = f32(L.constant_attenuation);
    L.linear_attenuation = f32(L.linear_attenuation);
    L.quadratic_attenuation = f32(L.quadratic_attenuation);
  }
  for (Material* m : {&s.front, &s.back}) {
    m->ambient = f32(m->ambient);
    m->diffuse = f32(m->diffuse);
    m->specular = f32(m->specular);
    m->emission = f32(m->emission);
    m->shininess = f32(m->shininess);
  }
  s.model.ambient = f32(s.model.ambient);
  s.eyeFromLight = f32(s.eyeFromLight);
}

/// One light (light 0), lights in eye space, no scene ambient, distinct colours per
/// channel so that channel mix-ups show.
LightingState baseState() {
  LightingState s = defaultLightingState();
  s.model.ambient = {0, 0, 0, 1};
  s.eyeFromLight = dmat4(1.0);
  Light& L = s.lights[0];
  L.enabled = true;
  L.ambient = {0.1, 0.1, 0.1, 1};
  L.diffuse = {0.7, 0.6, 0.5, 1};
  L.specular = {1.0, 0.9, 0.8, 1};
  L.position = {0, 0, 1, 0};
  s.front.ambient = {0.3, 0.3, 0.3, 1};
  s.front.diffuse = {0.8, 0.7, 0.6, 1};
  s.front.specular = {0.9, 0.9, 0.9, 1};
  s.front.emission = {0, 0, 0, 1};
  s.front.shininess = 8;
  s.back = s.front;
  return s;
}

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

/// Where the plain axis value of a sample comes from.
enum class AxisFrom { Given, NdotH, NdotVP, SpotMinusCutoff, OneMinusSpotCos };

struct Placed {
  int px = 0, py = 0;
  dvec3 eye{0};        // eye position; x and y must be the pixel's (Builder::ex/ey)
  dvec3 normal_eye{0, 0, 1};  // wanted eye-space normal direction (times its length)
  dvec4 color{1, 1, 1, 1};
  bool front = true;
  double axis = kNaN;  // NaN: from the case's AxisFrom
  std::string label;
  bool undefined = false;
  std::string why;
  bool reference_limited = false;
};

class Builder {
 public:
  Builder(std::string name, std::string group, std::string description, int width, int height, double sx,
          double sy, double ax = 0.75, double ay = 0.75)
      : w_(width), h_(height), sx_(sx), sy_(sy), ax_(ax), ay_(ay) {
    c_.name = std::move(name);
    c_.group = std::move(group);
    c_.description = std::move(description);
    c_.scene.name = c_.name;
    c_.scene.width = width;
    c_.scene.height = height;
    c_.scene.state = baseState();
  }
  LightingState& state() { return c_.scene.state; }
  Case& c() { return c_; }
  /// The modelview; rows 0 and 1 must keep x and y (diagonal there).
  void setModelview(const dmat4& m) { M_ = f32(m); }
  double ex(int px) const { return sx_ * (px + double(kSampleOffset) - ax_); }
  double ey(int py) const { return sy_ * (py + double(kSampleOffset) - ay_); }
  /// The next free pixel, row by row.
  std::pair<int, int> nextPixel() {
    const int k = next_++;
    if (k >= w_ * h_) throw std::logic_error("stability catalogue: case " + c_.name + " has too many samples");
    return {k % w_, k / w_};
  }
  /// A sample at the next pixel with depth z (eye space).
  Placed at(double z) {
    auto [px, py] = nextPixel();
    Placed p;
    p.px = px;
    p.py = py;
    p.eye = {ex(px), ey(py), z};
    return p;
  }
  void add(Placed p) { placed_.push_back(std::move(p)); }
  void axis(std::string name, AxisFrom from, bool log) {
    c_.axis = std::move(name);
    from_ = from;
    c_.axis_log = log;
  }
  void focus(TermKind k, int light) {
    c_.focus = k;
    c_.focus_light = light;
  }
  Case finish();

 private:
  int w_, h_;
  double sx_, sy_, ax_, ay_;
  dmat4 M_{1.0};
  AxisFrom from_ = AxisFrom::Given;
  int next_ = 0;
  Case c_;
  std::vector<Placed> placed_;
};

Case Builder::finish() {
  roundToFloat(c_.scene.state);
  Scene& sc = c_.scene;
  sc.eyeFromObject = M_;
  double zmax = 0;
  for (const Placed& p : placed_)
    if (std::isfinite(p.eye.z)) zmax = std::max(zmax, std::abs(p.eye.z));
  const double zs = zmax > 0 ? 0.5 / zmax : 1.0;
  dmat4 P(0.0);
  P[0][0] = 2.0 / (w_ * sx_);
  P[3][0] = 2.0 * ax_ / w_ - 1.0;
  P[1][1] = 2.0 / (h_ * sy_);
  P[3][1] = 2.0 * ay_ / h_ - 1.0;
  P[2][2] = zs;
  P[3][3] = 1.0;
  sc.clipFromEye = f32(P);
  const dmat4 Minv = glm::inverse(M_);
  const bool invertible = std::isfinite(Minv[0][0]) && std::isfinite(Minv[3][2]) && glm::determinant(M_) != 0;
  const dmat3 MT = glm::transpose(dmat3(M_));

  SampleSet& s = c_.samples;
  s.width = w_;
  s.height = h_;
  s.resize(placed_.size());
  c_.notes.resize(placed_.size());
  auto toObject = [&](const dvec3& eye) -> dvec3 {
    if (invertible) return dvec3(Minv * dvec4(eye, 1.0));
    // Singular upper 3x3 (the z row only, by construction): keep x and y, solve nothing
    // for depth; object z = 0 (the eye depth then follows from x and y).
    return {eye.x / M_[0][0], eye.y / M_[1][1], 0.0};
  };
  for (size_t i = 0; i < placed_.size(); ++i) {
    const Placed& p = placed_[i];
    s.px[i] = p.px;
    s.py[i] = p.py;
    const dvec3 pos = toObject(p.eye);
    const double wxA = p.px + double(kSampleOffset), wyA = p.py + double(kCornerNear);
    const double wxB = p.px + double(kCornerNear), wyB = p.py + double(kSampleOffset);
    const dvec3 a = toObject({sx_ * (wxA - ax_), sy_ * (wyA - ay_), p.eye.z});
    const dvec3 b = toObject({sx_ * (wxB - ax_), sy_ * (wyB - ay_), p.eye.z});
    // n_eye ∝ (M⁻¹)ᵀ n_obj, so n_obj = Mᵀ n_eye gives the wanted eye direction.
    const dvec3 n = invertible ? MT * p.normal_eye : p.normal_eye;
    for (int k = 0; k < 3; ++k) {
      s.pos_obj[k][i] = float(pos[k]);
      s.tri_a_obj[k][i] = float(a[k]);
      s.tri_b_obj[k][i] = float(b[k]);
      s.nrm_obj[k][i] = float(n[k]);
    }
    for (int k = 0; k < 4; ++k) s.color[k][i] = float(p.color[k]);
    s.front_facing[i] = p.front ? 1 : 0;
    s.triangle[i] = uint32_t(i);
    s.bary[0][i] = 0;
    s.bary[1][i] = 0;
    s.bary[2][i] = 1;
    c_.notes[i].axis = p.axis;
    c_.notes[i].label = p.label;
    c_.notes[i].undefined = p.undefined;
    c_.notes[i].undefined_reason = p.why;
    c_.notes[i].reference_limited = p.reference_limited;
  }
  // Axis values the reference knows best (computed from the float inputs, in double).
  if (from_ != AxisFrom::Given) {
    const auto ev = ref::evaluateSamples<double>(sc.state, sc.eyeFromObject, s, 1);
    const int l = ev.lights.empty() ? -1 : 0;
    const Light& L = sc.state.lights[size_t(ev.lights.empty() ? 0 : ev.lights[0])];
    const double cos_cut = ref::cosDegrees<double>(L.spot_cutoff);
    for (size_t i = 0; i < s.size(); ++i) {
      if (!std::isnan(c_.notes[i].axis) || l < 0) continue;
      switch (from_) {
        case AxisFrom::NdotH: c_.notes[i].axis = ev.n_dot_h[0][i]; break;
        case AxisFrom::NdotVP: c_.notes[i].axis = ev.n_dot_vp[0][i]; break;
        case AxisFrom::SpotMinusCutoff: c_.notes[i].axis = ev.spot_cos[0][i] - cos_cut; break;
        case AxisFrom::OneMinusSpotCos: c_.notes[i].axis = 1.0 - ev.spot_cos[0][i]; break;
        case AxisFrom::Given: break;
      }
    }
  }
  c_.scene_file = c_.replayable ? "scenes/stability/" + c_.name + ".json" : "";
  return std::move(c_);
}

void notReplayable(Case& c, const std::string& why) {
  c.replayable = false;
  c.not_replayable_reason = why;
  c.scene_file.clear();
}

dvec3 unitXZ(double deg) { return {std::cos(deg * kPi / 180), 0, std::sin(deg * kPi / 180)}; }

/// Normal (sqrt(1 − t²), 0, t): n·(0,0,1) = t exactly (t is a float).
dvec3 normalWithZ(double t) {
  const double tf = f32(t);
  return {std::sqrt(std::max(0.0, 1 - tf * tf)), 0, tf};
}

// ---- exponents ------------------------------------------------------------------------

/// Shininess 0: n·VP > 0 everywhere, n·ĥ from −0.6 to 0.96, exactly 0 at φ = −45°.
Case shininessZero(bool attenuated) {
  Builder b(attenuated ? "shininess-0-attenuated" : "shininess-0", "exponents",
            attenuated ? "Shininess 0 with a positional attenuated light: x^0 = 1 wherever n.VP > 0, 0^0 = 1 where n.h <= 0"
                       : "Shininess 0, directional light: x^0 = 1 wherever n.VP > 0, 0^0 = 1 where n.h <= 0 (exactly 0 at one sample)",
            16, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.front.shininess = st.back.shininess = 0;
  Light& L = st.lights[0];
  if (attenuated) {
    // Far along +x: VP ≈ (1, 0, 0) at every sample; att = 1/(1 + 1e-6·d) ≈ 0.5.
    L.position = {1e6, 0, -1, 1};
    L.linear_attenuation = 1e-6;
  } else {
    L.position = {1, 0, 0, 0};
  }
  b.axis("n.h", AxisFrom::NdotH, false);
  b.focus(TermKind::Specular, 0);
  const double phis[] = {-89, -85, -80, -75, -70, -65, -60, -55, -50, -47, -46, -45.5, -44.5, -44, -43,
                         -40, -30, -20, -10, 0, 10, 20, 30, 45, 60, 75, 85, 89};
  for (double phi : phis) {
    Placed p = b.at(-1.0);
    p.normal_eye = unitXZ(phi);
    p.label = "phi=" + sci(phi);
    b.add(p);
  }
  // Exactly n·ĥ = 0: n = (a, 0, −a) and ĥ = (c, 0, c).
  {
    Placed p = b.at(-1.0);
    const double a = f32(std::sqrt(0.5));
    p.normal_eye = {a, 0, -a};
    p.label = "n.h=0 (0^0)";
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("GL 2.1 section 2.1.1: 0^0 = 1, so the specular term is s_cm*s_cli at every sample (n.VP > 0)");
  c.notes_text.push_back("docs/lighting-facts.md §6: Mesa ffvertex gives 1, Mesa classic tnl, ANGLE and gl4es give 0 where n.h <= 0");
  if (attenuated)
    c.notes_text.push_back("Mesa ffvertex with an attenuated or spot light and shininess 0 issues LIT with the exponent "
                           "slot holding n.VP (dots = DP3 into all four components): the factor becomes (n.VP)^(n.VP)");
  return c;
}

/// ĥ = VP = (0,0,1) (directional light from the viewer, infinite viewer), n = (√(1−t²), 0, t):
/// n·ĥ = n·VP = t exactly, from 1 down to denormals, 0 and negative.
Case shininess(double s, const std::string& name) {
  Builder b(name, "exponents", "Shininess " + sci(s) + ": (n.h)^s for n.h = n.VP from 1 down to denormals, 0 and below", 16, 2,
            1e-3, 1e-3);
  LightingState& st = b.state();
  st.front.shininess = st.back.shininess = s;
  st.lights[0].position = {0, 0, 1, 0};
  b.axis("n.h", AxisFrom::NdotH, true);
  b.focus(TermKind::Specular, 0);
  const double ts[] = {1.0, 1 - 1e-7, 1 - 1e-6, 1 - 1e-5, 1 - 1e-4, 1 - 1e-3, 0.99, 0.95, 0.9, 0.8, 0.7, 0.5, 0.3,
                       0.1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-8, 1e-12, 1e-20, 1e-30, 1e-37, 1e-40, 1e-44, 0.0, -1e-8, -0.5};
  for (double t : ts) {
    Placed p = b.at(-1.0);
    p.normal_eye = normalWithZ(t);
    p.label = "n.h=" + sci(t);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("x^s has condition number s (docs/lighting-facts.md §7); x^s with s < 1 is steep at 0");
  c.notes_text.push_back("n.h below FLT_MIN (1.2e-38) is a denormal: an evaluator that flushes it gives 0^s");
  return c;
}

// ---- spot cones and steps --------------------------------------------------------------

const double kDeltas[] = {1e-2, -1e-2, 1e-3, -1e-3, 1e-4, -1e-4, 1e-5, -1e-5, 1e-6, -1e-6, 1e-7, -1e-7, 1e-8, -1e-8, 0};

/// A spot light at the eye pointing down −z; samples on the row y = 0 at cosines
/// cos(cutoff) + δ (−VP·ŝ = −z/|V|): z = −x·c/√(1−c²).
Case spotCone(const std::string& name, double cutoff_deg, double exponent, const std::string& description) {
  Builder b(name, "steps", description, 16, 2, 1e-4, 1e-4, 0.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.spot_direction = {0, 0, -1};
  L.spot_cutoff = cutoff_deg;
  L.spot_exponent = exponent;
  st.front.shininess = st.back.shininess = 4;
  b.axis("cos - cos(cutoff)", AxisFrom::SpotMinusCutoff, true);
  b.focus(TermKind::Diffuse, 0);
  const double cc = std::cos(f32(cutoff_deg) * double(3.14159265358979323846264338327950288L) / 180.0);
  for (double d : kDeltas) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px), c = cc + d;
    Placed p;
    p.px = px;
    p.py = py;
    p.eye = {x, b.ey(py), -x * c / std::sqrt(1 - c * c)};
    p.normal_eye = {0, 0, 1};
    p.label = "d=" + sci(d);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("the spot factor jumps from cos(cutoff)^e to 0 at the cone edge; samples within ~1e-6 may "
                         "legally land on either side (docs/lighting-facts.md §7)");
  c.notes_text.push_back("Mesa's cone test is strict (cos_cutoff < dot): on the edge it gives 0, the spec's >= gives cos^e");
  return c;
}

/// n·VP straddling 0 with n·ĥ ≈ 0.7: the specular switch f_i.
Case stepNdotVP() {
  Builder b("step-n-dot-vp", "steps", "n.VP straddling 0 at distances 1e-1 ... 1e-8 and exactly 0, n.h ~ 0.71: the specular switch f_i",
            16, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.lights[0].position = {1, 0, 0, 0};
  st.front.shininess = st.back.shininess = 2;
  b.axis("n.VP", AxisFrom::NdotVP, true);
  b.focus(TermKind::Specular, 0);
  const double ts[] = {1e-1, -1e-1, 1e-2, -1e-2, 1e-3, -1e-3, 1e-4, -1e-4, 1e-5, -1e-5,
                       1e-6, -1e-6, 1e-7, -1e-7, 1e-8, -1e-8, 0};
  for (double t : ts) {
    Placed p = b.at(-1.0);
    const double tf = f32(t);
    p.normal_eye = {tf, 0, std::sqrt(1 - tf * tf)};
    p.label = "n.VP=" + sci(t);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("f_i = 0 for n.VP <= 0: the specular term jumps from (n.h)^2 ~ 0.5 to 0; within ~1e-6 either side is legal");
  return c;
}

/// Cutoff 0: only the axis itself is inside (cos = 1 exactly there).
Case spotCutoff0() {
  Builder b("spot-cutoff-0", "steps", "Spot cutoff 0: a vertex exactly on the axis (inside, cos = 1) and at angles 1e-7 ... 0.1 off it",
            16, 1, 1e-4, 1e-4, 0.75, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.spot_direction = {0, 0, -1};
  L.spot_cutoff = 0;
  L.spot_exponent = 1;
  b.axis("1 - cos", AxisFrom::OneMinusSpotCos, true);
  b.focus(TermKind::Diffuse, 0);
  {
    Placed p = b.at(-1.0);  // pixel 0: x = y = 0, on the axis; |z| a power of two
    p.label = "on axis";
    b.add(p);
  }
  const double thetas[] = {1e-7, 3e-7, 1e-6, 1e-5, 1e-4, 3e-4, 1e-3, 1e-2, 1e-1};
  for (double th : thetas) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px);
    Placed p;
    p.px = px;
    p.py = py;
    p.eye = {x, b.ey(py), -x / std::tan(th)};
    p.label = "theta=" + sci(th);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("cos(0) = 1: only -VP.s >= 1 is inside; float rounds cos to 1 within ~3e-4 rad of the axis");
  return c;
}

/// Cutoff 90 with exponent 0: the plane through the light perpendicular to the axis.
Case spotCutoff90() {
  Builder b("spot-cutoff-90", "steps", "Spot cutoff 90, exponent 0: -VP.s straddling 0 (the light's half space) and exactly 0 (on the edge, 0^0)",
            16, 1, 1e-4, 1e-4, 0.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.spot_direction = {0, 0, -1};
  L.spot_cutoff = 90;
  L.spot_exponent = 0;
  b.axis("cos - cos(cutoff)", AxisFrom::SpotMinusCutoff, true);
  b.focus(TermKind::Diffuse, 0);
  for (double d : kDeltas) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px);
    Placed p;
    p.px = px;
    p.py = py;
    // −VP·ŝ = −z/|V| = d: z = −x·d/√(1−d²); d = 0 puts the vertex in the plane z = 0.
    p.eye = {x, b.ey(py), -x * d / std::sqrt(1 - d * d)};
    p.normal_eye = {-1, 0, 0};  // facing the light (VP ≈ (−1, 0, 0))
    p.label = "d=" + sci(d);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("on the edge (-VP.s = 0) the spec's >= cos(90) = 0 puts the vertex inside with 0^0 = 1, and the "
                         "reference takes cos(90 deg) = 0 exactly (ref::cosDegrees); an implementation computing "
                         "cos(90 * pi/180) gets -4.4e-8 in float (inside) or 6.1e-17 in double (outside), and Mesa's "
                         "strict test puts it outside: the sample is on a step, either side is legal");
  return c;
}

/// Cutoff 180: no cone at all, whatever the direction or exponent.
Case spotCutoff180() {
  Builder b("spot-cutoff-180", "steps", "Spot cutoff 180 (no cone) with exponent 128: vertices all around the light get spot = 1",
            16, 1, 0.05, 0.05, 8.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, -1, 1};
  L.spot_direction = {0, 0, 1};
  L.spot_cutoff = 180;
  L.spot_exponent = 128;
  b.axis("angle from the spot axis (deg)", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  const double zs[] = {-3, -2, -1.5, -1.2, -1.05, -1.01, -1.0, -0.99, -0.95, -0.8, -0.5, 0, 0.5, 1, 2, 4};
  for (double z : zs) {
    Placed p = b.at(z);
    const dvec3 to_v = p.eye - dvec3(0, 0, -1);
    p.axis = std::acos(std::clamp(to_v.z / glm::length(to_v), -1.0, 1.0)) * 180 / kPi;
    p.normal_eye = glm::normalize(dvec3(0, 0, -1) - p.eye);  // facing the light
    p.label = "z=" + sci(z);
    b.add(p);
  }
  return b.finish();
}

/// Vertices as close to the 60° cone edge as float allows, and two controls.
Case spotConeEdge() {
  Builder b("spot-cone-edge-60", "steps", "Vertices exactly on the 60 degree cone edge (as nearly as float inputs allow), exponent 1",
            16, 1, 1e-4, 1e-4, 0.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.spot_direction = {0, 0, -1};
  L.spot_cutoff = 60;
  L.spot_exponent = 1;
  b.axis("cos - cos(cutoff)", AxisFrom::SpotMinusCutoff, true);
  b.focus(TermKind::Diffuse, 0);
  const double cc = ref::cosDegrees<double>(60.0);  // 1/2 exactly
  for (int k = 0; k < 14; ++k) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px);
    const double d = k == 12 ? 1e-3 : k == 13 ? -1e-3 : 0.0;
    const double c = cc + d;
    Placed p;
    p.px = px;
    p.py = py;
    p.eye = {x, b.ey(py), -x * c / std::sqrt(1 - c * c)};
    p.label = d == 0 ? "edge" : "d=" + sci(d);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("a vertex on the edge: the spec's >= lights it (0.5), Mesa's strict test does not; both are within rounding");
  return c;
}

// ---- degenerate vectors -----------------------------------------------------------------

/// Infinite viewer, positional light behind the vertices on the eye's axis: VP → (0,0,−1),
/// h = VP + (0,0,1) → 0. Exactly 0 at pixel 0 (x = y = 0).
Case halfVectorZeroInfinite() {
  Builder b("half-vector-zero-infinite", "degenerate",
            "Half vector zero, infinite viewer: the light straight behind the vertex (VP = (0,0,-1)), and angles 1e-7 ... 0.3 from it",
            16, 1, 1e-8, 1e-8, 0.75, 0.75);
  LightingState& st = b.state();
  // The light at the eye's position, the vertices behind it (z > 0; nothing clips
  // here): VP = (−x, 0, −z)/d → (0, 0, −1) as x/z → 0, so h = VP + (0,0,1) → 0.
  st.lights[0].position = {0, 0, 0, 1};
  st.front.shininess = st.back.shininess = 1;
  b.axis("|h|", AxisFrom::Given, true);
  b.focus(TermKind::Specular, 0);
  const dvec3 n = glm::normalize(dvec3(-0.6, 0, -0.8));  // facing the light in front of it
  {
    Placed p = b.at(1.0);
    p.normal_eye = n;
    p.axis = 0;
    p.label = "h=0 (specular unspecified: normalize(0))";
    b.add(p);
  }
  const double thetas[] = {1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 3e-2, 0.1, 0.3};
  for (double th : thetas) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px);
    Placed p;
    p.px = px;
    p.py = py;
    p.reference_limited = th < 2e-4;
    p.eye = {x, b.ey(py), x / std::tan(th)};
    p.normal_eye = n;
    const dvec3 v = f32(p.eye);
    p.axis = glm::length(glm::normalize(-v) + dvec3(0, 0, 1));
    p.label = "theta=" + sci(th);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("h = 0 exactly is unspecified; near it h = VP + (0,0,1) cancels in z but its lateral direction is well defined");
  c.notes_text.push_back("below |h| ~ 2e-4 the double reference itself loses ~1e-16/|h| (it forms h from rounded unit vectors): "
                         "those samples are marked reference-limited");
  return c;
}

/// Local viewer: the light on the eye ray beyond the vertex, VP = −VPe.
Case halfVectorZeroLocal() {
  Builder b("half-vector-zero-local", "degenerate",
            "Half vector zero, local viewer: the light on the eye ray beyond the vertex (VP = -VPe), and angles 1e-8 ... 0.1 from it",
            16, 1, 1e-2, 1e-2, 0.75, 0.75);
  LightingState& st = b.state();
  const double Lz = 1e8;  // the light at (0, 0, −Lz)
  st.lights[0].position = {0, 0, -Lz, 1};
  st.model.local_viewer = true;
  st.front.shininess = st.back.shininess = 1;
  b.axis("|h|", AxisFrom::Given, true);
  b.focus(TermKind::Specular, 0);
  const dvec3 n = glm::normalize(dvec3(-0.6, 0, -0.8));
  {
    Placed p = b.at(-Lz / 2);
    p.normal_eye = n;
    p.axis = 0;
    p.label = "h=0 (specular unspecified: normalize(0))";
    b.add(p);
  }
  const double thetas[] = {1e-8, 3e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1};
  for (double th : thetas) {
    auto [px, py] = b.nextPixel();
    const double x = b.ex(px);
    // Angle between VP and −VPe: θ = x(1/a + 1/(L − a)) for the vertex at depth a.
    const double q = x * Lz / th, disc = Lz * Lz - 4 * q;
    const double a = disc > 0 ? 2 * q / (Lz + std::sqrt(disc)) : Lz / 2;
    Placed p;
    p.px = px;
    p.py = py;
    p.reference_limited = th < 2e-4;
    p.eye = {x, b.ey(py), -a};
    p.normal_eye = n;
    const dvec3 v = f32(p.eye);
    const dvec3 vpe = glm::normalize(-v), vp = glm::normalize(dvec3(0, 0, -Lz) - v);
    p.axis = glm::length(vp + vpe);
    p.label = "theta=" + sci(th);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("below |h| ~ 2e-4 the double reference itself loses ~1e-16/|h| (it forms h from rounded unit vectors): "
                         "those samples are marked reference-limited");
  return c;
}

/// The light at the eye, vertices approaching it down to 1e-33, and exactly on it.
Case vertexAtLight() {
  Builder b("vertex-at-light", "degenerate",
            "A positional attenuated light and vertices at distances 1 ... 1e-33 from it (|VP|^2 flushes below ~1e-19), and exactly on it",
            16, 1, 1e-36, 1e-36, 0.75, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.constant_attenuation = 1;
  L.linear_attenuation = 0.5;
  L.quadratic_attenuation = 0.25;
  b.axis("d = |P - V|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  {
    Placed p = b.at(0.0);
    p.axis = 0;
    p.label = "d=0 (VP = 0/0: diffuse and specular unspecified)";
    b.add(p);
  }
  const double ds[] = {1, 1e-5, 1e-10, 1e-15, 1e-18, 1e-19, 3e-20, 1e-20, 1e-22, 1e-25, 1e-30, 1e-33};
  for (double d : ds) {
    Placed p = b.at(-d);
    p.axis = glm::length(dvec3(f32(p.eye.x), f32(p.eye.y), f32(p.eye.z)));
    p.label = "d=" + sci(d);
    b.add(p);
  }
  return b.finish();
}

Case spotDirectionZero() {
  Builder b("spot-direction-zero", "degenerate", "Zero spot direction with cutoff 45: the spot factor divides by zero everywhere",
            8, 1, 0.1, 0.1, 4.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 1, 1};
  L.spot_direction = {0, 0, 0};
  L.spot_cutoff = 45;
  L.spot_exponent = 1;
  b.axis("x", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 8; ++k) {
    Placed p = b.at(-1.0);
    p.axis = p.eye.x;
    p.label = "x=" + sci(p.eye.x);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("normalize(0) of the spot direction is unspecified: every term of the light is, too");
  notReplayable(c, "the scene loader refuses a zero spot direction with a cone (GL leaves the result undefined)");
  return c;
}

Case normalZero(bool normalize) {
  Builder b(normalize ? "normal-zero-normalize" : "normal-zero", "degenerate",
            normalize ? "Zero normals under GL_NORMALIZE (unspecified) next to ordinary ones"
                      : "Zero normals without GL_NORMALIZE: n.VP = 0, so only the ambient term remains (defined)",
            8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.normalize = normalize;
  st.lights[0].position = {0.3, 0.2, 1, 0};
  b.axis("|n|", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 12; ++k) {
    Placed p = b.at(-1.0);
    const bool zero = k % 2 == 0;
    p.normal_eye = zero ? dvec3(0) : glm::normalize(dvec3(0.1 * k, 0.05 * k, 1));
    p.axis = zero ? 0 : 1;
    p.label = zero ? "n=0" : "n unit";
    if (zero && normalize) {
      p.undefined = true;
      p.why = "normalize(0) divides by zero (unspecified)";
    }
    b.add(p);
  }
  Case c = b.finish();
  notReplayable(c, "mesh files refuse zero normals");
  return c;
}

// ---- magnitudes -----------------------------------------------------------------------------

const double kExps[] = {-30, -25, -20, -19.5, -19, -15, -10, -5, 0, 5, 10, 15, 18, 19, 19.25, 19.5, 20, 25, 30, 35, 38};

Case magnitudePosition() {
  Builder b("magnitude-position", "magnitudes",
            "Vertex positions from 1e-30 to 1e38 with the light at the eye and a local viewer: |V|^2 overflows above ~1.8e19 and flushes below ~1e-19",
            16, 2, 1e-33, 1e-33, 0.75, 0.75);
  LightingState& st = b.state();
  st.lights[0].position = {0, 0, 0, 1};
  st.model.local_viewer = true;
  b.axis("|V|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  for (double e : kExps) {
    Placed p = b.at(-std::pow(10.0, e));
    p.normal_eye = {0.6, 0, 0.8};
    p.axis = std::abs(f32(p.eye.z));
    p.label = "|V|=1e" + sci(e);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("the lighting depends only on directions here: the truth is the same at every magnitude");
  return c;
}

Case magnitudeNormal(bool normalize) {
  Builder b(normalize ? "magnitude-normal" : "magnitude-normal-unnormalized", "magnitudes",
            normalize ? "Normals of length 1e-40 (denormal components) to 1e38 under GL_NORMALIZE: |n|^2 overflows and flushes"
                      : "Normals of length 1e-30 to 1e30 without GL_NORMALIZE: the terms scale with |n| (legal, defined)",
            16, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.normalize = normalize;
  st.lights[0].position = {0, 0, 1, 0};
  st.front.shininess = st.back.shininess = normalize ? 8 : 1;
  b.axis("|n|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  std::vector<double> exps;
  if (normalize) exps = {-40, -38, -30, -20, -19.5, -19, -10, 0, 10, 19, 19.25, 19.5, 20, 30, 38};
  else exps = {-30, -20, -10, -5, 0, 5, 10, 20, 30};
  for (double e : exps) {
    Placed p = b.at(-1.0);
    p.normal_eye = std::pow(10.0, e) * dvec3(0.6, 0, 0.8);
    p.axis = glm::length(f32(p.normal_eye));
    p.label = "|n|=1e" + sci(e);
    b.add(p);
  }
  return b.finish();
}

/// Eight lights, one per magnitude of the light vector (directional or positional).
Case magnitudeLights(bool positional) {
  Builder b(positional ? "magnitude-light-position" : "magnitude-light-direction", "magnitudes",
            positional ? "Eight positional lights at distances 1 to 1e30 from the vertices: |P - V|^2 overflows above ~1.8e19"
                       : "Eight directional lights whose position vectors have lengths 1e-30 to 1e30: normalize(P) overflows and flushes",
            8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  const double exps_dir[] = {-30, -20, -19.5, 0, 19, 19.5, 20, 30};
  const double exps_pos[] = {0, 10, 18, 19, 19.25, 19.5, 20, 30};
  const double* exps = positional ? exps_pos : exps_dir;
  for (int k = 0; k < kMaxLights; ++k) {
    Light& L = st.lights[size_t(k)];
    L = st.lights[0];
    L.enabled = true;
    const double m = std::pow(10.0, exps[k]);
    L.position = positional ? dvec4(0.6 * m, 0, 0.8 * m - 1, 1) : dvec4(0.6 * m, 0, 0.8 * m, 0);
    L.ambient = {0, 0, 0, 1};  // ambient terms would not see the magnitude
    b.c().per_light_axis.push_back(positional ? glm::length(dvec3(f32(L.position)) - dvec3(0, 0, -1))
                                              : glm::length(dvec3(f32(L.position))));
  }
  b.axis("|P|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 12; ++k) {
    Placed p = b.at(-1.0);
    p.normal_eye = glm::normalize(dvec3(0.6 + 0.05 * k, 0.03 * k, 0.8));
    p.axis = k;
    p.label = "sample " + std::to_string(k);
    b.add(p);
  }
  return b.finish();
}

Case denormalComponents() {
  Builder b("denormal-components", "magnitudes",
            "Denormal components: normals (GL_NORMALIZE) and a directional light's position built from values below FLT_MIN",
            8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.normalize = true;
  st.lights[0].position = {0, 0, 1, 0};
  st.lights[1] = st.lights[0];
  st.lights[1].position = {1e-40, 0, 1e-40, 0};
  st.lights[1].ambient = {0, 0, 0, 1};
  b.axis("smallest |component|", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  const dvec3 ns[] = {{1e-40, 0, 1e-40}, {1e-40, 1e-40, 1e-40}, {3e-39, 0, 4e-39}, {0, 0, 1e-41}, {1e-40, 0, 1},
                      {0.6, 0, 0.8},     {1e-38, 0, 1e-38},     {2e-38, 0, 2e-38}, {1e-39, 0, 1e-39}, {0, 1e-45, 1e-45}};
  for (const dvec3& n : ns) {
    Placed p = b.at(-1.0);
    p.normal_eye = n;
    double m = kInf;
    for (int k = 0; k < 3; ++k)
      if (n[k] != 0) m = std::min(m, std::abs(f32(n[k])));
    p.axis = m;
    p.label = "n=(" + sci(n.x) + "," + sci(n.y) + "," + sci(n.z) + ")";
    b.add(p);
  }
  return b.finish();
}

// ---- attenuation -----------------------------------------------------------------------------

Case attenuationZero() {
  Builder b("attenuation-zero", "attenuation", "k0 = k1 = k2 = 0 (legal): the attenuation divides by zero everywhere", 8, 1, 0.1,
            0.1, 4.0, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 1, 1};
  L.constant_attenuation = L.linear_attenuation = L.quadratic_attenuation = 0;
  b.axis("x", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 8; ++k) {
    Placed p = b.at(-1.0);
    p.axis = p.eye.x;
    p.label = "x=" + sci(p.eye.x);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("1/(k0 + k1 d + k2 d^2) = 1/0: unspecified (GL 2.1 section 2.1.1), also for the light's ambient term");
  notReplayable(c, "the scene loader refuses k0 = k1 = k2 = 0 on a positional light (GL leaves the result undefined)");
  return c;
}

/// Lights with tiny, denormal or huge coefficients (one per light; plotted per light).
Case attenuationExtreme(int which) {
  const char* names[] = {"attenuation-tiny", "attenuation-denormal", "attenuation-huge"};
  const char* desc[] = {"Tiny coefficients: k0 = 1e-30, k1 = 1e-30, k2 = 1e-30 (normal floats): attenuations up to 1e30",
                        "Denormal coefficients: k0 = 1e-38 and 5e-39 (below FLT_MIN): attenuations of 1e38 and 2e38 (finite)",
                        "Huge coefficients: k0 = 1e30, k2 = 1e30, k1 = 1e38, k0 = k1 = 3e38 (the sum overflows)"};
  Builder b(names[which], "attenuation", desc[which], 8, 1, 1e-3, 1e-3);
  LightingState& st = b.state();
  struct K {
    double k0, k1, k2;
  };
  std::vector<K> ks;
  if (which == 0) ks = {{1e-30, 0, 0}, {0, 1e-30, 0}, {0, 0, 1e-30}};
  else if (which == 1) ks = {{1e-38, 0, 0}, {5e-39, 0, 0}};
  else ks = {{1e30, 0, 0}, {0, 0, 1e30}, {0, 1e38, 0}, {3e38, 3e38, 0}};
  for (size_t k = 0; k < ks.size(); ++k) {
    Light& L = st.lights[k];
    L = st.lights[0];
    L.enabled = true;
    L.position = {0.3 * double(k), 0.2, 0, 1};  // about 1 from the vertices
    L.ambient = {0, 0, 0, 1};
    L.specular = {0, 0, 0, 1};
    L.diffuse = {0.5, 0.25, 0.125, 1};
    L.constant_attenuation = ks[k].k0;
    L.linear_attenuation = ks[k].k1;
    L.quadratic_attenuation = ks[k].k2;
    b.c().per_light_axis.push_back(f32(std::max({ks[k].k0, ks[k].k1, ks[k].k2})));
  }
  b.axis("coefficient", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 8; ++k) {
    Placed p = b.at(-1.0);
    p.normal_eye = glm::normalize(dvec3(0.1 * k, 0.1, 1));
    p.axis = k;
    p.label = "sample " + std::to_string(k);
    b.add(p);
  }
  Case c = b.finish();
  if (which == 1)
    c.notes_text.push_back("1e-38 and 5e-39 are denormal floats: an evaluator that flushes them divides by zero (Inf) "
                           "where the truth is 1e38 or 2e38 (finite); in a term pass that Inf times the zeroed colour "
                           "is NaN");
  if (which == 2)
    c.notes_text.push_back("attenuations of 1e-30 ... 1e-39 scale the terms towards FLT_MIN: flushing them is within the floor");
  return c;
}

Case attenuationK2Overflow() {
  Builder b("attenuation-k2d2-overflow", "attenuation",
            "k2 = 1e-36 and vertices at d = 1e17 ... 1e22 from the light: k2 d^2 is moderate but d^2 overflows float above ~1.8e19",
            16, 1, 1e-33, 1e-33, 0.75, 0.75);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0, 0, 0, 1};
  L.constant_attenuation = 1;
  L.quadratic_attenuation = 1e-36;
  b.axis("d", AxisFrom::Given, true);
  b.focus(TermKind::Diffuse, 0);
  const double ds[] = {1e17, 1e18, 3e18, 1e19, 1.5e19, 1.8e19, 1.9e19, 2e19, 3e19, 1e20, 1e21, 1e22};
  for (double d : ds) {
    Placed p = b.at(-d);
    p.axis = f32(d);
    p.label = "d=" + sci(d);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("the truth is 1/(1 + 1e-36 d^2): 0.5 at 1e18, 1e-4 at 1e20; (k2 d) d stays finite, d^2 does not");
  return c;
}

// ---- transforms -----------------------------------------------------------------------------

std::vector<dvec3> spreadNormals(int n) {
  std::vector<dvec3> v;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPi * k / n;
    v.push_back(glm::normalize(dvec3(0.5 * std::cos(a), 0.5 * std::sin(a), 0.8)));
  }
  return v;
}

Case transformNonUniform() {
  Builder b("transform-nonuniform-scale", "transforms", "Non-uniform scale (4, 0.25, 1000) under GL_NORMALIZE: the normal matrix is diag(1/4, 4, 1/1000)",
            16, 1, 1e-3, 1e-3);
  b.setModelview(glm::scale(dmat4(1.0), dvec3(4, 0.25, 1000)));
  LightingState& st = b.state();
  st.normalize = true;
  st.lights[0].position = {0.3, 0.2, 1, 0};
  b.axis("sample", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  int k = 0;
  for (const dvec3& n : spreadNormals(12)) {
    Placed p = b.at(-1.0 - 0.1 * k);
    p.normal_eye = n;
    p.axis = k++;
    p.label = "sample " + std::to_string(p.axis);
    b.add(p);
  }
  return b.finish();
}

/// Modelview rows (1,0,0), (0,1,0), (a, b, c): det = c. Nearly singular with c = 2^-10
/// and a = b = 64 (condition ~4e6), singular with c = 0.
Case transformSingular(bool singular) {
  Builder b(singular ? "transform-singular" : "transform-nearly-singular", "transforms",
            singular ? "Singular modelview (depth row (64, 64, 0)): the normal matrix M^-1 does not exist"
                     : "Nearly singular modelview (depth row (64, 64, 2^-10), condition ~4e6): the normal matrix amplifies rounding",
            16, 1, 1e-3, 1e-3);
  dmat4 M(1.0);
  M[0][2] = 64;  // column 0, row 2
  M[1][2] = 64;
  M[2][2] = singular ? 0.0 : 0x1p-10;
  M[3][2] = -1;  // translation in depth
  b.setModelview(M);
  LightingState& st = b.state();
  st.normalize = true;
  st.lights[0].position = {0.3, 0.2, 1, 0};
  b.axis("eye normal x", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 12; ++k) {
    Placed p = b.at(-1.0);
    if (singular) p.eye.z = 64 * (p.eye.x + p.eye.y) - 1;  // what the singular matrix gives
    const double nx = 0.05 + 0.08 * k;
    p.normal_eye = glm::normalize(dvec3(nx, 0.1, 1));
    p.axis = p.normal_eye.x;
    p.label = "n.x=" + sci(p.normal_eye.x);
    b.add(p);
  }
  Case c = b.finish();
  if (singular) {
    c.notes_text.push_back("a singular modelview leaves the normal transform undefined (GL 2.1 section 2.11.3); Mesa falls "
                           "back to the identity inverse, the GLSL path gets Inf/NaN uniforms");
    notReplayable(c, "the reference rasterizer inverts the modelview to place the tiny triangles");
  } else {
    c.notes_text.push_back("the eye normal n_obj M^-1 cancels: (n.x + 64 n.z) - 64 n.z; one ULP of n_obj moves it by ~1e-5");
  }
  return c;
}

Case transformHugeTranslation() {
  Builder b("transform-huge-translation", "transforms",
            "Modelview translation 2^26 in depth with the light 1 away from the object (both in object space): float positions are multiples of 8",
            16, 1, 0.05, 0.05, 0.75, 0.75);
  const double T = -0x1p26;
  b.setModelview(glm::translate(dmat4(1.0), dvec3(0, 0, T)));
  LightingState& st = b.state();
  st.eyeFromLight = glm::translate(dmat4(1.0), dvec3(0, 0, T));  // glLight under the same modelview
  Light& L = st.lights[0];
  L.position = {0, 0, 2, 1};
  L.constant_attenuation = 0;
  L.quadratic_attenuation = 1;
  b.axis("object z", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  const double zs[] = {-1, -0.75, -0.5, -0.3, -0.1, 0, 0.1, 0.3, 0.5, 0.75, 1, 1.25, 1.5};
  for (double z : zs) {
    Placed p = b.at(T + z);
    p.axis = z;
    p.label = "z_obj=" + sci(z);
    b.add(p);
  }
  Case c = b.finish();
  c.notes_text.push_back("double holds the object-space offsets exactly (2^26 + z needs < 53 bits): the reference is exact, "
                         "float keeps multiples of 8 and loses the geometry");
  return c;
}

// ---- colours ---------------------------------------------------------------------------------

Case colors(int which) {
  const char* names[] = {"colors-negative", "colors-above-one", "colors-huge"};
  const char* desc[] = {"Negative light and material colours (legal): negative terms, the clamped sum stays in [0,1]",
                        "Colours above 1 (legal): terms above 1, clamped only after lighting",
                        "Huge colours: 1e30 x 1e-30 = 1, 1e30 x 1e30 overflows to Inf (expected), and 0 x (1e30 x 1e30) must stay 0"};
  Builder b(names[which], "colours", desc[which], 8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  Light& L = st.lights[0];
  L.position = {0.3, 0.2, 1, 0};
  if (which == 0) {
    L.ambient = {-0.2, 0.1, 0, 1};
    L.diffuse = {-0.5, 0.25, 1, 1};
    L.specular = {0.5, -0.5, 1, 1};
    st.front.diffuse = {1, -1, 0.5, 1};
    st.front.emission = {-0.1, 0.2, 0.05, 1};
  } else if (which == 1) {
    L.ambient = {2, 1.5, 1, 1};
    L.diffuse = {4, 3, 2, 1};
    L.specular = {8, 4, 2, 1};
    st.front.ambient = {2, 2, 2, 1};
    st.front.diffuse = {1.5, 2, 3, 1};
  } else {
    st.front.ambient = {1e30, 1e30, 1e30, 1};
    st.front.diffuse = {1e-30, 1e-30, 1e-30, 1};
    st.front.specular = {1e30, 1e30, 1e30, 1};
    L.ambient = {1e-30, 2e-30, 3e-30, 1};
    L.diffuse = {1e30, 2e30, 3e30, 1};
    L.specular = {1e30, 1, 1e-30, 1};
  }
  st.back = st.front;
  b.axis("n.VP", AxisFrom::NdotVP, false);
  b.focus(TermKind::Sum, -1);
  for (int k = 0; k < 12; ++k) {
    Placed p = b.at(-1.0);
    // Half the samples face away from the light: f_i = 0 and n.VP < 0.
    p.normal_eye = k < 6 ? glm::normalize(dvec3(0.1 * k, 0.1, 1)) : glm::normalize(dvec3(-0.3, -0.2, -1 + 0.1 * (k - 6)));
    p.label = k < 6 ? "facing" : "away";
    b.add(p);
  }
  Case c = b.finish();
  c.color_rule = true;
  c.notes_text.push_back("GL 2.1: colours are unrestricted and clamped after lighting; clamping inputs first is a deviation");
  if (which == 2)
    c.notes_text.push_back("precomputing light x material products (Mesa's LIGHTPROD) gives 1e30 x 1e30 = Inf, then Inf x 0 = NaN "
                           "where the truth is 0");
  return c;
}

// ---- NaN and Inf -------------------------------------------------------------------------------

Case nanInputs() {
  Builder b("nan-inf-inputs", "non-finite",
            "NaN and Inf in per-vertex inputs (normal, colour under colour material) next to clean samples: containment",
            8, 2, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.lights[0].position = {0.3, 0.2, 1, 0};
  st.color_material.enabled = true;
  st.color_material.mode = ColorMaterialMode::Diffuse;
  b.axis("sample", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 0);
  for (int k = 0; k < 12; ++k) {
    Placed p = b.at(-1.0);
    p.normal_eye = glm::normalize(dvec3(0.1 * k, 0.05, 1));
    p.color = {0.9, 0.6, 0.3, 1};
    p.axis = k;
    p.label = "clean";
    switch (k % 4) {
      case 1:
        p.normal_eye = {kNaN, 0, 1};
        p.label = "normal NaN";
        break;
      case 2:
        p.color = {kNaN, 0.5, 0.5, 1};
        p.label = "colour NaN";
        break;
      case 3:
        p.normal_eye = {kInf, 0, 1};
        p.label = "normal Inf";
        break;
      default: break;
    }
    if (k % 4 != 0) {
      p.undefined = true;
      p.why = "a non-finite input (GL 2.1 section 2.1.1: unspecified, but must not interrupt GL)";
    }
    b.add(p);
  }
  Case c = b.finish();
  notReplayable(c, "the scene format takes finite floats only");
  c.notes_text.push_back("the clean samples must stay correct: NaN must not leak into neighbouring vertices");
  return c;
}

Case infLight() {
  Builder b("inf-light", "non-finite", "An Inf component in one light's position and a clean second light: the clean light's terms are defined",
            8, 1, 1e-3, 1e-3);
  LightingState& st = b.state();
  st.lights[0].position = {kInf, 0, 1, 0};
  st.lights[1] = st.lights[0];
  st.lights[1].position = {0.3, 0.2, 1, 0};
  b.axis("sample", AxisFrom::Given, false);
  b.focus(TermKind::Diffuse, 1);
  for (int k = 0; k < 8; ++k) {
    Placed p = b.at(-1.0);
    p.normal_eye = glm::normalize(dvec3(0.1 * k, 0.05, 1));
    p.axis = k;
    p.label = "sample " + std::to_string(k);
    b.add(p);
  }
  Case c = b.finish();
  notReplayable(c, "the scene format takes finite floats only");
  c.undefined_lights = {0};
  c.undefined_lights_reason = "light 0 has an Inf position component (GL 2.1 section 2.1.1: unspecified)";
  return c;
}

}  // namespace

std::vector<Case> catalogue() {
  std::vector<Case> v;
  v.push_back(shininessZero(false));
  v.push_back(shininessZero(true));
  v.push_back(shininess(1e-3, "shininess-1e-3"));
  v.push_back(shininess(1, "shininess-1"));
  v.push_back(shininess(64, "shininess-64"));
  v.push_back(shininess(128, "shininess-128"));
  v.push_back(spotCone("spot-exponent-128-cone-edge", 10, 128,
                       "Spot exponent 128, cutoff 10: cosines cos(cutoff) +- 1e-2 ... 1e-8 and on the edge (factor 0.141 inside, 0 outside)"));
  v.push_back(stepNdotVP());
  v.push_back(spotCone("step-spot-cutoff-30", 30, 2,
                       "Spot cutoff 30, exponent 2: cosines straddling cos(cutoff) at 1e-2 ... 1e-8 and on the edge (factor 0.75 inside)"));
  v.push_back(spotCutoff0());
  v.push_back(spotCutoff90());
  v.push_back(spotCutoff180());
  v.push_back(spotConeEdge());
  v.push_back(halfVectorZeroInfinite());
  v.push_back(halfVectorZeroLocal());
  v.push_back(vertexAtLight());
  v.push_back(spotDirectionZero());
  v.push_back(normalZero(false));
  v.push_back(normalZero(true));
  v.push_back(magnitudePosition());
  v.push_back(magnitudeLights(false));
  v.push_back(magnitudeLights(true));
  v.push_back(magnitudeNormal(true));
  v.push_back(magnitudeNormal(false));
  v.push_back(denormalComponents());
  v.push_back(attenuationZero());
  v.push_back(attenuationExtreme(0));
  v.push_back(attenuationExtreme(1));
  v.push_back(attenuationExtreme(2));
  v.push_back(attenuationK2Overflow());
  v.push_back(transformNonUniform());
  v.push_back(transformSingular(false));
  v.push_back(transformSingular(true));
  v.push_back(transformHugeTranslation());
  v.push_back(colors(0));
  v.push_back(colors(1));
  v.push_back(colors(2));
  v.push_back(nanInputs());
  v.push_back(infLight());
  return v;
}

}  // namespace glp::stability
