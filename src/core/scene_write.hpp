// Scene -> scene-file JSON that parseScene() reads back as the same scene (the
// reproducers of `glparity sweep`). Everything that parsing derives is written
// explicitly: the draw-time modelview and the projection as `camera.modelview` /
// `camera.projection` (no transform), the modelview current at glLight time as
// `light_modelview`, every enabled light and every non-default disabled one, both
// materials, the light model, colour material and the enables. A value equal to GL's
// default is left out (the defaults are held in double, 0.2 and 0.8, and would not read
// back as themselves once rounded to float); every other number is the float GL
// receives, written as the shortest decimal that reads back as the same double.
#pragma once
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "core/scene.hpp"

namespace glp {

/// The scene-file object of `scene`. `mesh` is the "mesh" object that builds
/// scene.mesh: a built-in type, or a file path that is absolute or relative to where
/// the JSON will be written (for a mesh that no spec builds, write meshToJson() to a
/// file and name it here).
nlohmann::json sceneToJson(const Scene& scene, const nlohmann::json& mesh, const std::string& description = "");

/// The "mesh" object of each scene that parseScene(json_text, path) yields, in the same
/// order (variants merged as the reader merges them), with a relative "path" made
/// absolute against the folder the reader resolves it in: what sceneToJson needs to
/// write a scene of that file anywhere. A scene without a "mesh" object gets null.
/// Throws InputError for text that is not a JSON object.
std::vector<nlohmann::json> sceneMeshObjects(const std::string& json_text, const std::string& path);

/// A JSON mesh file (positions, cells, normals, colors) holding `mesh` exactly.
nlohmann::json meshToJson(const Mesh& mesh);

/// The first difference between two scenes in what the evaluators see (size,
/// matrices, lighting state, mesh), as text ("" = the same).
std::string sceneDifference(const Scene& a, const Scene& b);

}  // namespace glp
