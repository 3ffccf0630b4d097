// The decisions' indices in coverage::decisions() (coverage.cpp builds the table in this
// order, coverage_count.cpp counts by it).
#pragma once
#include <cstddef>

namespace glp::coverage::index {

/// Indices into coverage::decisions(), in its order.
enum D : size_t {
  kLightType,
  kLightW,
  kAttenuation,
  kSpotCutoff,
  kSpotCone,
  kSpotFacing,
  kSpotExponent,
  kDiffuseNdotVP,
  kSpecularNdotVP,
  kSpecularNdotH,
  kSpecularShininess,
  kSpecularZeroBase,
  kViewer,
  kModel,
  kFace,
  kColorMaterial,
  kColorMaterialFace,
  kNormals,
  kSeparateSpecular,
  kClamp,
  kClampPrimary,
  kClampSecondary,
  kClampSum,
  kClampAlpha,
  kDecisionCount
};

}  // namespace glp::coverage::index
