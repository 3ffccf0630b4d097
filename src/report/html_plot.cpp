#include "report/html_plot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/format.hpp"
#include "report/html_tables.hpp"

namespace glp::html {

using nlohmann::json;
using fmt::num;

std::string logScatterSvg(const std::vector<PlotPoint>& in, const PlotAxes& a) {
  std::vector<PlotPoint> pts;
  for (const PlotPoint& p : in)
    if (p.x > 0 && !std::isnan(p.y)) pts.push_back(p);
  if (pts.empty()) return "";
  double xmin = INFINITY, xmax = 0, ymax = a.y_line.value_or(a.y_floor * 10);
  for (const PlotPoint& p : pts) {
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
    if (std::isfinite(p.y)) ymax = std::max(ymax, p.y);
  }
  const double lx0 = std::floor(std::log10(xmin)), lx1 = std::max(lx0 + 1, std::ceil(std::log10(xmax)));
  const double ly0 = std::floor(std::log10(a.y_floor)), ly1 = std::max(ly0 + 1, std::ceil(std::log10(ymax * 1.5)));
  const int W = 900, H = 460, L = 70, R = 250, T = 20, B = 50;
  auto X = [&](double x) { return L + (std::log10(x) - lx0) / (lx1 - lx0) * (W - L - R); };
  auto Y = [&](double y) {
    const double ly = std::isfinite(y) ? std::log10(std::max(y, a.y_floor)) : ly1;
    return T + (ly1 - ly) / (ly1 - ly0) * (H - T - B);
  };
  std::ostringstream o;
  o << "<svg width=\"" << W << "\" height=\"" << H << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"11\">\n";
  o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"#fafafa\" stroke=\"#999\"/>\n";
  for (double d = lx0; d <= lx1 + 1e-9; d += 1) {
    const double x = X(std::pow(10.0, d));
    o << "<line x1=\"" << x << "\" y1=\"" << T << "\" x2=\"" << x << "\" y2=\"" << H - B << "\" stroke=\"#ddd\"/>"
      << "<text x=\"" << x << "\" y=\"" << H - B + 16 << "\" text-anchor=\"middle\">" << num(std::pow(10.0, d), 3)
      << "</text>\n";
  }
  for (double d = ly0; d <= ly1 + 1e-9; d += 1) {
    const double y = Y(std::pow(10.0, d));
    o << "<line x1=\"" << L << "\" y1=\"" << y << "\" x2=\"" << W - R << "\" y2=\"" << y << "\" stroke=\"#ddd\"/>"
      << "<text x=\"" << L - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << (d == ly0 ? "≤ " : "")
      << num(std::pow(10.0, d), 3) << "</text>\n";
  }
  if (a.y_line)
    o << "<line x1=\"" << L << "\" y1=\"" << Y(*a.y_line) << "\" x2=\"" << W - R << "\" y2=\"" << Y(*a.y_line)
      << "\" stroke=\"#c00\" stroke-dasharray=\"5,3\"/><text x=\"" << W - R + 4 << "\" y=\"" << Y(*a.y_line) + 4
      << "\" fill=\"#c00\">" << htmlEscape(a.y_line_label) << "</text>\n";
  o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">" << htmlEscape(a.x_label)
    << "</text>\n";
  o << "<text transform=\"translate(16," << (T + H - B) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << htmlEscape(a.y_label) << "</text>\n";
  for (const PlotPoint& p : pts) {
    const double x = X(p.x), y = Y(p.y);
    if (p.ring)
      o << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"8\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.5\"/>";
    o << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\" fill=\"" << htmlEscape(p.color) << "\"><title>"
      << htmlEscape(p.tooltip.empty() ? p.label : p.tooltip) << "</title></circle>"
      << "<text x=\"" << x + 10 << "\" y=\"" << y + 4 << "\">" << htmlEscape(p.label) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

bool isTiming(const json& j) {
  if (!j.is_object() || !j.contains("cases") || !j["cases"].is_array() || !j.contains("machine")) return false;
  return std::all_of(j["cases"].begin(), j["cases"].end(),
                     [](const json& c) { return c.is_object() && c.contains("variants") && c["variants"].is_array(); });
}

namespace {

std::string groupColor(const std::string& g) {
  if (g == "reference") return "#555555";
  if (g == "fixed-function") return "#1f5fbf";
  if (g == "glsl-uber") return "#c07000";
  return "#2a8a2a";  // glsl
}

/// The Sum's max |error| of a timing variant (NaN when absent).
double sumError(const json& v) {
  if (!v.contains("terms") || !v["terms"].is_array() || v["terms"].empty()) return NAN;
  const json& s = v["terms"].back();
  if (s.contains("max_abs") && s["max_abs"].is_null()) return INFINITY;  // non-finite
  return number(s, "max_abs");
}

}  // namespace

std::string timingHtml(const json& t) {
  std::ostringstream o;
  o << "<h2 id=\"timing-run\">Error against run time (glparity timing)</h2>\n<p class=\"explain\">Each point is one "
       "way of computing the same lighting: the reference in float, double or long double, fixed-function OpenGL, "
       "or the project's GLSL. Left to right is the time for one frame (every term at every sample, read back), the "
       "median of repeated frames; bottom to top is the largest error of the sum against the double reference. A "
       "ringed point is on the Pareto front: nothing else is both faster and more accurate. The reference in double "
       "has no error by definition and sits on the bottom edge.</p>\n";
  if (t.contains("machine")) {
    const json& m = t["machine"];
    o << "<p>Machine: " << htmlEscape(str(m, "cpu")) << ", " << htmlEscape(str(m, "hardware_threads"))
      << " hardware threads, " << htmlEscape(str(m, "kernel")) << "; GL " << htmlEscape(str(m, "gl_renderer")) << ".</p>\n";
  }
  for (const json& c : t["cases"]) {
    o << "<h3>" << htmlEscape(str(c, "scene")) << " (" << str(c, "width") << "×" << str(c, "height") << ", "
      << str(c, "samples") << " samples)</h3>\n";
    std::vector<PlotPoint> pts;
    json rows = json::array();
    for (const json& v : c["variants"]) {
      if (str(v, "section") != "scene") continue;
      const double e = sumError(v);
      if (str(v, "status") == "ok") {
        PlotPoint p;
        p.x = number(v, "frame_ms");
        p.y = e;
        p.label = str(v, "variant");
        p.color = groupColor(str(v, "group"));
        p.ring = v.value("pareto", false);
        p.tooltip = p.label + ": " + num(p.x, 4) + " ms per frame, sum max |error| " + num(e, 3);
        pts.push_back(p);
      }
      rows.push_back({{"variant", str(v, "variant")}, {"group", str(v, "group")}, {"status", str(v, "status")},
                      {"parity", str(v, "parity")}, {"setup ms", cellNumber(v, "setup_ms", 4)},
                      {"frame ms", cellNumber(v, "frame_ms", 4)}, {"samples/s", cellNumber(v, "samples_per_s", 3)},
                      {"sum max |error|", std::isnan(e) ? "–" : num(e, 3)},
                      {"Pareto", v.value("pareto", false) ? "yes" : ""}, {"note", str(v, "reason")}});
    }
    PlotAxes ax;
    ax.x_label = "time per frame: every term at every sample, drawn and read back (ms, log)";
    ax.y_label = "largest error of the sum (log)";
    ax.y_floor = 1e-9;
    o << logScatterSvg(pts, ax) << objectTable(rows);
  }
  return o.str();
}

}  // namespace glp::html
