// The stability analysis (stability_analysis.cpp): the reference's self-agreement.
#include <gtest/gtest.h>

#include "tools/stability/stability.hpp"
#include "tools/stability/stability_test_util.hpp"

namespace glp::stability {
namespace {

using namespace test_util;

TEST(StabilityReference, DoubleAgreesWithLongDoubleWhereDefined) {
  for (const Case& c : cat()) {
    const auto& a = analysisOf(c.name);
    const ReferenceCheck rc = referenceCheck(a);
    EXPECT_LE(rc.max_rel_diff, constants::kReferenceAgreement) << c.name << " at " << rc.worst;
    // Double and long double agree on which side of every step each sample lies, also
    // at the vertex exactly on the 90-degree cone edge: both take cos(90 deg) = 0 exactly
    // (ref::cosDegrees), where cos(x * pi/180) gives 6.1e-17 in double (outside) and
    // -5e-20 in long double (inside).
    EXPECT_EQ(rc.step_flips, 0u) << c.name << ": double and long double fall on different sides of a step";
    // Also where the double's own formula is known to lose digits (reference-limited
    // samples), its error stays far below what a float evaluator is allowed.
    EXPECT_LE(rc.max_diff_over_bound, 1e-3) << c.name;
    if (c.name != "spot-direction-zero" && c.name != "attenuation-zero") {
      EXPECT_GT(rc.compared, 0u) << c.name;
    }
  }
}

TEST(StabilityReference, FullyUnspecifiedCasesHaveNoDefinedValues) {
  for (const char* name : {"spot-direction-zero", "attenuation-zero"}) {
    const auto& a = analysisOf(name);
    for (const auto& term : a.undefined)
      for (uint8_t u : term) EXPECT_TRUE(u) << name;
  }
}

}  // namespace
}  // namespace glp::stability
