// Every evaluator declares its traits (core/backend.hpp EvaluatorTraits): the judge's
// known deviations, stability and timing read these instead of the id. Selecting opens no
// GL library, so this runs everywhere.
#include <gtest/gtest.h>

#include <map>

#include "gl/selection.hpp"

using namespace glp;

namespace {

struct Want {
  EvaluatorKind kind;
  GalliumDriver driver;
  ClientApi api;
  bool fixed_point;
};

}  // namespace

TEST(EvaluatorTraits, EachFamilyDeclaresItsKindDriverApiAndInputs) {
  const std::map<std::string, Want> want = {
      {"reference-float", {EvaluatorKind::Reference, GalliumDriver::None, ClientApi::None, false}},
      {"ff-osmesa-llvmpipe", {EvaluatorKind::FixedFunction, GalliumDriver::Llvmpipe, ClientApi::DesktopGl, false}},
      {"ff-osmesa-softpipe", {EvaluatorKind::FixedFunction, GalliumDriver::Softpipe, ClientApi::DesktopGl, false}},
      {"ff-egl-softpipe", {EvaluatorKind::FixedFunction, GalliumDriver::Softpipe, ClientApi::DesktopGl, false}},
      {"glsl-vertex-llvmpipe", {EvaluatorKind::Glsl, GalliumDriver::Llvmpipe, ClientApi::DesktopGl, false}},
      {"glsl-fragment-softpipe", {EvaluatorKind::Glsl, GalliumDriver::Softpipe, ClientApi::DesktopGl, false}},
      {"ff-gles1-llvmpipe", {EvaluatorKind::FixedFunction, GalliumDriver::Llvmpipe, ClientApi::Gles1, false}},
      {"ff-gles1-fixed-llvmpipe", {EvaluatorKind::FixedFunction, GalliumDriver::Llvmpipe, ClientApi::Gles1, true}},
      {"ff-gles1-fixed-softpipe", {EvaluatorKind::FixedFunction, GalliumDriver::Softpipe, ClientApi::Gles1, true}},
  };
  std::string spec;
  for (const auto& [id, w] : want) spec += (spec.empty() ? "" : ",") + id;
  const EvaluatorSelection sel = selectEvaluators(spec);
  size_t seen = 0;
  for (const auto& b : sel.backends) {
    const auto it = want.find(b->id());
    if (it == want.end()) continue;
    ++seen;
    const EvaluatorTraits t = b->traits();
    const Want& w = it->second;
    EXPECT_EQ(t.kind, b->kind()) << b->id();
    EXPECT_EQ(t.kind, w.kind) << b->id();
    EXPECT_EQ(t.driver, w.driver) << b->id();
    EXPECT_EQ(t.api, w.api) << b->id();
    EXPECT_EQ(t.fixed_point, w.fixed_point) << b->id();
    EXPECT_EQ(t.onMesaDriver(), w.driver != GalliumDriver::None) << b->id();
  }
  EXPECT_EQ(seen, want.size()) << "every family of this build was selected";
}

TEST(EvaluatorTraits, DriverNamesSpellBack) {
  EXPECT_EQ(galliumDriverName(GalliumDriver::Llvmpipe), "llvmpipe");
  EXPECT_EQ(galliumDriverName(GalliumDriver::Softpipe), "softpipe");
  EXPECT_EQ(galliumDriverName(GalliumDriver::None), "");
}
