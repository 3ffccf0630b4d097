// What the stability catalogue's cases share: the float rounding of inputs, the base
// state, and the Builder that places samples (stability.hpp has the model).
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
#pragma once
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tools/stability/stability.hpp"

namespace glp::stability::hazards {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline double f32(double x) { return double(float(x)); }
inline dvec4 f32(const dvec4& v) { return {f32(v.x), f32(v.y), f32(v.z), f32(v.w)}; }
inline dvec3 f32(const dvec3& v) { return {f32(v.x), f32(v.y), f32(v.z)}; }
inline dmat4 f32(const dmat4& m) {
  dmat4 r;
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 4; ++k) r[c][k] = f32(m[c][k]);
  return r;
}

/// Every value GL receives as a float, rounded to float (as the scene loader does).
void roundToFloat(LightingState& s);

/// One light (light 0), lights in eye space, no scene ambient, distinct colours per
/// channel so that channel mix-ups show.
LightingState baseState();

/// %.3g: the numbers in sample labels and descriptions.
std::string sci(double v);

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

void notReplayable(Case& c, const std::string& why);

/// The unit vector at `deg` degrees from +x towards +z.
dvec3 unitXZ(double deg);

/// Normal (sqrt(1 − t²), 0, t): n·(0,0,1) = t exactly (t is a float).
dvec3 normalWithZ(double t);

// ---- the cases, by topic (the order of the catalogue is catalogue()'s) --------------------

// catalogue_shininess_spot.cpp: exponents, spot cones and steps.
Case shininessZero(bool attenuated);
Case shininess(double s, const std::string& name);
Case spotCone(const std::string& name, double cutoff_deg, double exponent, const std::string& description);
Case stepNdotVP();
Case spotCutoff0();
Case spotCutoff90();
Case spotCutoff180();
Case spotConeEdge();

// catalogue_vectors.cpp: degenerate vectors (half vector, vertex at the light, zeros).
Case halfVectorZeroInfinite();
Case halfVectorZeroLocal();
Case vertexAtLight();
Case spotDirectionZero();
Case normalZero(bool normalize);

// catalogue_magnitude.cpp: magnitudes, denormals and attenuation.
Case magnitudePosition();
Case magnitudeNormal(bool normalize);
Case magnitudeLights(bool positional);
Case denormalComponents();
Case attenuationZero();
Case attenuationExtreme(int which);
Case attenuationK2Overflow();

// catalogue_transform_colour.cpp: transforms, colours, NaN and Inf.
Case transformNonUniform();
Case transformSingular(bool singular);
Case transformHugeTranslation();
Case colors(int which);
Case nanInputs();
Case infLight();

// catalogue_transform_colour.cpp: the conversions of integer and 16.16 vertex arrays.
Case byteNormalExtremes();
Case fixedNormalOverflow();

}  // namespace glp::stability::hazards
