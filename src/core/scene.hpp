// A scene: mesh, camera, image size and the whole GL lighting state.
// Parsed from JSON (see docs/scene-format.md).
#pragma once
#include <string>
#include <vector>
#include "reference/gl_state.hpp"
#include "reference/mesh.hpp"
#include "core/mesh_io.hpp"
#include "reference/samples.hpp"

namespace glp {

struct Scene {
  std::string name;         // file stem, plus "/variant" for variants
  std::string source_path;  // the scene file
  Mesh mesh;
  glm::dmat4 eyeFromObject{1.0};  // modelview at draw time
  glm::dmat4 clipFromEye{1.0};    // projection
  int width = 256, height = 256;
  LightingState state;
  /// "sample_at": "center" samples the surface under each pixel centre, "offset" (the
  /// default) at +0.75 px (reference/samples.hpp).
  bool sample_at_center = false;
};

/// The scene's aligned lighting samples: rasterized at its sample offset under its
/// glFrontFace, with normals and colours in the types its vertex arrays give them
/// (applyAttribTypes). What every evaluator of the scene lights.
SampleSet sceneSamples(const Scene& scene);

/// Loads a scene file; a file with a "variants" array yields one Scene per variant
/// (each variant is a JSON merge patch applied to the base object). Throws InputError.
std::vector<Scene> loadSceneFile(const std::string& path);
/// Same, from JSON text (`path` is used for messages and to resolve mesh paths).
std::vector<Scene> parseScene(const std::string& json_text, const std::string& path);

/// The folder a scene file's relative mesh paths are read from: the file's own folder
/// ("." for a bare file name); for a symbolic link to a scene file, the folder of the file
/// it links to, so that a scene linked from elsewhere still finds the meshes beside it.
std::string sceneDirectory(const std::string& path);

/// The variant part of a scene name ("default/blinn-23" -> "blinn-23"; "" if none).
std::string variantName(const Scene& scene);

}  // namespace glp
