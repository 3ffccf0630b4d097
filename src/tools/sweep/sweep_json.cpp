#include "tools/sweep/sweep_json.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "core/errors.hpp"
#include "core/provenance.hpp"
#include "report/json_number.hpp"
#include "tools/sweep/sweep_output.hpp"

namespace glp::sweep {
namespace {

using nlohmann::json;

const Outcome kOutcomes[] = {Outcome::Pass,    Outcome::Fail, Outcome::Deviation,     Outcome::Crash,
                             Outcome::Timeout, Outcome::Skip, Outcome::NotApplicable, Outcome::Flake};

const char* kindName(TermKind k) {
  switch (k) {
    case TermKind::Emission: return "emission";
    case TermKind::SceneAmbient: return "scene_ambient";
    case TermKind::Ambient: return "ambient";
    case TermKind::Diffuse: return "diffuse";
    case TermKind::Specular: return "specular";
    case TermKind::Sum: return "sum";
  }
  return "sum";
}

json termFailureJson(const TermFailure& f) {
  json t;
  t["term"] = f.term;
  t["kind"] = kindName(f.kind);
  t["light"] = f.light >= 0 ? json(f.light) : json(nullptr);
  t["deviation"] = f.deviation;
  putNumber(t, "max_abs", f.max_abs);
  putNumber(t, "tolerance", f.tolerance);
  putNumber(t, "max_ulp", f.max_ulp);
  t["over"] = f.over;
  t["nan_count"] = f.nan_count;
  t["inf_count"] = f.inf_count;
  t["counted"] = f.counted;
  if (f.worst.valid) {
    json w;
    w["x"] = f.worst.x;
    w["y"] = f.worst.y;
    w["channel"] = f.worst.channel;
    putNumber(w, "value", f.worst.value);
    putNumber(w, "reference", f.worst.reference);
    putNumber(w, "abs_error", f.worst.abs_error);
    t["worst"] = w;
  } else {
    t["worst"] = nullptr;
  }
  t["error_image"] = f.error_image;
  t["carried_from"] = f.carried ? json(f.carried_from) : json(nullptr);
  return t;
}

json evaluatorJson(const EvaluatorResult& e) {
  json j;
  j["evaluator"] = e.evaluator;
  j["outcome"] = outcomeName(e.outcome);
  j["reason"] = e.reason;
  j["deviation"] = e.deviation;
  j["terms"] = e.terms;
  putNumber(j, "max_abs", e.max_abs);
  putNumber(j, "max_ulp", e.max_ulp);
  putNumber(j, "worst_ratio", e.worst_ratio);
  putNumber(j, "setup_ms", e.setup_ms);
  putNumber(j, "render_ms", e.render_ms);
  putNumber(j, "readback_ms", e.readback_ms);
  j["renderer"] = e.renderer;
  j["version"] = e.version;
  j["reduced"] = e.reduced;
  j["reduced_note"] = e.reduced_note;
  j["replay"] = e.replay;
  j["failures"] = json::array();
  for (const TermFailure& f : e.failures) j["failures"].push_back(termFailureJson(f));
  return j;
}

json pairsJson(const std::vector<std::pair<std::string, std::string>>& v) {
  json a = json::array();
  for (const auto& [c, e] : v) a.push_back({{"case", c}, {"evaluator", e}});
  return a;
}

// ---- reading back -----------------------------------------------------------------

/// Reads typed values out of a document, naming the JSON path of what is wrong.
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  const json& at(const json& obj, const std::string& key, const std::string& where) const {
    if (!obj.is_object()) fail(where, "expected an object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(where + "/" + key, "missing (not a glparity sweep --json document?)");
    return *it;
  }
  std::string str(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = at(obj, key, where);
    if (!v.is_string()) fail(where + "/" + key, "expected a string");
    return v.get<std::string>();
  }
  size_t count(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = at(obj, key, where);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
      fail(where + "/" + key, "expected a non-negative integer");
    return v.get<size_t>();
  }
  int integer(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = at(obj, key, where);
    if (!v.is_number_integer()) fail(where + "/" + key, "expected an integer");
    return v.get<int>();
  }
  /// A number written with putNumber: null stands for a non-finite value, which the
  /// object's "nonfinite" list names; its sign is lost, and +Inf is what the
  /// statistics (errors, ratios) can be, so that is what it reads back as.
  double number(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = at(obj, key, where);
    if (v.is_null()) return std::numeric_limits<double>::infinity();
    if (!v.is_number()) fail(where + "/" + key, "expected a number or null");
    return v.get<double>();
  }
  bool boolean(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = at(obj, key, where);
    if (!v.is_boolean()) fail(where + "/" + key, "expected true or false");
    return v.get<bool>();
  }
  const json& array(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = at(obj, key, where);
    if (!v.is_array()) fail(where + "/" + key, "expected an array");
    return v;
  }
  std::vector<std::string> strings(const json& obj, const std::string& key, const std::string& where) const {
    std::vector<std::string> out;
    const json& a = array(obj, key, where);
    for (size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_string()) fail(where + "/" + key + "/" + std::to_string(i), "expected a string");
      out.push_back(a[i].get<std::string>());
    }
    return out;
  }
  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw InputError(path_, where.empty() ? "/" : where, why);
  }

 private:
  std::string path_;
};

TermKind kindFromName(const Reader& rd, const std::string& name, const std::string& where) {
  for (TermKind k : {TermKind::Emission, TermKind::SceneAmbient, TermKind::Ambient, TermKind::Diffuse,
                     TermKind::Specular, TermKind::Sum})
    if (name == kindName(k)) return k;
  rd.fail(where, "unknown term kind \"" + name + "\"");
}

TermFailure termFailureFrom(const Reader& rd, const json& t, const std::string& w) {
  TermFailure f;
  f.term = rd.str(t, "term", w);
  f.kind = kindFromName(rd, rd.str(t, "kind", w), w + "/kind");
  f.light = rd.at(t, "light", w).is_null() ? -1 : rd.integer(t, "light", w);
  f.deviation = rd.str(t, "deviation", w);
  f.max_abs = rd.number(t, "max_abs", w);
  f.tolerance = rd.number(t, "tolerance", w);
  f.max_ulp = rd.number(t, "max_ulp", w);
  f.over = rd.count(t, "over", w);
  f.nan_count = rd.count(t, "nan_count", w);
  f.inf_count = rd.count(t, "inf_count", w);
  f.counted = rd.count(t, "counted", w);
  if (const json& ws = rd.at(t, "worst", w); !ws.is_null()) {
    const std::string ww = w + "/worst";
    f.worst.valid = true;
    f.worst.x = rd.integer(ws, "x", ww);
    f.worst.y = rd.integer(ws, "y", ww);
    f.worst.channel = rd.integer(ws, "channel", ww);
    // A non-finite worst value is a NaN or an Inf the evaluator gave: NaN is the one a
    // failure text can still name as non-finite.
    f.worst.value = rd.at(ws, "value", ww).is_null() ? std::numeric_limits<double>::quiet_NaN()
                                                     : rd.number(ws, "value", ww);
    f.worst.reference = rd.number(ws, "reference", ww);
    f.worst.abs_error = rd.number(ws, "abs_error", ww);
  }
  f.error_image = rd.str(t, "error_image", w);
  if (const json& cf = rd.at(t, "carried_from", w); !cf.is_null()) {
    f.carried = true;
    f.carried_from = rd.str(t, "carried_from", w);
  }
  return f;
}

EvaluatorResult evaluatorFrom(const Reader& rd, const json& j, const std::string& w) {
  EvaluatorResult e;
  e.evaluator = rd.str(j, "evaluator", w);
  const std::string outcome = rd.str(j, "outcome", w);
  const std::optional<Outcome> o = parseOutcome(outcome);
  if (!o) rd.fail(w + "/outcome", "unknown outcome \"" + outcome + "\"");
  e.outcome = *o;
  e.reason = rd.str(j, "reason", w);
  e.deviation = rd.str(j, "deviation", w);
  e.terms = rd.count(j, "terms", w);
  e.max_abs = rd.number(j, "max_abs", w);
  e.max_ulp = rd.number(j, "max_ulp", w);
  e.worst_ratio = rd.number(j, "worst_ratio", w);
  e.setup_ms = rd.number(j, "setup_ms", w);
  e.render_ms = rd.number(j, "render_ms", w);
  e.readback_ms = rd.number(j, "readback_ms", w);
  e.renderer = rd.str(j, "renderer", w);
  e.version = rd.str(j, "version", w);
  e.reduced = rd.str(j, "reduced", w);
  e.reduced_note = rd.str(j, "reduced_note", w);
  e.replay = rd.str(j, "replay", w);
  const json& fs = rd.array(j, "failures", w);
  for (size_t i = 0; i < fs.size(); ++i)
    e.failures.push_back(termFailureFrom(rd, fs[i], w + "/failures/" + std::to_string(i)));
  return e;
}

}  // namespace

json baselineJson(const BaselineComparison& cmp) {
  json b;
  b["new_failures"] = pairsJson(cmp.new_failures);
  b["still_failing"] = pairsJson(cmp.still_failing);
  b["fixed"] = pairsJson(cmp.fixed);
  b["status"] = cmp.new_failures.empty() ? "pass" : "fail";
  return b;
}

json sweepToJson(const SweepResult& r, const SweepRunInfo& info) {
  json root;
  std::map<Outcome, size_t> counts;
  bool failing = false;
  // The renderer and version of each evaluator, from the first case it ran on.
  std::map<std::string, const EvaluatorResult*> first_run;
  for (const CaseOutcome& c : r.cases)
    for (const EvaluatorResult& e : c.evaluators) {
      ++counts[e.outcome];
      failing = failing || failsSweep(e.outcome, info.allow_known_deviations);
      if (!e.renderer.empty() && !first_run.count(e.evaluator)) first_run[e.evaluator] = &e;
    }
  root["status"] = failing ? "fail" : "pass";
  json summary;
  size_t total = 0;
  for (Outcome o : kOutcomes) {
    summary[outcomeName(o)] = counts[o];
    total += counts[o];
  }
  summary["total"] = total;
  root["summary"] = summary;
  root["evaluators"] = json::array();
  for (const std::string& id : r.evaluators) {
    json e;
    e["id"] = id;
    const auto it = first_run.find(id);
    e["renderer"] = it == first_run.end() ? "" : it->second->renderer;
    e["version"] = it == first_run.end() ? "" : it->second->version;
    e["mesa_version"] = mesaVersionOf(e["version"].get<std::string>());
    root["evaluators"].push_back(e);
  }
  json sel;
  sel["include"] = info.include;
  sel["exclude"] = info.exclude;
  sel["case_list"] = info.case_list;
  sel["random"] = info.random;
  sel["seed"] = info.random > 0 ? json(info.seed) : json(nullptr);
  sel["selected_cases"] = info.selected_cases;
  root["selection"] = sel;
  root["shard"] = {{"index", info.shard_index}, {"count", info.shard_count}, {"source", info.shard_source}};
  root["allow_known_deviations"] = info.allow_known_deviations;
  root["tolerance_profile"] = info.tolerance_profile;
  root["baseline"] = info.baseline.empty() ? json(nullptr) : json(info.baseline);
  root["started"] = info.started;
  root["out_dir"] = info.out_dir;
  root["cases"] = json::array();
  for (const CaseOutcome& c : r.cases) {
    json jc;
    jc["name"] = c.name;
    jc["group"] = c.group;
    jc["origin"] = c.origin;
    jc["samples"] = c.samples;
    putNumber(jc, "prepare_ms", c.prepare_ms);
    putNumber(jc, "reference_ms", c.reference_ms);
    putNumber(jc, "wall_ms", c.wall_ms);
    jc["reproducer"] = c.reproducer;
    jc["evaluators"] = json::array();
    for (const EvaluatorResult& e : c.evaluators) jc["evaluators"].push_back(evaluatorJson(e));
    root["cases"].push_back(jc);
  }
  putNumber(root, "wall_ms", r.wall_ms);
  putNumber(root, "total_ms", r.total_ms);
  root["workers_started"] = r.workers_started;
  root["worker_jobs"] = r.worker_jobs;
  return root;
}

SweepDocument sweepFromJson(const json& doc, const std::string& path) {
  const Reader rd(path);
  SweepDocument d;
  if (!doc.is_object()) rd.fail("", "expected a JSON object (a glparity sweep --json document)");
  const int schema = rd.integer(doc, "schema_version", "");
  if (schema != kSweepJsonSchemaVersion)
    rd.fail("/schema_version", "schema version " + std::to_string(schema) + ", this glparity reads " +
                                   std::to_string(kSweepJsonSchemaVersion));
  for (const char* k : {"schema_version", "tool_version", "timestamp", "command", "host"})
    d.provenance[k] = rd.at(doc, k, "");
  SweepResult& r = d.result;
  for (const json& e : rd.array(doc, "evaluators", "")) r.evaluators.push_back(rd.str(e, "id", "/evaluators"));
  const json& sel = rd.at(doc, "selection", "");
  d.info.include = rd.strings(sel, "include", "/selection");
  d.info.exclude = rd.strings(sel, "exclude", "/selection");
  d.info.case_list = rd.str(sel, "case_list", "/selection");
  d.info.random = rd.count(sel, "random", "/selection");
  if (!rd.at(sel, "seed", "/selection").is_null()) d.info.seed = rd.count(sel, "seed", "/selection");
  d.info.selected_cases = rd.count(sel, "selected_cases", "/selection");
  const json& sh = rd.at(doc, "shard", "");
  d.info.shard_index = rd.count(sh, "index", "/shard");
  d.info.shard_count = rd.count(sh, "count", "/shard");
  d.info.shard_source = rd.str(sh, "source", "/shard");
  d.info.allow_known_deviations = rd.boolean(doc, "allow_known_deviations", "");
  d.info.tolerance_profile = rd.str(doc, "tolerance_profile", "");
  if (!rd.at(doc, "baseline", "").is_null()) d.info.baseline = rd.str(doc, "baseline", "");
  d.info.started = rd.str(doc, "started", "");
  d.info.out_dir = rd.str(doc, "out_dir", "");
  d.info.tool_version = rd.str(doc, "tool_version", "");
  d.info.command = rd.str(doc, "command", "");
  d.info.host = rd.str(doc, "host", "");
  const json& cs = rd.array(doc, "cases", "");
  for (size_t i = 0; i < cs.size(); ++i) {
    const std::string w = "/cases/" + std::to_string(i);
    CaseOutcome c;
    c.name = rd.str(cs[i], "name", w);
    c.group = rd.str(cs[i], "group", w);
    c.origin = rd.str(cs[i], "origin", w);
    c.samples = rd.count(cs[i], "samples", w);
    c.prepare_ms = rd.number(cs[i], "prepare_ms", w);
    c.reference_ms = rd.number(cs[i], "reference_ms", w);
    c.wall_ms = rd.number(cs[i], "wall_ms", w);
    c.reproducer = rd.str(cs[i], "reproducer", w);
    const json& es = rd.array(cs[i], "evaluators", w);
    for (size_t k = 0; k < es.size(); ++k)
      c.evaluators.push_back(evaluatorFrom(rd, es[k], w + "/evaluators/" + std::to_string(k)));
    r.cases.push_back(std::move(c));
  }
  r.wall_ms = rd.number(doc, "wall_ms", "");
  r.total_ms = rd.number(doc, "total_ms", "");
  r.workers_started = rd.count(doc, "workers_started", "");
  r.worker_jobs = rd.count(doc, "worker_jobs", "");
  return d;
}

}  // namespace glp::sweep
