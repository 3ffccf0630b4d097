#include "report/html.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "report/images.hpp"
#include "core/format.hpp"
#include "report/html_plot.hpp"
#include "report/html_tables.hpp"

namespace glp::html {

namespace fs = std::filesystem;
using nlohmann::json;
using fmt::num;

namespace {

const std::set<std::string> kStandardKeys = {"status", "scene",  "tolerance_model", "error_scale", "cases",
                                             "backends", "results", "wall_ms",        "gl_evaluator_ms", "command",
                                             "warnings", "schema_version", "tool_version", "timestamp", "host"};

/// Largest error / tolerance over a result's channels (NaN when not compared).
double worstRatio(const json& r) {
  if (!r.contains("channels") || !r["channels"].is_array()) return NAN;
  double worst = NAN;
  for (const json& c : r["channels"]) {
    const double m = number(c, "max_abs"), t = number(c, "tolerance");
    if (std::isnan(m)) continue;
    const double e = m == 0 ? 0 : (t > 0 ? m / t : INFINITY);
    worst = std::isnan(worst) ? e : std::max(worst, e);
  }
  if (number(r, "nan_count", 0) > 0 || number(r, "inf_count", 0) > 0) worst = INFINITY;
  return worst;
}

std::string worstText(const json& w) {
  if (!w.is_object()) return "–";
  std::string s = "(" + str(w, "x") + "," + str(w, "y") + ")." + str(w, "channel") + " " + cellNumber(w, "value", 7) +
                  " vs " + cellNumber(w, "reference", 7);
  if (w.contains("light") && !w["light"].is_null())
    s += ", light " + str(w, "light") + ": n·VP " + cellNumber(w, "n_dot_vp", 4) + ", n·ĥ " + cellNumber(w, "n_dot_h", 4);
  return s;
}

/// Where a case's images are: as given, else relative to the JSON file.
std::string findImageDir(const std::string& dir, const std::string& results_path) {
  std::error_code ec;
  if (dir.empty()) return "";
  if (fs::is_directory(dir, ec)) return dir;
  const fs::path rel = fs::path(results_path).parent_path() / dir;
  if (!fs::path(dir).is_absolute() && fs::is_directory(rel, ec)) return rel.string();
  return "";
}

const char* kStyle = R"(body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;margin:24px;color:#111;max-width:1800px}
h1{font-size:24px}h2{font-size:20px;margin-top:36px;border-bottom:1px solid #ccc}h3{font-size:16px}
table.data{border-collapse:collapse;font-size:12px;margin:8px 0}table.data td,table.data th{border:1px solid #ddd;padding:2px 6px;text-align:left;white-space:nowrap}
table.data th{background:#f2f2f2}td.num{text-align:right;font-family:DejaVu Sans Mono,monospace}
.st{padding:1px 6px;border-radius:3px;font-weight:bold}.pass{background:#c8f0c8}.fail{background:#f7b2b2}.skip{background:#e6e6e6}.na{background:#dde6f7}
.explain{max-width:900px;line-height:1.45}.explain li{margin:3px 0}
table.imgs{border-collapse:collapse}table.imgs td,table.imgs th{padding:3px;font-size:11px;vertical-align:top;text-align:center}
table.imgs img{width:160px;image-rendering:pixelated;background:#777;display:block}
.missing{width:160px;height:40px;color:#888;font-size:11px}code{background:#f4f4f4;padding:0 3px}
)";

std::string studentNotes(const json& root) {
  std::ostringstream o;
  o << "<div class=\"explain\"><h2>How to read this page</h2><ul>\n"
       "<li>Each pixel is one <b>sample</b>: a point on the mesh where the OpenGL 2.1 lighting equation "
       "(§2.14.1) is evaluated.</li>\n"
       "<li>The lit colour is a sum of <b>terms</b>: the material's emission, the scene ambient, and for every "
       "light an ambient, a diffuse and a specular term. Each term is checked on its own, then the sum.</li>\n"
       "<li>The <b>reference</b> computes every term in double precision. Each <b>evaluator</b> (real OpenGL "
       "through Mesa, or the project's GLSL shaders) computes the same terms in single precision (float).</li>\n"
       "<li><b>max_abs</b> is the largest difference from the reference over all samples, <b>rms</b> its root mean "
       "square. <b>8bit</b> is max_abs in steps of an 8-bit colour channel (1/255).</li>\n"
       "<li>The <b>tolerance</b> is worked out for each term from how float arithmetic can round (see below); a large "
       "exponent makes the specular term more sensitive, so its tolerance is larger.</li>\n"
       "<li>A term <b>passes</b> when no sample's error exceeds the tolerance. It <b>fails</b> when one does, or when "
       "the evaluator gives NaN or infinity where the reference is finite.</li>\n"
       "<li><b>skip</b>: the evaluator cannot run on this machine. <b>n/a</b>: it cannot express the scene (for "
       "example, fixed-function OpenGL has no Phong R·V specular).</li>\n"
       "<li>Samples that lie very close to a step of the equation (the light exactly at the horizon, the edge of a "
       "spot cone) may legally fall on either side; they are left out and counted as <b>ambiguous</b>.</li>\n"
       "<li>The <b>worst pixel</b> is given in GL window coordinates, with (0,0) the lower-left pixel. "
       "<code>glparity explain SCENE --pixel X,Y</code> prints the whole equation at that pixel.</li>\n"
       "<li>Heat maps: " << htmlEscape(str(root, "error_scale", "e = error / tolerance")) << ".</li>\n"
       "</ul><p><b>Tolerance model.</b> " << htmlEscape(str(root, "tolerance_model")) << "</p></div>\n";
  return o.str();
}

}  // namespace

json readResultsJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the results file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw InputError(path, "line " + std::to_string(line) + ", column " + std::to_string(col), "not valid JSON");
  }
}

std::string errorTimeSvg(const json& root) {
  if (!root.contains("backends") || !root["backends"].is_array()) return "";
  const size_t ncases = root.contains("cases") && root["cases"].is_array() ? root["cases"].size() : 1;
  std::vector<PlotPoint> pts;
  for (const json& b : root["backends"]) {
    const std::optional<Outcome> st = parseOutcome(str(b, "status"));
    if (st != Outcome::Pass && st != Outcome::Fail) continue;
    const double t = number(b, "setup_ms", 0) + number(b, "render_ms", 0) + number(b, "readback_ms", 0);
    double e = NAN;
    for (const json& r : root["results"])
      if (str(r, "scene") == str(b, "scene") && str(r, "backend") == str(b, "id")) {
        const double w = worstRatio(r);
        if (!std::isnan(w)) e = std::isnan(e) ? w : std::max(e, w);
      }
    if (std::isnan(e)) continue;
    PlotPoint p;
    p.x = t;
    p.y = e;
    p.label = str(b, "id") + (ncases > 1 ? " · " + str(b, "scene") : "");
    p.color = st == Outcome::Pass ? "#2a8a2a" : "#c02020";
    p.tooltip = p.label + ": " + num(t, 4) + " ms, error/tolerance " + (std::isfinite(e) ? num(e, 3) : "NaN/Inf");
    pts.push_back(p);
  }
  PlotAxes ax;
  ax.x_label = "evaluator run time: context, state and shaders + drawing + readback, all terms (ms, log)";
  ax.y_label = "worst error / tolerance over the terms (log)";
  ax.y_floor = 1e-3;
  ax.y_line = 1.0;
  ax.y_line_label = "tolerance";
  return logScatterSvg(pts, ax);
}

HtmlReport writeHtmlReport(const json& root_in, const std::string& results_path, const std::string& out_dir,
                           const ReportExtras& extras_in) {
  if (!root_in.is_object()) throw InputError(results_path, "/", "not a glparity report (expected a JSON object)");
  const json* stability = extras_in.stability;
  const json* timing = extras_in.timing;
  if (stability && !isStability(*stability))
    throw InputError(extras_in.stability_path, "/command", "not the JSON of `glparity stability --json`");
  if (timing && !isTiming(*timing))
    throw InputError(extras_in.timing_path, "/cases", "not the JSON of `glparity timing --json`");
  // A stability or timing document alone: its page has only that section.
  const bool only_stability = isStability(root_in), only_timing = !only_stability && isTiming(root_in);
  const bool run_page = !only_stability && !only_timing;
  if (only_stability) stability = &root_in;
  if (only_timing) timing = &root_in;
  const json empty_run = {{"cases", json::array()}, {"results", json::array()}, {"backends", json::array()}};
  const json& root = run_page ? root_in : empty_run;
  if (run_page)
    for (const char* k : {"cases", "results", "backends"})
      if (!root.contains(k) || !root[k].is_array())
        throw InputError(results_path, std::string("/") + k,
                         "missing: not the JSON of `glparity run --json`, `stability --json` or `timing --json`");
  // A run's JSON may carry the other documents under their names.
  if (!stability && root.contains("stability") && isStability(root["stability"])) stability = &root["stability"];
  if (!timing && root.contains("timing") && isTiming(root["timing"])) timing = &root["timing"];
  HtmlReport rep;
  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) throw InputError(out_dir, "", "cannot create the directory");
  rep.index_path = (dir / "index.html").string();

  std::ostringstream o;
  const std::string scene = str(root, "scene", "");
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>glparity report"
    << (scene.empty() ? "" : ": " + htmlEscape(scene)) << "</title>\n<style>" << kStyle << "</style></head><body>\n";
  o << "<h1>glparity: OpenGL lighting checked term by term "
    << (run_page ? statusSpan(str(root, "status", "?")) : std::string()) << "</h1>\n";
  o << "<p>Results file <code>" << htmlEscape(results_path) << "</code>";
  if (!std::isnan(number(root, "wall_ms"))) o << "; the run took " << num(number(root, "wall_ms") / 1000, 3) << " s";
  o << ".</p>\n<p>Sections: ";
  for (const json& c : root["cases"]) {
    const std::string n = str(c, "scene");
    o << "<a href=\"#case-" << htmlEscape(sanitizeName(n)) << "\">" << htmlEscape(n) << "</a> · ";
  }
  const std::string svg = errorTimeSvg(root);
  if (!svg.empty()) o << "<a href=\"#timing\">error against run time</a> · ";
  std::vector<std::string> extras;
  for (auto it = root.begin(); it != root.end(); ++it)
    if (!kStandardKeys.count(it.key()) && (it.value().is_array() || it.value().is_object()) &&
        !(stability && &it.value() == stability) && !(timing && &it.value() == timing))
      extras.push_back(it.key());
  if (timing) o << "<a href=\"#timing-run\">error against run time (timing)</a> · ";
  if (stability) o << "<a href=\"#stability\">stability</a> · ";
  for (const auto& k : extras) o << "<a href=\"#" << htmlEscape(k) << "\">" << htmlEscape(k) << "</a> · ";
  o << "<a href=\"#howto\">how to read this page</a></p>\n";

  for (const json& c : root["cases"]) {
    const std::string name = str(c, "scene");
    const std::string cid = sanitizeName(name);
    o << "<h2 id=\"case-" << htmlEscape(cid) << "\">" << htmlEscape(name) << " " << statusSpan(str(c, "status")) << "</h2>\n";
    o << "<p>Scene file <code>" << htmlEscape(str(c, "scene_path")) << "</code>, specular model " << htmlEscape(str(c, "model"))
      << ", " << str(c, "samples") << " samples in a " << str(c, "width") << "×" << str(c, "height")
      << " image; the double reference took " << cellNumber(c, "reference_ms") << " ms.</p>\n";

    // Per-term table.
    o << "<h3>Terms</h3>\n<table class=\"data\"><tr><th>term</th><th>light</th><th>evaluator</th><th>status</th>"
         "<th>max_abs</th><th>rms</th><th>max_ulp</th><th>8bit</th><th>over / ambiguous</th><th>NaN / Inf</th>"
         "<th>tolerance</th><th>worst pixel</th></tr>\n";
    std::vector<std::string> terms, term_labels;
    for (const json& r : root["results"]) {
      if (str(r, "scene") != name) continue;
      const std::string label = str(r, "label");
      if (std::find(term_labels.begin(), term_labels.end(), label) == term_labels.end()) term_labels.push_back(label);
      const std::string st = str(r, "status");
      const std::optional<Outcome> outcome = parseOutcome(st);
      const bool compared = outcome == Outcome::Pass || outcome == Outcome::Fail;
      o << "<tr><td>" << htmlEscape(label) << "</td><td>" << htmlEscape(str(r, "light", "–")) << "</td><td>"
        << htmlEscape(str(r, "backend")) << "</td><td>" << statusSpan(st) << "</td>";
      if (compared) {
        o << "<td class=\"num\">" << cellNumber(r, "max_abs") << "</td><td class=\"num\">" << cellNumber(r, "rms")
          << "</td><td class=\"num\">" << cellNumber(r, "max_ulp", 4) << "</td><td class=\"num\">"
          << cellNumber(r, "max_steps8", 2) << "</td><td class=\"num\">" << str(r, "over") << " / "
          << str(r, "ambiguous") << "</td><td class=\"num\">" << str(r, "nan_count") << " / " << str(r, "inf_count")
          << "</td><td class=\"num\" title=\"" << htmlEscape(str(r, "tolerance_derivation")) << "\">"
          << cellNumber(r, "tolerance") << "</td><td>" << htmlEscape(worstText(r.value("worst", json()))) << "</td>";
      } else {
        o << "<td colspan=\"6\">" << htmlEscape(str(r, "reason")) << "</td><td class=\"num\">" << cellNumber(r, "tolerance")
          << "</td><td>–</td>";
      }
      o << "</tr>\n";
    }
    o << "</table>\n";

    // Evaluators.
    std::vector<std::string> ids;
    o << "<h3>Evaluators</h3>\n<table class=\"data\"><tr><th>evaluator</th><th>status</th><th>renderer</th>"
         "<th>setup ms</th><th>render ms</th><th>readback ms</th><th>note</th></tr>\n";
    for (const json& b : root["backends"]) {
      if (str(b, "scene") != name) continue;
      ids.push_back(str(b, "id"));
      o << "<tr><td title=\"" << htmlEscape(str(b, "description")) << "\">" << htmlEscape(str(b, "id")) << "</td><td>"
        << statusSpan(str(b, "status")) << "</td><td>" << htmlEscape(str(b, "renderer"))
        << (str(b, "version").empty() ? "" : " / " + htmlEscape(str(b, "version"))) << "</td><td class=\"num\">"
        << cellNumber(b, "setup_ms", 4) << "</td><td class=\"num\">" << cellNumber(b, "render_ms", 4)
        << "</td><td class=\"num\">" << cellNumber(b, "readback_ms", 4) << "</td><td>" << htmlEscape(str(b, "reason"))
        << "</td></tr>\n";
    }
    o << "</table>\n";

    // Images: copied beside the page.
    const std::string src = findImageDir(str(c, "images_dir"), results_path);
    if (str(c, "images_dir").empty()) {
      o << "<p>No images: the run was made with <code>--no-images</code>.</p>\n";
      continue;
    }
    if (src.empty()) {
      rep.missing_images.push_back(str(c, "images_dir"));
      o << "<p>The images of this case (<code>" << htmlEscape(str(c, "images_dir"))
        << "</code>) were not found next to the results file.</p>\n";
      continue;
    }
    const fs::path dst_case = dir / "images" / cid;
    auto copyImage = [&](const std::string& sub, const std::string& file) -> std::string {
      const fs::path from = fs::path(src) / sub / file;
      std::error_code e2;
      if (!fs::is_regular_file(from, e2)) return "";
      fs::create_directories(dst_case / sub, e2);
      fs::copy_file(from, dst_case / sub / file, fs::copy_options::overwrite_existing, e2);
      if (e2) throw InputError((dst_case / sub / file).string(), "", "cannot copy the image: " + e2.message());
      ++rep.images_copied;
      return "images/" + cid + "/" + sub + "/" + file;
    };
    auto imgCell = [&](const std::string& rel, const std::string& alt) {
      if (rel.empty()) return std::string("<td><div class=\"missing\">–</div></td>");
      return "<td><a href=\"" + htmlEscape(rel) + "\"><img src=\"" + htmlEscape(rel) + "\" alt=\"" + htmlEscape(alt) +
             "\"></a></td>";
    };
    o << "<h3>Renders and error heat maps</h3>\n<p class=\"explain\">Each column is one term. The first row is the "
         "reference; below it every evaluator's value and, under that, its error heat map (black: no error; yellow: "
         "at the tolerance; red: ten times over; grey: no sample). Images are clamped to [0,1] for viewing.</p>\n";
    o << "<table class=\"imgs\"><tr><th></th>";
    for (const auto& t : term_labels) o << "<th>" << htmlEscape(t) << "</th>";
    o << "</tr>\n<tr><th>reference</th>";
    for (const auto& t : term_labels) o << imgCell(copyImage("reference", sanitizeName(t) + ".png"), "reference " + t);
    o << "</tr>\n";
    for (const auto& id : ids) {
      std::string row1 = "<tr><th>" + htmlEscape(id) + "</th>", row2 = "<tr><th>" + htmlEscape(id) + "<br>error</th>";
      bool any = false;
      for (const auto& t : term_labels) {
        const std::string v = copyImage(sanitizeName(id), sanitizeName(t) + ".png");
        const std::string e = copyImage(sanitizeName(id), sanitizeName(t) + ".error.png");
        any = any || !v.empty();
        row1 += imgCell(v, id + " " + t);
        row2 += imgCell(e, id + " " + t + " error");
      }
      if (any) o << row1 << "</tr>\n" << row2 << "</tr>\n";
    }
    o << "</table>\n";
  }

  if (!svg.empty()) {
    rep.timing_plot = true;
    o << "<h2 id=\"timing\">Error against run time</h2>\n<p class=\"explain\">Each point is one evaluator on one "
         "scene: how long it took (left to right) and its worst error in units of the tolerance (bottom to top). "
         "Points below the dashed line pass. Errors of exactly zero sit on the bottom edge.</p>\n"
      << svg;
  }
  if (timing) {
    o << timingHtml(*timing);
    rep.timing_plot = true;
  }
  if (stability) {
    o << stabilityHtml(*stability);
    rep.stability_table = true;
  }
  for (const auto& k : extras) {
    o << extraSection(k, root[k]);
    rep.extra_tables.push_back(k);
  }
  o << "<div id=\"howto\">" << studentNotes(run_page ? root : root_in) << "</div>\n";
  o << "<p style=\"color:#888;font-size:11px\">Written by <code>glparity report</code>; the page needs no network.</p>\n";
  o << "</body></html>\n";

  const fs::path tmp = dir / ".index.html.tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(rep.index_path, "", "cannot write");
    const std::string text = o.str();
    f.write(text.data(), std::streamsize(text.size()));
    if (!f) throw InputError(rep.index_path, "", "writing failed");
  }
  fs::rename(tmp, rep.index_path, ec);
  if (ec) throw InputError(rep.index_path, "", "cannot rename into place: " + ec.message());
  return rep;
}

}  // namespace glp::html
