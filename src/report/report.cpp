#include "report/report.hpp"
#include "core/provenance.hpp"
#include "report/json_number.hpp"
#include "core/format.hpp"
#include "core/errors.hpp"
#include "judge/tolerance_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace glp {

namespace {

using nlohmann::json;

std::string num(double v, const char* f = "%.3g") { return fmt::formatted(v, f); }

const char* kChannelNames = "RGBA";

json worstJson(const WorstSample& w) {
  if (!w.valid) return nullptr;
  json j;
  j["sample"] = w.sample;
  j["x"] = w.x;
  j["y"] = w.y;
  j["channel"] = std::string(1, kChannelNames[w.channel]);
  putNumber(j, "value", w.value);
  putNumber(j, "reference", w.reference);
  putNumber(j, "abs_error", w.abs_error);
  j["light"] = w.light >= 0 ? json(w.light) : json(nullptr);
  if (w.has_diagnostics) {
    putNumber(j, "n_dot_vp", w.n_dot_vp);
    putNumber(j, "n_dot_h", w.n_dot_h);
    putNumber(j, "spot_cos", w.spot_cos);
  } else {
    j["n_dot_vp"] = nullptr;
    j["n_dot_h"] = nullptr;
    j["spot_cos"] = nullptr;
  }
  return j;
}

json channelJson(const ChannelStats& c, char name, double peak) {
  json j;
  j["channel"] = std::string(1, name);
  putNumber(j, "max_abs", c.max_abs);
  putNumber(j, "rms", c.rms);
  putNumber(j, "max_ulp", c.max_ulp);
  putNumber(j, "max_steps8", c.max_steps8);
  putNumber(j, "tolerance", c.tolerance);
  putNumber(j, "peak", peak);
  j["counted"] = c.counted;
  j["over"] = c.over;
  j["nan_count"] = c.nan_count;
  j["inf_count"] = c.inf_count;
  j["ambiguous"] = c.ambiguous;
  j["undefined"] = c.undefined;
  j["worst"] = worstJson(c.worst);
  return j;
}

const BackendStatus* findBackend(const CaseResult& c, const std::string& id) {
  for (const BackendStatus& b : c.backends)
    if (b.id == id) return &b;
  return nullptr;
}

std::string pad(const std::string& s, size_t w) {
  return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' ');
}

std::string worstText(const WorstSample& w) {
  if (!w.valid) return "-";
  std::string s = "(" + std::to_string(w.x) + "," + std::to_string(w.y) + ")." + kChannelNames[w.channel] +
                  " " + num(w.value, "%.7g") + " vs " + num(w.reference, "%.7g");
  if (w.has_diagnostics)
    s += " L" + std::to_string(w.light) + " n.VP=" + num(w.n_dot_vp, "%.4g") + " n.h=" + num(w.n_dot_h, "%.4g");
  return s;
}

std::string percent(double fraction) {
  if (fraction <= 0) return "0%";
  char b[32];
  std::snprintf(b, sizeof b, "%.2g%%", 100 * fraction);
  return b;
}

}  // namespace

std::vector<std::string> exclusionWarnings(const CaseResult& c) {
  // The exclusion comes from the reference's geometry, so evaluators share it: one line per
  // term and (count, reasons), naming every evaluator it holds for.
  struct Group {
    const TermComparison* first;
    std::string evaluators;
  };
  std::vector<Group> groups;
  for (const TermComparison& r : c.results) {
    if (!(r.status == Outcome::Pass || r.status == Outcome::Fail)) continue;
    if (!(r.excludedFraction() > kExcludedWarningFraction)) continue;
    Group* g = nullptr;
    for (Group& x : groups)
      if (x.first->term == r.term && x.first->ambiguous == r.ambiguous && x.first->samples == r.samples &&
          x.first->ambiguous_bits == r.ambiguous_bits)
        g = &x;
    if (g) g->evaluators += ", " + r.backend;
    else groups.push_back({&r, r.backend});
  }
  std::vector<std::string> out;
  for (const Group& g : groups) {
    const TermComparison& r = *g.first;
    char b[32];
    std::snprintf(b, sizeof b, "%.2g", 100 * r.excludedFraction());
    out.push_back("warning: " + r.term.label() + " excludes " + b + " % of its samples on " + g.evaluators + " (" +
                  std::to_string(r.ambiguous) + " of " + std::to_string(r.samples) +
                  "; reasons: " + (r.ambiguous_bits ? ambiguityReason(r.ambiguous_bits) : "unknown") + ")");
  }
  return out;
}

std::vector<std::string> failureListing(const CaseResult& c, const std::string& backend_id) {
  std::vector<size_t> failing;
  for (size_t k = 0; k < c.results.size(); ++k)
    if (c.results[k].backend == backend_id && c.results[k].status == Outcome::Fail) failing.push_back(k);
  if (failing.empty()) return {};
  const NonFiniteOrigin nf = nonFiniteOrigin(c.results, backend_id);
  const auto in = [](const std::vector<size_t>& v, size_t k) { return std::find(v.begin(), v.end(), k) != v.end(); };
  std::vector<size_t> order = nf.origin;
  for (size_t k : failing)
    if (!in(order, k) && !in(nf.carriers, k)) order.push_back(k);
  for (size_t k : nf.carriers)
    if (!in(order, k)) order.push_back(k);
  std::vector<std::string> out;
  if (nf.any) out.push_back(nf.text);
  for (size_t k : order) {
    const TermComparison& r = c.results[k];
    // A known deviation's reason is its whole description (in the table row): its name suffices here.
    std::string line = r.term.label() + ": " + (r.deviation.empty() ? r.reason : "known deviation " + r.deviation);
    if (nf.attributed && in(nf.carriers, k)) line += " [carries the NaN/Inf of " + nf.origin_name + "]";
    out.push_back(line);
  }
  return out;
}

std::string errorScaleDescription() {
  return "error heat map: e = max over RGB |evaluator - reference| / tolerance of that channel,"
         " OpenImageIO's magma colour map on a log10 scale from e <= 0.001 (black) through e = 1"
         " (the tolerance, 3/5 along the bar) to e >= 100 (pale yellow); cyan: NaN/Inf where the"
         " reference is finite; green: excluded (near a step, or unspecified); grey: no sample;"
         " small maps enlarged by an integer factor (nearest neighbour), the colour bar below";
}

std::string formatTextReport(const std::vector<CaseResult>& cases, bool with_verdict) {
  std::ostringstream o;
  o << "glparity: GL 2.1 §2.14.1 lighting, term by term, against a double reference\n";
  o << "tolerance: " << profileSummaryOf(cases) << "\n";
  for (const CaseResult& c : cases) {
    o << "\nscene " << c.scene_name << " (" << c.scene_path << "), model " << c.model << ", " << c.samples
      << " samples";
    if (c.width) o << ", " << c.width << "x" << c.height;
    o << ", reference " << num(c.reference_ms, "%.1f") << " ms: " << caseStatusName(c) << "\n";
    static const size_t w[] = {22, 6, 22, 5, 10, 10, 10, 8, 12, 8, 8, 10};
    const char* head[] = {"term", "light", "evaluator", "stat", "max_abs", "rms", "max_ulp", "8bit",
                          "over/ambig", "excl", "nan/inf", "tolerance"};
    for (size_t k = 0; k < 12; ++k) o << pad(head[k], w[k]);
    o << "worst pixel\n";
    for (const TermComparison& r : c.results) {
      const bool compared = r.status == Outcome::Pass || r.status == Outcome::Fail;
      const std::string cells[] = {
          r.term.label(),
          r.term.light >= 0 ? std::to_string(r.term.light) : "-",
          r.backend,
          outcomeName(r.status),
          compared ? num(r.max_abs) : "-",
          compared ? num(r.rms) : "-",
          compared ? num(r.max_ulp, "%.4g") : "-",
          compared ? num(r.max_steps8, "%.2g") : "-",
          compared ? std::to_string(r.over) + "/" + std::to_string(r.ambiguous) : "-",
          compared ? percent(r.excludedFraction()) : "-",
          compared ? std::to_string(r.nan_count) + "/" + std::to_string(r.inf_count) : "-",
          num(r.tolerance.maxAbs()),
      };
      for (size_t k = 0; k < 12; ++k) o << pad(cells[k], w[k]);
      o << (compared ? worstText(r.worst) : r.reason);
      if (r.status == Outcome::Fail && !r.reason.empty()) o << "  [" << r.reason << "]";
      o << "\n";
    }
    for (const std::string& warning : exclusionWarnings(c)) o << warning << "\n";
    for (const BackendStatus& b : c.backends) {
      const std::vector<std::string> failures = failureListing(c, b.id);
      if (failures.empty()) continue;
      o << "failures on " << b.id << ":\n";
      for (const std::string& f : failures) o << "  " << f << "\n";
    }
    o << "evaluators:\n";
    for (const BackendStatus& b : c.backends) {
      o << "  " << pad(b.id, 22) << pad(outcomeName(b.status), 5);
      if (b.available && (b.status == Outcome::Pass || b.status == Outcome::Fail))
        o << b.renderer << (b.version.empty() ? "" : " / " + b.version) << "; setup " << num(b.setup_ms, "%.1f")
          << " ms, render " << num(b.render_ms, "%.1f") << " ms, readback " << num(b.readback_ms, "%.1f") << " ms";
      if (!b.reason.empty()) o << (b.available ? "; " : "") << b.reason;
      o << "\n";
    }
  }
  if (with_verdict) o << "\noverall: " << overallStatusName(cases) << "\n";
  return o.str();
}

std::string profileSummaryOf(const std::vector<CaseResult>& cases) {
  if (cases.empty()) return toleranceModelSummary();
  try {
    return toleranceProfileSummary(parseToleranceProfile(cases.front().tolerance_profile));
  } catch (const InputError&) {
    return toleranceModelSummary();
  }
}

void putProvenance(json& root, int schema_version) {
  root["schema_version"] = schema_version;
  root["tool_version"] = toolVersion();
  root["timestamp"] = utcTimestamp();
  root["command"] = commandLine();
  root["host"] = hostName();
}

json toJson(const std::vector<CaseResult>& cases) {
  json root;
  root["status"] = overallStatusName(cases);
  root["scene"] = cases.empty() ? json(nullptr) : json(cases.front().scene_path);
  root["tolerance_model"] = profileSummaryOf(cases);
  root["tolerance_profile"] = cases.empty() ? std::string("strict") : cases.front().tolerance_profile;
  root["error_scale"] = errorScaleDescription();
  root["warnings"] = json::array();
  for (const CaseResult& c : cases)
    for (const std::string& w : exclusionWarnings(c)) root["warnings"].push_back(c.scene_name + ": " + w);
  root["cases"] = json::array();
  root["backends"] = json::array();
  root["results"] = json::array();
  for (const CaseResult& c : cases) {
    json jc;
    jc["scene"] = c.scene_name;
    jc["scene_path"] = c.scene_path;
    jc["model"] = c.model;
    jc["samples"] = c.samples;
    jc["width"] = c.width;
    jc["height"] = c.height;
    putNumber(jc, "reference_ms", c.reference_ms);
    jc["status"] = caseStatusName(c);
    jc["images_dir"] = c.images_dir.empty() ? json(nullptr) : json(c.images_dir);
    root["cases"].push_back(jc);
    for (const BackendStatus& b : c.backends) {
      json jb;
      jb["scene"] = c.scene_name;
      jb["id"] = b.id;
      jb["description"] = b.description;
      jb["renderer"] = b.renderer;
      jb["mesa_version"] = mesaVersionOf(b.version);
      jb["version"] = b.version;
      jb["available"] = b.available;
      jb["reason"] = b.reason.empty() ? json(nullptr) : json(b.reason);
      jb["status"] = outcomeName(b.status);
      jb["readback_bits"] = b.readback_bits;
      putNumber(jb, "setup_ms", b.setup_ms);
      putNumber(jb, "render_ms", b.render_ms);
      putNumber(jb, "readback_ms", b.readback_ms);
      const NonFiniteOrigin nf = nonFiniteOrigin(c.results, b.id);
      jb["nonfinite_origin"] = nf.any ? json(nf.text) : json(nullptr);
      root["backends"].push_back(jb);
    }
    for (const TermComparison& r : c.results) {
      json j;
      j["scene"] = c.scene_name;
      j["term"] = r.term.kindName();
      j["label"] = r.term.label();
      j["light"] = r.term.light >= 0 ? json(r.term.light) : json(nullptr);
      j["model"] = c.model;
      j["backend"] = r.backend;
      j["status"] = outcomeName(r.status);
      j["reason"] = r.reason.empty() ? json(nullptr) : json(r.reason);
      j["deviation"] = r.deviation.empty() ? json(nullptr) : json(r.deviation);
      j["samples"] = r.samples;
      putNumber(j, "excluded_fraction", r.excludedFraction());
      j["ambiguous_reasons"] = r.ambiguous_bits ? json(ambiguityReason(r.ambiguous_bits)) : json(nullptr);
      const bool compared = r.status == Outcome::Pass || r.status == Outcome::Fail;
      if (compared) {
        putNumber(j, "max_abs", r.max_abs);
        putNumber(j, "rms", r.rms);
        putNumber(j, "max_ulp", r.max_ulp);
        putNumber(j, "max_steps8", r.max_steps8);
      } else {
        for (const char* k : {"max_abs", "rms", "max_ulp", "max_steps8"}) j[k] = nullptr;
      }
      j["over"] = r.over;
      j["nan_count"] = r.nan_count;
      j["inf_count"] = r.inf_count;
      j["ambiguous"] = r.ambiguous;
      j["undefined"] = r.undefined;
      putNumber(j, "tolerance", r.tolerance.maxAbs());
      j["tolerance_derivation"] = r.tolerance.derivation;
      j["tolerance_profile"] = r.tolerance.profile;
      const BackendStatus* b = findBackend(c, r.backend);
      // The evaluator's time for the whole case (all passes), not per term.
      if (b) putNumber(j, "time_ms", b->setup_ms + b->render_ms + b->readback_ms);
      else j["time_ms"] = nullptr;
      j["worst"] = compared ? worstJson(r.worst) : json(nullptr);
      j["channels"] = json::array();
      for (int ch = 0; ch < r.channel_count; ++ch)
        j["channels"].push_back(channelJson(r.channels[ch], kChannelNames[ch], r.tolerance.peak[ch]));
      root["results"].push_back(j);
    }
  }
  return root;
}

}  // namespace glp
