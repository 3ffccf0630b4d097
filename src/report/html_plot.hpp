// Inline SVG scatter plots on log-log axes for `glparity report`'s page (no scripts,
// no network): error against run time.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace glp::html {

struct PlotPoint {
  double x = 0, y = 0;  // both > 0 to be placed; y <= floor sits on the bottom edge, non-finite y at the top
  std::string label;    // drawn beside the point
  std::string color;    // CSS colour
  bool ring = false;    // drawn with a ring (e.g. on the Pareto front)
  std::string tooltip;
};

struct PlotAxes {
  std::string x_label, y_label;
  double y_floor = 1e-3;               // smallest y shown (a decade boundary)
  std::optional<double> y_line;        // a dashed horizontal line (e.g. the tolerance, y = 1)
  std::string y_line_label;
};

/// The scatter plot as an <svg> element; "" when no point has x > 0.
std::string logScatterSvg(const std::vector<PlotPoint>& points, const PlotAxes& axes);

/// The timing section of a `glparity timing --json` document: per case, the error of
/// the Sum against the per-frame time of every variant of the scene (Pareto front
/// ringed), and the table of variants.
std::string timingHtml(const nlohmann::json& timing);

/// True for the JSON of `glparity timing --json`.
bool isTiming(const nlohmann::json& j);

}  // namespace glp::html
