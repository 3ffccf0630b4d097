// The table parts of `glparity report`'s HTML page (html.hpp): escaping, JSON
// field access, generic tables of JSON arrays, and the stability section.
#pragma once
#include <string>
#include <nlohmann/json.hpp>

namespace glp::html {

/// `s` with & < > " escaped for HTML.
std::string htmlEscape(const std::string& s);

/// j[key] as text ("" or `dflt` when absent or null; numbers and objects dumped).
std::string str(const nlohmann::json& j, const char* key, const std::string& dflt = "");
/// j[key] as a number (`dflt` when absent or not a number).
double number(const nlohmann::json& j, const char* key, double dflt = NAN);
/// j[key] with `digits` significant digits, "–" when absent.
std::string cellNumber(const nlohmann::json& j, const char* key, int digits = 3);
/// A coloured status badge (pass, fail, skip, n/a).
std::string statusSpan(const std::string& s);
/// A coloured stability verdict badge, with a tooltip.
std::string verdictSpan(const std::string& v, const std::string& title = "");
/// True for the JSON of `glparity stability --json`.
bool isStability(const nlohmann::json& j);
/// A table of an array of objects, the union of their keys as columns.
std::string objectTable(const nlohmann::json& arr);
/// A section for a top-level key a run's JSON carries beyond toJson's (e.g. "stability").
std::string extraSection(const std::string& key, const nlohmann::json& v);

/// The stability section (verdict matrix, per-case conditioning, robust pairs) of a
/// `glparity stability --json` document, as HTML.
std::string stabilityHtml(const nlohmann::json& stability);

}  // namespace glp::html
