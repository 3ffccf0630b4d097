// The stability catalogue (stability_catalogue.cpp, catalogue_*.cpp): well-formed cases
// whose samples sit on their pixels and exactly on their hazards.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tools/stability/stability.hpp"
#include "tools/stability/stability_test_util.hpp"

namespace glp::stability {
namespace {

using namespace test_util;

TEST(StabilityCatalogue, HasAtLeastThirtyWellFormedCases) {
  ASSERT_GE(cat().size(), 30u);
  std::set<std::string> names, groups;
  for (const Case& c : cat()) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate " << c.name;
    groups.insert(c.group);
    ASSERT_GT(c.samples.size(), 0u) << c.name;
    ASSERT_EQ(c.notes.size(), c.samples.size()) << c.name;
    EXPECT_FALSE(c.axis.empty()) << c.name;
    std::set<std::pair<int, int>> px;
    for (size_t i = 0; i < c.samples.size(); ++i) {
      EXPECT_TRUE(px.insert({c.samples.px[i], c.samples.py[i]}).second) << c.name << " pixel reused";
      EXPECT_GE(c.samples.px[i], 0);
      EXPECT_LT(c.samples.px[i], c.scene.width);
      EXPECT_LT(c.samples.py[i], c.scene.height);
    }
    EXPECT_EQ(c.replayable, !c.scene_file.empty()) << c.name;
    if (!c.replayable) {
      EXPECT_FALSE(c.not_replayable_reason.empty()) << c.name;
    }
  }
  for (const char* g : {"exponents", "steps", "degenerate", "magnitudes", "attenuation", "transforms", "colours", "non-finite"})
    EXPECT_TRUE(groups.count(g)) << g;
}

// The tiny triangles land on their pixels: the projection maps each sample point to
// (px + 0.75, py + 0.75) and keeps clip z inside [-1, 1].
TEST(StabilityCatalogue, SamplesProjectOntoTheirPixels) {
  for (const Case& c : cat()) {
    const glm::mat4 mvp = glm::mat4(c.scene.clipFromEye) * glm::mat4(c.scene.eyeFromObject);  // float, as GL
    for (size_t i = 0; i < c.samples.size(); ++i) {
      const glm::vec4 p(c.samples.pos_obj[0][i], c.samples.pos_obj[1][i], c.samples.pos_obj[2][i], 1);
      if (!std::isfinite(p.z)) continue;
      const glm::vec4 clip = mvp * p;
      const double wx = (clip.x / clip.w + 1) * 0.5 * c.scene.width, wy = (clip.y / clip.w + 1) * 0.5 * c.scene.height;
      EXPECT_NEAR(wx, c.samples.px[i] + 0.75, 0.05) << c.name << " sample " << i;
      EXPECT_NEAR(wy, c.samples.py[i] + 0.75, 0.05) << c.name << " sample " << i;
      EXPECT_LE(std::abs(clip.z / clip.w), 1.0f) << c.name << " sample " << i;
    }
  }
}

// Samples are ON the hazards, exactly, where the spec's result is decided there.
TEST(StabilityCatalogue, SamplesSitExactlyOnTheHazards) {
  {
    const Case& c = byName("shininess-0");
    const auto& a = analysisOf(c.name);
    bool found = false;
    // Long double (scalar code): the double kernels may fuse a·c − a·c into an FMA and
    // leave its rounding error (~1e-17) where the exact value is 0.
    for (size_t i = 0; i < c.samples.size(); ++i)
      if (a.ld.n_dot_h[0][i] == 0 && a.ld.n_dot_vp[0][i] > 0) found = true;
    EXPECT_TRUE(found) << "no sample with n.h = 0 exactly and n.VP > 0 (0^0)";
  }
  {
    const Case& c = byName("step-n-dot-vp");
    const auto& a = analysisOf(c.name);
    bool zero = false;
    std::set<int> decades;
    for (size_t i = 0; i < c.samples.size(); ++i) {
      const double x = a.d.n_dot_vp[0][i];
      if (x == 0) zero = true;
      else decades.insert(int(std::lround(std::log10(std::abs(x)))) * (x > 0 ? 1 : -1));
    }
    EXPECT_TRUE(zero);
    for (int d = 2; d <= 8; ++d) {
      EXPECT_TRUE(decades.count(-d)) << "n.VP = +1e-" << d;
      EXPECT_TRUE(decades.count(d) || decades.count(-d));
    }
  }
  {
    const Case& c = byName("spot-cutoff-0");
    EXPECT_EQ(analysisOf(c.name).d.spot_cos[0][sampleWithLabel(c, "on axis")], 1.0);
  }
  {
    const Case& c = byName("spot-cutoff-90");
    EXPECT_EQ(analysisOf(c.name).d.spot_cos[0][sampleWithLabel(c, "d=0")], 0.0);
  }
  {
    // Graded distances to the 10-degree cone edge, down to 1e-8 (to within float placement).
    const Case& c = byName("spot-exponent-128-cone-edge");
    for (double d : {1e-2, 1e-4, 1e-6, 1e-8}) {
      bool in = false, out = false;
      for (const SampleNote& n : c.notes) {
        if (std::abs(n.axis - d) < 0.3 * d) in = true;
        if (std::abs(n.axis + d) < 0.3 * d) out = true;
      }
      EXPECT_TRUE(in && out) << "no samples at +-" << d;
    }
  }
  // Degenerate vectors exactly zero: the reference's intermediate is NaN (0/0), and
  // the analysis marks the terms built on it unspecified.
  for (const char* name : {"half-vector-zero-infinite", "half-vector-zero-local"}) {
    const Case& c = byName(name);
    const auto& a = analysisOf(name);
    const size_t i = 0;
    EXPECT_TRUE(std::isnan(a.d.n_dot_h[0][i])) << name;
    EXPECT_TRUE(a.undefined[termIndex(a.d, TermKind::Specular, 0)][i]) << name;
    EXPECT_FALSE(a.undefined[termIndex(a.d, TermKind::Diffuse, 0)][i]) << name << ": the diffuse term is defined";
    EXPECT_NE(c.notes[i].label.find("h=0"), std::string::npos);
  }
  {
    const auto& a = analysisOf("vertex-at-light");
    EXPECT_TRUE(a.undefined[termIndex(a.d, TermKind::Diffuse, 0)][0]);
    EXPECT_FALSE(a.undefined[termIndex(a.d, TermKind::Ambient, 0)][0]) << "the ambient term is 1/k0 there: defined";
  }
  {
    // |V| = 1e20 (float |V|^2 overflows) and 1e-20 (flushes) are both there.
    const Case& c = byName("magnitude-position");
    bool big = false, small = false;
    for (const SampleNote& n : c.notes) {
      big = big || std::abs(n.axis / 1e20 - 1) < 1e-6;
      small = small || std::abs(n.axis / 1e-20 - 1) < 1e-6;
    }
    EXPECT_TRUE(big && small);
  }
}

}  // namespace
}  // namespace glp::stability
