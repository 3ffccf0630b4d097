// libFuzzer harness: mesh files (.obj and the JSON layout). The first byte picks
// the loader; the rest is the file's text. Must load or throw InputError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include "core/errors.hpp"
#include "core/scene_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string path = (data[0] & 1) ? "fuzz.obj" : "fuzz.json";
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const glp::Mesh m = glp::scene_detail::parseMeshText(text, path);
    // What the loaders promise: a non-empty triangle mesh, indices in range, one
    // normal and one colour per position, every number finite, no zero normal.
    if (m.positions.empty() || m.triangles.empty()) std::abort();
    if (m.normals.size() != m.positions.size() || m.colors.size() != m.positions.size()) std::abort();
    for (const auto& t : m.triangles) {
      if (t.x >= m.positions.size() || t.y >= m.positions.size() || t.z >= m.positions.size()) std::abort();
      if (t.x == t.y || t.y == t.z || t.x == t.z) std::abort();
    }
    for (size_t i = 0; i < m.positions.size(); ++i)
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(m.positions[i][k]) || !std::isfinite(m.normals[i][k])) std::abort();
  } catch (const glp::InputError& e) {
    if (e.file != path || e.reason.empty()) std::abort();
  }
  return 0;
}
