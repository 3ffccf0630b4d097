// The stability catalogue: hand-placed samples ON each hazard and at graded
// distances from it (see stability.hpp). The cases are built in the catalogue_*.cpp
// files (catalogue_builder.hpp places their samples); this is their order.
#include "tools/stability/catalogue_builder.hpp"
#include "tools/stability/stability.hpp"

namespace glp::stability {

std::vector<Case> catalogue() {
  std::vector<Case> v;
  using namespace hazards;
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
  v.push_back(byteNormalExtremes());
  v.push_back(fixedNormalOverflow());
  return v;
}

}  // namespace glp::stability
