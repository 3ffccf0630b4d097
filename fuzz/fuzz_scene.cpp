// libFuzzer harness: scene files (parseScene: JSON, every field, variants, meshes).
// Any input must either parse or throw InputError; anything else (another
// exception, a crash, a sanitizer report, a hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include "core/errors.hpp"
#include "core/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Relative mesh paths resolve into fuzz/data/ (a small .obj and .json mesh live
  // there); "bunny" finds the shipped scenes/bunny.json through GLP_SOURCE_DIR.
  static const std::string path = std::string(GLP_FUZZ_DATA_DIR) + "/fuzz.json";
  try {
    const std::vector<glp::Scene> scenes = glp::parseScene(text, path);
    if (scenes.empty()) std::abort();  // a parsed scene file yields at least one scene
    for (const glp::Scene& s : scenes) {
      if (s.width < 1 || s.height < 1 || s.mesh.positions.empty() || s.mesh.triangles.empty()) std::abort();
      if (s.mesh.normals.size() != s.mesh.positions.size() || s.mesh.colors.size() != s.mesh.positions.size())
        std::abort();
      for (const auto& t : s.mesh.triangles)
        if (t.x >= s.mesh.positions.size() || t.y >= s.mesh.positions.size() || t.z >= s.mesh.positions.size())
          std::abort();
    }
  } catch (const glp::InputError& e) {
    // The scene file, or a mesh file it names; always with a reason.
    if (e.file.empty() || e.reason.empty()) {
      std::fprintf(stderr, "InputError without file or reason: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
