// `glparity figure`: the seed article's Figure 2 as one labelled contact sheet.
//
// Row 1, the summands (double reference): ambient, diffuse, and the specular term of
// every variant of the scene file (default: Phong 23, Blinn 6.94, Blinn 23), with
// the Blinn exponent fitted to the first Phong variant (fit-blinn) inserted beside
// the article's Blinn 6.94. Row 2: each variant's clamped sum. Then one row per GL
// evaluator: per variant its rendered sum and its error heat map (worst term), and
// the heat map's colour scale.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include "core/backend.hpp"
#include "core/scene.hpp"
#include "tools/teach/teach_fit.hpp"

namespace glp::teach {

struct FigureResult {
  std::string png_path;                 // DIR/figure2.png
  std::optional<PhongFitReport> fit;    // when a Phong variant is there to fit
  std::vector<std::string> columns;     // the specular columns, in order ("Phong 23", ...)
  std::vector<std::string> evaluators;  // the GL evaluator rows, in order
};

/// The figure's title: the seed article's Figure 2 for the default scene (default.json),
/// else the scene file's name; never a folder.
std::string figureTitle(const Scene& scene);

/// The line under the title: the scene file's name (never its folder), the number of
/// samples, each enabled light's position and colours, the material's colours.
std::string figureSubtitle(const Scene& scene, size_t samples);

/// Draws the contact sheet for `variants` (the scenes of one file, sharing mesh and
/// camera) with the GL evaluators among `backends` (ids starting with "reference"
/// are left out) into `out_dir`/figure2.png. Unavailable and n/a evaluators get their
/// panels greyed with the reason. Throws InputError (no variants, unwritable DIR,
/// no font).
FigureResult writeFigure(const std::vector<Scene>& variants, const std::vector<Backend*>& backends,
                         const std::string& out_dir);

}  // namespace glp::teach
