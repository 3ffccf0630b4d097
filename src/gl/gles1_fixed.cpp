#include "gl/gles1_fixed.hpp"

#include <cmath>
#include <cstdio>

namespace glp::gl {
namespace {

constexpr double kMin = -2147483648.0, kMax = 2147483647.0;

/// round-to-nearest of v · 65536, a tie away from zero. v · 65536 is exact in double for
/// every float v (a change of exponent), so this rounds once.
double scaled(double v) { return std::round(v * kFixedOne); }

std::string numberText(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// Calls f(name, value&) for every value of `state` the fixed evaluators send as GLfixed;
/// `all_lights`: also the disabled lights (converting them is harmless; checking them is not
/// needed, they are not sent).
template <class State, class F> void forEachStateValue(State& s, bool all_lights, F&& f) {
  static const char* const kRgba[] = {"r", "g", "b", "a"};
  static const char* const kXyzw[] = {"x", "y", "z", "w"};
  auto vec = [&](const std::string& what, auto& v, int n, const char* const* names) {
    for (int i = 0; i < n; ++i) f(what + " " + names[i], v[i]);
  };
  for (int i = 0; i < kMaxLights; ++i) {
    auto& L = s.lights[size_t(i)];
    if (!L.enabled && !all_lights) continue;
    const std::string l = "light " + std::to_string(i) + " ";
    vec(l + "GL_AMBIENT", L.ambient, 4, kRgba);
    vec(l + "GL_DIFFUSE", L.diffuse, 4, kRgba);
    vec(l + "GL_SPECULAR", L.specular, 4, kRgba);
    vec(l + "GL_POSITION", L.position, 4, kXyzw);
    vec(l + "GL_SPOT_DIRECTION", L.spot_direction, 3, kXyzw);
    f(l + "GL_SPOT_EXPONENT", L.spot_exponent);
    f(l + "GL_SPOT_CUTOFF", L.spot_cutoff);
    f(l + "GL_CONSTANT_ATTENUATION", L.constant_attenuation);
    f(l + "GL_LINEAR_ATTENUATION", L.linear_attenuation);
    f(l + "GL_QUADRATIC_ATTENUATION", L.quadratic_attenuation);
  }
  for (int face = 0; face < 2; ++face) {
    auto& m = face == 0 ? s.front : s.back;
    const std::string w = face == 0 ? "front material " : "back material ";
    vec(w + "GL_AMBIENT", m.ambient, 4, kRgba);
    vec(w + "GL_DIFFUSE", m.diffuse, 4, kRgba);
    vec(w + "GL_SPECULAR", m.specular, 4, kRgba);
    vec(w + "GL_EMISSION", m.emission, 4, kRgba);
    f(w + "GL_SHININESS", m.shininess);
  }
  vec("GL_LIGHT_MODEL_AMBIENT", s.model.ambient, 4, kRgba);
}

template <class M, class F> void forEachMatrixValue(const std::string& name, M& m, F&& f) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) f(name + " [" + std::to_string(c) + "][" + std::to_string(r) + "]", m[c][r]);
}

/// Every float array of the samples the fixed evaluators send as GL_FIXED: positions,
/// corners, and normals and colours unless the scene gives them in an integer type (then
/// they go to GL in that type, SampleSet::nrm_int / color_int).
template <class F> void forEachSampleArray(SampleSet& s, F&& f) {
  const bool int_normals = !s.nrm_int[0].empty(), int_colors = !s.color_int[0].empty();
  for (int k = 0; k < 3; ++k) {
    f("vertex position", s.pos_obj[size_t(k)]);
    f("vertex position", s.tri_a_obj[size_t(k)]);
    f("vertex position", s.tri_b_obj[size_t(k)]);
    if (!int_normals) f("normal", s.nrm_obj[size_t(k)]);
  }
  if (!int_colors)
    for (int k = 0; k < 4; ++k) f("vertex colour", s.color[size_t(k)]);
}

}  // namespace

bool fitsFixed(double v) {
  if (std::isnan(v)) return false;
  const double k = scaled(v);
  return k >= kMin && k <= kMax;
}

int32_t toFixed(double v) {
  if (std::isnan(v)) return 0;
  const double k = scaled(v);
  if (k <= kMin) return INT32_MIN;
  if (k >= kMax) return INT32_MAX;
  return int32_t(k);
}

double fromFixed(int32_t k) { return double(float(double(k) / kFixedOne)); }

double throughFixed(double v) { return fromFixed(toFixed(v)); }

std::optional<std::string> fixedRangeProblem(const Scene& scene, const SampleSet* samples) {
  std::optional<std::string> problem;
  auto check = [&](const std::string& what, double v) {
    if (!problem && !fitsFixed(v))
      problem = what + " = " + numberText(v) + " (a 16.16 GLfixed holds [-32768, 32768))";
  };
  forEachStateValue(scene.state, false, check);
  forEachMatrixValue("the projection matrix", scene.clipFromEye, check);
  forEachMatrixValue("the modelview at glLight time", scene.state.eyeFromLight, check);
  forEachMatrixValue("the modelview at draw time", scene.eyeFromObject, check);
  if (samples && !problem) {
    forEachSampleArray(const_cast<SampleSet&>(*samples), [&](const char* what, const std::vector<float>& a) {
      for (float v : a)
        if (!problem && !fitsFixed(v)) {
          check(std::string("a sample's ") + what, v);
          return;
        }
    });
  }
  return problem;
}

void convertToFixed(LightingState& state) {
  forEachStateValue(state, true, [](const std::string&, double& v) { v = throughFixed(v); });
  forEachMatrixValue("", state.eyeFromLight, [](const std::string&, double& v) { v = throughFixed(v); });
}

void convertToFixed(Scene& scene, SampleSet& samples) {
  convertToFixed(scene.state);
  auto one = [](const std::string&, double& v) { v = throughFixed(v); };
  forEachMatrixValue("", scene.clipFromEye, one);
  forEachMatrixValue("", scene.eyeFromObject, one);
  forEachSampleArray(samples, [](const char*, std::vector<float>& a) {
    for (float& v : a) v = float(throughFixed(v));
  });
}

}  // namespace glp::gl
