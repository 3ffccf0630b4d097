// Real legacy GL lighting through Mesa against values worked out by hand.
//
// The scenes use an orthographic projection with eye space = window space
// (ortho(0, w, 0, h, -1, 1)) and identity modelviews, so a sample at pixel (x, y)
// sits at (x + 0.75, y + 0.75, 0) and its tiny triangle's corners are placed directly.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "gl/backend_fixed.hpp"
#include "reference/evaluate_samples.hpp"
#include "core/errors.hpp"

namespace glp {
namespace {

constexpr int kW = 8, kH = 4;

struct HandSample {
  int x, y;
  glm::vec3 normal;
  bool front;
};

SampleSet makeSamples(const std::vector<HandSample>& hs) {
  SampleSet s;
  s.width = kW;
  s.height = kH;
  s.resize(hs.size());
  for (size_t i = 0; i < hs.size(); ++i) {
    const float x = float(hs[i].x), y = float(hs[i].y);
    s.px[i] = hs[i].x;
    s.py[i] = hs[i].y;
    const float pos[3] = {x + kSampleOffset, y + kSampleOffset, 0};
    const float a[3] = {x + kSampleOffset, y + kCornerNear, 0};
    const float b[3] = {x + kCornerNear, y + kSampleOffset, 0};
    for (int k = 0; k < 3; ++k) {
      s.pos_obj[k][i] = pos[k];
      s.tri_a_obj[k][i] = a[k];
      s.tri_b_obj[k][i] = b[k];
      s.nrm_obj[k][i] = hs[i].normal[k];
    }
    for (int k = 0; k < 4; ++k) s.color[k][i] = 1.0f;
    s.front_facing[i] = hs[i].front ? 1 : 0;
  }
  return s;
}

/// Everything black except what each test turns on; one white directional light
/// from +z (towards the viewer), so n·L = n.z.
Scene makeScene() {
  Scene sc;
  sc.name = "hand";
  sc.width = kW;
  sc.height = kH;
  sc.clipFromEye = glm::ortho(0.0, double(kW), 0.0, double(kH), -1.0, 1.0);
  LightingState& st = sc.state;
  st.model.ambient = {0, 0, 0, 1};
  st.front = Material{{0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, 0};
  st.back = st.front;
  Light& L = st.lights[0];
  L.enabled = true;
  L.diffuse = {1, 1, 1, 1};
  L.position = {0, 0, 1, 0};
  return sc;
}

const char* const kBackends[] = {"ff-osmesa-llvmpipe", "ff-osmesa-softpipe", "ff-egl-llvmpipe",
                                 "ff-egl-softpipe"};

class FixedFunction : public testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    for (auto& b : makeFixedFunctionBackends())
      if (b->id() == GetParam()) backend_.reset(static_cast<FixedFunctionBackend*>(b.release()));
    if (!backend_) GTEST_SKIP() << GetParam() << " is not compiled into this build";
    if (auto why = backend_->unavailableReason()) GTEST_SKIP() << GetParam() << " unavailable: " << *why;
  }
  std::unique_ptr<FixedFunctionBackend> backend_;
};

/// Expects pass `p` of `out` to hold `want` (RGBA) at sample `i`, within 1e-5.
void expectRgba(const RenderOutput& out, size_t p, size_t i, const glm::dvec4& want, const char* what) {
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(out.passes[p][i * 4 + size_t(k)], want[k], 1e-5) << what << ": sample " << i << " channel " << k;
}

TEST_P(FixedFunction, DirectionalDiffuseMatchesHand) {
  Scene sc = makeScene();
  sc.state.front.diffuse = {0.2, 0.5, 1.0, 0.75};
  const std::vector<HandSample> hs = {{0, 0, {0, 0, 1}, true},
                                      {3, 1, {0.6f, 0, 0.8f}, true},
                                      {5, 2, {0.8f, 0, 0.6f}, true},
                                      {7, 3, {0, 0.28f, 0.96f}, true}};
  const SampleSet s = makeSamples(hs);
  const std::vector<Pass> passes = makePasses(sc.state);
  ASSERT_EQ(passes.size(), 2u);
  ASSERT_EQ(passes[0].term.label(), "light0.diffuse");
  const RenderOutput out = backend_->render(sc, s, passes);
  ASSERT_EQ(out.passes.size(), 2u);
  ASSERT_EQ(out.passes[0].size(), 4 * hs.size());
  for (size_t i = 0; i < hs.size(); ++i) {
    // n·L = n.z (light from +z, unit normals); diffuse = (n·L) d_cm d_cli, alpha = d_cm alpha.
    const double ndl = double(hs[i].normal.z);
    const glm::dvec4 want(ndl * 0.2, ndl * 0.5, ndl * 1.0, 0.75);
    expectRgba(out, 0, i, want, "diffuse");
    expectRgba(out, 1, i, want, "sum");  // nothing else lights it, all below 1
  }
  EXPECT_NE(out.renderer.find(std::string(GetParam()).substr(std::string(GetParam()).rfind('-') + 1)),
            std::string::npos)
      << out.renderer;
  EXPECT_FALSE(out.version.empty());
}

// Emission (3, -2, 0.123456): the unclamped emission pass keeps 3 and -2 and
// resolves 0.123456 to float precision, far below an 8-bit step (0.0039); the
// clamping Sum pass gives (1, 0, 0.123456).
TEST_P(FixedFunction, TermPassesAreUnclampedAndFloatPrecise) {
  Scene sc = makeScene();
  sc.state.lights[0].enabled = false;
  sc.state.front.emission = {3.0, -2.0, 0.123456, 1};
  sc.state.front.diffuse = {0, 0, 0, 0.5};
  const SampleSet s = makeSamples({{2, 1, {0, 0, 1}, true}});
  const std::vector<Pass> passes = makePasses(sc.state);
  ASSERT_EQ(passes.size(), 2u);
  ASSERT_EQ(passes[0].term.label(), "emission");
  ASSERT_TRUE(passes[1].clamp);
  const RenderOutput out = backend_->render(sc, s, passes);
  EXPECT_NEAR(out.passes[0][0], 3.0, 1e-6);
  EXPECT_NEAR(out.passes[0][1], -2.0, 1e-6);
  EXPECT_NEAR(out.passes[0][2], 0.123456, 1e-6);
  EXPECT_NEAR(out.passes[0][3], 0.5, 1e-6);
  expectRgba(out, 1, 0, {1.0, 0.0, 0.123456, 0.5}, "clamped sum");
}

// Two-sided lighting: the back-facing sample is lit with the back material and the
// reversed normal; without two-sided lighting it takes the front material with its
// own normal, which faces away from the light (n·L = -1 → no diffuse).
TEST_P(FixedFunction, TwoSidedUsesBackMaterial) {
  Scene sc = makeScene();
  sc.state.front.diffuse = {1.0, 0.0, 0.0, 1};
  sc.state.back.diffuse = {0.0, 0.5, 0.25, 1};
  sc.state.model.two_side = true;
  const SampleSet s = makeSamples({{1, 1, {0, 0, 1}, true}, {4, 2, {0, 0, -1}, false}});
  const RenderOutput two = backend_->render(sc, s, makePasses(sc.state));
  expectRgba(two, 0, 0, {1.0, 0.0, 0.0, 1}, "front-facing, two-sided");
  expectRgba(two, 0, 1, {0.0, 0.5, 0.25, 1}, "back-facing, two-sided");

  sc.state.model.two_side = false;
  const RenderOutput one = backend_->render(sc, s, makePasses(sc.state));
  expectRgba(one, 0, 0, {1.0, 0.0, 0.0, 1}, "front-facing, one-sided");
  expectRgba(one, 0, 1, {0.0, 0.0, 0.0, 1}, "back-facing, one-sided");
}

// A spot cutoff of 100° is outside [0,90] ∪ {180}: GL_INVALID_VALUE, reported with
// the call site.
TEST_P(FixedFunction, GlErrorIsBackendError) {
  Scene sc = makeScene();
  sc.state.front.diffuse = {1, 1, 1, 1};
  sc.state.lights[0].spot_cutoff = 100;
  const SampleSet s = makeSamples({{0, 0, {0, 0, 1}, true}});
  try {
    backend_->render(sc, s, makePasses(sc.state));
    FAIL() << "no exception";
  } catch (const BackendError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("GL_INVALID_VALUE"), std::string::npos) << m;
    EXPECT_NE(m.find("lighting state setup of pass 0"), std::string::npos) << m;
  }
}

// A rasterized sphere in perspective under a full state (positional attenuated spot
// light, directional light, local viewer, two-sided; single and separate specular
// colour, so the clamped Sum checks both the vertex and the fragment clamp) against the
// double reference, term by term. Bound: GL 2.1 §2.1.1 asks for about 1 part in 1e5;
// the specular power x^s amplifies a relative error in x by s (condition number), so
// the specular terms get 1e-5 * (1 + s) and the others 1e-5, relative to max(1, |ref|).
TEST_P(FixedFunction, SphereMatchesReferenceTermByTerm) {
  for (const bool separate : {false, true}) {
  SCOPED_TRACE(separate ? "GL_SEPARATE_SPECULAR_COLOR" : "GL_SINGLE_COLOR");
  Scene sc = makeScene();
  sc.width = 48;
  sc.height = 40;
  sc.clipFromEye = glm::perspective(glm::radians(40.0), 48.0 / 40.0, 1.0, 10.0);
  sc.eyeFromObject = glm::translate(glm::dmat4(1), glm::dvec3(0.1, -0.05, -4.0));
  LightingState& st = sc.state;
  st.model = {{0.1, 0.1, 0.12, 1}, true, true, separate};
  st.front = Material{{0.3, 0.2, 0.1, 1}, {0.2, 0.4, 0.7, 0.8}, {0.9, 0.9, 0.8, 1}, {0.05, 0, 0, 1}, 20};
  st.back = Material{{0.1, 0.3, 0.1, 1}, {0.6, 0.2, 0.1, 1}, {0.5, 0.5, 0.5, 1}, {0, 0, 0.02, 1}, 7};
  Light& L0 = st.lights[0];
  L0 = Light{true, {0.2, 0.2, 0.2, 1}, {1, 0.9, 0.8, 1}, {1, 1, 1, 1}, {1.5, 2, -1, 1}, {-0.4, -0.5, -0.6},
             3, 60, 0.8, 0.1, 0.02};
  Light& L1 = st.lights[1];
  L1 = Light{true, {0.05, 0.05, 0.05, 1}, {0.3, 0.3, 0.5, 1}, {0.4, 0.4, 0.4, 1}, {-1, 0.5, 1, 0}, {0, 0, -1},
             0, 180, 1, 0, 0};
  const SampleSet s = rasterizeSamples(makeSphere(16), sc.eyeFromObject, sc.clipFromEye, sc.width, sc.height);
  ASSERT_GT(s.size(), 300u);
  const std::vector<Pass> passes = makePasses(st);
  const auto ref = ref::evaluateSamples<double>(st, sc.eyeFromObject, s);
  ASSERT_EQ(ref.terms.size(), passes.size());
  const RenderOutput out = backend_->render(sc, s, passes);
  for (size_t p = 0; p < passes.size(); ++p) {
    ASSERT_EQ(ref.terms[p], passes[p].term);
    const bool spec = passes[p].term.kind == TermKind::Specular || passes[p].term.kind == TermKind::Sum;
    const double bound = 1e-5 * (spec ? 1 + st.front.shininess : 1);
    double worst = 0;
    for (size_t i = 0; i < 4 * s.size(); ++i) {
      const double r = ref.values[p][i];
      worst = std::max(worst, std::abs(double(out.passes[p][i]) - r) / std::max(1.0, std::abs(r)));
    }
    EXPECT_LE(worst, bound) << passes[p].term.label() << " max difference " << worst << ", threshold " << bound;
    RecordProperty((separate ? "separate." : "single.") + passes[p].term.label(), std::to_string(worst));
  }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, FixedFunction, testing::ValuesIn(kBackends),
                         [](const testing::TestParamInfo<const char*>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(FixedFunctionStatic, PhongSpecularIsNotApplicable) {
  FixedFunctionBackend b(FixedFunctionBackend::Platform::Osmesa, "llvmpipe");
  Scene sc = makeScene();
  sc.state.front.specular = {1, 1, 1, 1};
  sc.state.lights[0].specular = {1, 1, 1, 1};
  EXPECT_FALSE(b.notApplicable(sc).has_value());
  sc.state.specular_model = SpecularModel::Phong;
  ASSERT_TRUE(b.notApplicable(sc).has_value());
  EXPECT_NE(b.notApplicable(sc)->find("Phong"), std::string::npos);
  // Without any specular term the model does not matter.
  sc.state.front.specular = {0, 0, 0, 1};
  EXPECT_FALSE(b.notApplicable(sc).has_value());
}

TEST(FixedFunctionStatic, Ids) {
  std::vector<std::string> ids;
  for (auto& b : makeFixedFunctionBackends()) ids.push_back(b->id());
#if defined(GLP_HAVE_OSMESA) && defined(GLP_HAVE_EGL)
  EXPECT_EQ(ids, (std::vector<std::string>{"ff-osmesa-llvmpipe", "ff-osmesa-softpipe", "ff-egl-llvmpipe",
                                           "ff-egl-softpipe"}));
#endif
}

}  // namespace
}  // namespace glp
