#include "tools/teach/teach_common.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/errors.hpp"
#include "core/scene_json.hpp"

namespace glp::teach {

size_t findSample(const SampleSet& s, int x, int y, const std::string& scene_name) {
  const std::string where = "(" + std::to_string(x) + "," + std::to_string(y) + ")";
  if (x < 0 || y < 0 || x >= s.width || y >= s.height)
    throw InputError("--pixel", where,
                     "outside the " + std::to_string(s.width) + "x" + std::to_string(s.height) + " image of " +
                         scene_name + " (" + kPixelConvention + ")");
  for (size_t i = 0; i < s.size(); ++i)
    if (s.px[i] == x && s.py[i] == y) return i;
  throw InputError("--pixel", where,
                   "no sample at that pixel: the mesh of " + scene_name +
                       " does not cover it (" + kPixelConvention + ")");
}

void parsePixel(const std::string& text, int* x, int* y) {
  const size_t comma = text.find(',');
  auto parseInt = [&](const std::string& part, int* out) {
    const char* b = part.data();
    const char* e = b + part.size();
    auto [p, ec] = std::from_chars(b, e, *out);
    return ec == std::errc() && p == e && !part.empty();
  };
  if (comma == std::string::npos || !parseInt(text.substr(0, comma), x) || !parseInt(text.substr(comma + 1), y))
    throw InputError("--pixel", text, "expected X,Y: two integers, e.g. 128,100 (" + std::string(kPixelConvention) + ")");
}

std::vector<Scene> pickVariants(std::vector<Scene> scenes, const std::string& variant, const std::string& file) {
  if (variant.empty()) return scenes;
  std::vector<Scene> out;
  std::string known;
  for (Scene& s : scenes) {
    known += (known.empty() ? "" : ", ") + (variantName(s).empty() ? s.name : variantName(s));
    if (variantName(s) == variant || s.name == variant) out.push_back(std::move(s));
  }
  if (out.empty()) {
    std::vector<std::string> names;
    for (const Scene& s : scenes) names.push_back(variantName(s).empty() ? s.name : variantName(s));
    const std::vector<std::string_view> views(names.begin(), names.end());
    const std::string near = scene_detail::nearestName(variant, views);
    throw InputError(file, "--variant " + variant,
                     "no such variant" + (near.empty() ? std::string() : " (did you mean '" + near + "'?)") +
                         "; the file has: " + known);
  }
  return out;
}

}  // namespace glp::teach
