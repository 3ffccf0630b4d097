// Mesh mode's report: the text table and the JSON document of checkSceneMesh's results.
#pragma once
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "judge/mesh_compare.hpp"

namespace glp {

/// Fixed-width text: per case a header (pixels, vertices, the reference's interpolation
/// error per term), per evaluator its coverage line and one row per term.
std::string formatMeshText(const std::vector<MeshCaseResult>& cases);

/// JSON: {"mode": "mesh", "status", "tolerance_model", "cases": [{scene, scene_path,
/// width, height, pixels, vertices, triangles, near_edge, reference_ms, interpolation[],
/// evaluators[{backend, status, reason, judged_against, coverage{...}, terms[...]}]}]}.
/// Non-finite numbers are null and listed in that object's "nonfinite" array.
nlohmann::json meshToJson(const std::vector<MeshCaseResult>& cases);

}  // namespace glp
