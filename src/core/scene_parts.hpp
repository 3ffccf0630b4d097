// The pieces of a scene file, each read from the (merged) scene object
// (internal to glparity_core; the format is in docs/scene-format.md).
#pragma once
#include <map>
#include <string>
#include "reference/gl_state.hpp"
#include "reference/mesh.hpp"
#include "core/scene.hpp"
#include "core/scene_json.hpp"

namespace glp::scene_detail {

/// Mesh files already loaded during one parseScene call (variants share them).
using MeshCache = std::map<std::string, Mesh>;

/// "mesh": built-in or file mesh, then normal scaling and vertex colours.
Mesh readMesh(const Reader& rd, const json& root, const std::string& scene_dir, bool eight_bit,
              MeshCache& cache);

/// "transform": worldFromObject = T * R * S.
glm::dmat4 readTransform(const Reader& rd, const json& root);

struct Camera {
  glm::dmat4 eyeFromWorld{1.0};
  glm::dmat4 clipFromEye{1.0};
};
/// "camera"; defaults frame the mesh's bounding box (under `worldFromObject`) from +z.
Camera readCamera(const Reader& rd, const json& root, const Mesh& mesh,
                  const glm::dmat4& worldFromObject, int width, int height);

/// Everything in LightingState (lights, light space, materials, light model, colour
/// material, the enable flags) and the scene object's other table fields (sample_at),
/// into `scene`. Starts from defaultLightingState(). The table: core/scene_fields.hpp.
void readLighting(const Reader& rd, const json& root, bool eight_bit, const glm::dmat4& eyeFromWorld,
                  const glm::dmat4& worldFromObject, Scene& scene);

/// root[key] or nullptr.
inline const json* field(const json& obj, const char* key) {
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

}  // namespace glp::scene_detail
