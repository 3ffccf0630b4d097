// Small helpers shared by the teaching commands (explain, state, fit-blinn, figure,
// report): finding the sample at a pixel, choosing scene variants, number text.
#pragma once
#include <cstddef>
#include <string>
#include <vector>
#include "reference/samples.hpp"
#include "core/scene.hpp"
#include "core/format.hpp"

namespace glp::teach {

/// The pixel convention of every teaching command, for messages and headers.
inline constexpr const char* kPixelConvention =
    "pixel (X,Y) in GL window coordinates: (0,0) is the LOWER-left pixel, as in the JSON "
    "report's worst pixel; the sample lies at window (X+0.75, Y+0.75)";

/// Index of the sample at GL pixel (x, y) (lower-left origin). Throws InputError
/// ("--pixel", ...) saying "no sample at that pixel" when the mesh does not cover it,
/// or that the pixel lies outside the image.
size_t findSample(const SampleSet& samples, int x, int y, const std::string& scene_name);

/// Parses "X,Y" (two integers). Throws InputError("--pixel", ...).
void parsePixel(const std::string& text, int* x, int* y);

/// The scenes whose variant name (the part of Scene::name after '/') or full name is
/// `variant`; all of them when `variant` is empty. Throws InputError listing the
/// variants when none matches.
std::vector<Scene> pickVariants(std::vector<Scene> scenes, const std::string& variant,
                                const std::string& file);


// Number text (core/format.hpp), under the names the teaching commands use.
using fmt::floatText;
using fmt::num;
using fmt::vecText;

}  // namespace glp::teach
