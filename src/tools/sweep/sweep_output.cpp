#include "tools/sweep/sweep_output.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "core/errors.hpp"

namespace glp::sweep {
namespace {

std::string num(double v, const char* fmt = "%.3g") {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[48];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

std::string xmlEscape(const std::string& s) {
  std::string o;
  for (unsigned char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default:
        // XML 1.0 allows no control characters but tab, newline and carriage return.
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') o += '?';
        else o += char(c);
    }
  }
  return o;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

const Outcome kOrder[] = {Outcome::Pass,    Outcome::Fail, Outcome::Deviation,     Outcome::Crash,
                          Outcome::Timeout, Outcome::Skip, Outcome::NotApplicable, Outcome::Flake};

/// Every failing term, the images, the reproducers: the body of a JUnit failure.
std::string details(const CaseOutcome& c, const EvaluatorResult& r) {
  std::ostringstream o;
  if (r.failures.empty()) o << r.reason << "\n";
  for (const TermFailure& t : r.failures) {
    o << failureText(t) << "\n";
    if (!t.error_image.empty()) o << "  heat map: " << t.error_image << "\n";
  }
  if (!r.renderer.empty()) o << "renderer: " << r.renderer << "\n";
  if (!c.reproducer.empty()) o << "reproducer: " << c.reproducer << " (glparity run " << c.reproducer << ")\n";
  if (!r.reduced.empty()) o << "reduced: " << r.reduced << "\n";
  if (!r.replay.empty()) o << "replay: " << r.replay << "\n";
  if (!r.reduced_note.empty()) o << r.reduced_note << "\n";
  return o.str();
}

}  // namespace

std::string failureText(const TermFailure& f) {
  static const char kChannels[] = "RGBA";
  std::ostringstream o;
  o << f.term << ": ";
  if (f.nan_count || f.inf_count) {
    // The statistics below are over the finite values only: say so, or a NaN reads as "max |err| 0".
    o << nonFiniteText(f.nan_count, f.inf_count) << "; ";
    if (f.counted)
      o << "worst finite |err| " << num(f.max_abs) << ", tolerance " << num(f.tolerance) << " (" << f.over
        << " sample-channels over, " << f.counted << " samples)";
    else
      o << "no finite value to compare";
  } else {
    o << "max |err| " << num(f.max_abs) << " > tolerance " << num(f.tolerance) << " (" << f.over
      << " sample-channels over, " << f.counted << " samples)";
  }
  if (f.worst.valid)
    o << ", worst pixel (" << f.worst.x << ", " << f.worst.y << ") "
      << (f.worst.channel >= 0 && f.worst.channel < 4 ? kChannels[f.worst.channel] : '?') << " = "
      << num(f.worst.value, "%.6g") << ", reference " << num(f.worst.reference, "%.6g");
  if (f.carried) o << " [carries the NaN/Inf of " << f.carried_from << "]";
  if (!f.deviation.empty()) o << " [known deviation " << f.deviation << "]";
  return o.str();
}

std::string summaryTable(const SweepResult& r) {
  using Counts = std::map<Outcome, size_t>;
  std::vector<std::string> groups;
  std::map<std::string, Counts> by_group, by_evaluator;
  Counts total;
  for (const CaseOutcome& c : r.cases) {
    if (!by_group.count(c.group)) groups.push_back(c.group);
    Counts& g = by_group[c.group];
    for (const EvaluatorResult& e : c.evaluators) {
      ++g[e.outcome];
      ++by_evaluator[e.evaluator][e.outcome];
      ++total[e.outcome];
    }
  }
  std::ostringstream o;
  char line[256];
  auto row = [&](const std::string& name, Counts& k) {
    size_t sum = 0;
    for (Outcome x : kOrder) sum += k[x];
    std::snprintf(line, sizeof line, "%-32s %7zu %7zu %9zu %6zu %7zu %6zu %6zu %6zu %7zu\n", name.c_str(),
                  k[Outcome::Pass], k[Outcome::Fail], k[Outcome::Deviation], k[Outcome::Crash], k[Outcome::Timeout],
                  k[Outcome::Skip], k[Outcome::NotApplicable], k[Outcome::Flake], sum);
    o << line;
  };
  std::snprintf(line, sizeof line, "%-32s %7s %7s %9s %6s %7s %6s %6s %6s %7s\n", "group (case x evaluator)", "pass",
                "fail", "deviation", "crash", "timeout", "skip", "n/a", "flake", "total");
  o << line;
  for (const std::string& g : groups) row(g, by_group[g]);
  o << "\n";
  std::snprintf(line, sizeof line, "%-32s %7s %7s %9s %6s %7s %6s %6s %6s %7s\n", "evaluator", "pass", "fail",
                "deviation", "crash", "timeout", "skip", "n/a", "flake", "total");
  o << line;
  for (const std::string& e : r.evaluators) row(e, by_evaluator[e]);
  row("all", total);
  return o.str();
}

std::string junitXml(const SweepResult& r, const SweepRunInfo& info) {
  struct Suite {
    std::ostringstream body;
    size_t tests = 0, failures = 0, errors = 0, skipped = 0;
    double time_s = 0;
  };
  std::vector<std::string> order;
  std::map<std::string, Suite> suites;
  size_t tests = 0, failures = 0, errors = 0, skipped = 0;
  double time_s = 0;
  // Renderer and GL version of each evaluator, from the first case it ran on.
  std::map<std::string, std::pair<std::string, std::string>> gl_of;
  for (const CaseOutcome& c : r.cases) {
    if (!suites.count(c.group)) order.push_back(c.group);
    Suite& s = suites[c.group];
    for (const EvaluatorResult& e : c.evaluators) {
      if (!e.renderer.empty() && !gl_of.count(e.evaluator)) gl_of[e.evaluator] = {e.renderer, e.version};
      // Rounded once, to what is written: the sums below then add up to what a reader adds.
      const double t = std::round((e.setup_ms + e.render_ms + e.readback_ms) * 10) / 10000;
      s.time_s += t;
      ++s.tests;
      s.body << "    <testcase classname=\"glparity." << xmlEscape(c.group) << "\" name=\"" << xmlEscape(c.name)
             << " [" << xmlEscape(e.evaluator) << "]\" time=\"" << num(t, "%.4f") << "\"";
      switch (e.outcome) {
        case Outcome::Pass: s.body << "/>\n"; continue;
        case Outcome::Flake:
          // Passes, as the JUnit readers that know flakes (Maven surefire's form) show it.
          s.body << ">\n      <flakyFailure type=\"flake\" message=\"" << xmlEscape(e.reason) << "\">"
                 << xmlEscape(details(c, e)) << "</flakyFailure>\n";
          break;
        case Outcome::Skip:
        case Outcome::NotApplicable:
          ++s.skipped;
          s.body << ">\n      <skipped message=\"" << xmlEscape(outcomeName(e.outcome) + ": " + e.reason) << "\"/>\n";
          break;
        case Outcome::Crash:
        case Outcome::Timeout:
          ++s.errors;
          s.body << ">\n      <error type=\"" << outcomeName(e.outcome) << "\" message=\"" << xmlEscape(e.reason)
                 << "\">" << xmlEscape(details(c, e)) << "</error>\n";
          break;
        case Outcome::Fail:
        case Outcome::Deviation: {
          ++s.failures;
          std::string message =
              e.outcome == Outcome::Deviation ? "known deviation " + e.deviation + ": " + e.reason : e.reason;
          // The term's diff image (heat map), when one was written, in the message itself.
          if (const TermFailure* h = headlineFailure(e); h && !h->error_image.empty())
            message += "; heat map " + h->error_image;
          s.body << ">\n      <failure type=\"" << outcomeName(e.outcome) << "\" message=\"" << xmlEscape(message)
                 << "\">" << xmlEscape(details(c, e)) << "</failure>\n";
          break;
        }
      }
      s.body << "    </testcase>\n";
    }
  }
  for (const std::string& g : order) {
    tests += suites[g].tests;
    failures += suites[g].failures;
    errors += suites[g].errors;
    skipped += suites[g].skipped;
    time_s += suites[g].time_s;
  }
  // The JUnit schema's timestamp has no zone: the UTC time without its "Z".
  std::string timestamp = info.started;
  if (!timestamp.empty() && timestamp.back() == 'Z') timestamp.pop_back();
  std::ostringstream props;
  auto prop = [&](const std::string& name, const std::string& value) {
    props << "      <property name=\"" << xmlEscape(name) << "\" value=\"" << xmlEscape(value) << "\"/>\n";
  };
  if (!info.tool_version.empty()) prop("glparity.tool_version", info.tool_version);
  if (!info.command.empty()) prop("glparity.command", info.command);
  if (!info.started.empty()) prop("glparity.started_utc", info.started);
  prop("glparity.wall_s", num(r.total_ms / 1000, "%.3f"));
  prop("glparity.tolerance_profile", info.tolerance_profile);
  if (info.random > 0) prop("glparity.seed", std::to_string(info.seed));
  prop("glparity.shard", std::to_string(info.shard_index) + "/" + std::to_string(info.shard_count) +
                             (info.shard_source.empty() ? "" : " (" + info.shard_source + ")"));
  for (const std::string& id : r.evaluators) {
    const auto it = gl_of.find(id);
    if (it == gl_of.end()) continue;
    prop("glparity.renderer." + id, it->second.first);
    prop("glparity.gl_version." + id, it->second.second);
  }
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites name=\"glparity sweep\" tests=\"" << tests << "\" failures=\"" << failures << "\" errors=\""
    << errors << "\" skipped=\"" << skipped << "\" time=\"" << num(time_s, "%.4f") << "\"";
  if (!timestamp.empty()) o << " timestamp=\"" << timestamp << "\"";
  o << ">\n";
  for (const std::string& g : order) {
    Suite& s = suites[g];
    o << "  <testsuite name=\"" << xmlEscape(g) << "\" tests=\"" << s.tests << "\" failures=\"" << s.failures
      << "\" errors=\"" << s.errors << "\" skipped=\"" << s.skipped << "\" time=\"" << num(s.time_s, "%.4f") << "\"";
    if (!timestamp.empty()) o << " timestamp=\"" << timestamp << "\"";
    if (!info.host.empty()) o << " hostname=\"" << xmlEscape(info.host) << "\"";
    o << ">\n    <properties>\n" << props.str() << "    </properties>\n" << s.body.str() << "  </testsuite>\n";
  }
  o << "</testsuites>\n";
  return o.str();
}

std::string csvText(const SweepResult& r) {
  std::ostringstream o;
  o << "case,group,evaluator,outcome,deviation,failing_terms,worst_term,max_abs,tolerance,max_ulp,worst_ratio,"
       "over,counted,nan,inf,worst_x,worst_y,worst_channel,worst_value,worst_reference,samples,terms,"
       "prepare_ms,reference_ms,case_wall_ms,setup_ms,render_ms,readback_ms,renderer,reproducer,reduced,reason\n";
  static const char kChannels[] = "RGBA";
  for (const CaseOutcome& c : r.cases)
    for (const EvaluatorResult& e : c.evaluators) {
      std::string terms;
      for (const TermFailure& t : e.failures) terms += (terms.empty() ? "" : " ") + t.term;
      const TermFailure* w = headlineFailure(e);
      o << csvField(c.name) << "," << csvField(c.group) << "," << csvField(e.evaluator) << ","
        << outcomeName(e.outcome) << "," << csvField(e.deviation) << "," << csvField(terms) << ","
        << (w ? csvField(w->term) : "") << "," << num(w ? w->max_abs : e.max_abs, "%.6g") << ","
        << (w ? num(w->tolerance, "%.6g") : "") << "," << num(w ? w->max_ulp : e.max_ulp, "%.6g") << ","
        << num(e.worst_ratio, "%.6g") << "," << (w ? std::to_string(w->over) : "") << ","
        << (w ? std::to_string(w->counted) : "") << "," << (w ? std::to_string(w->nan_count) : "") << ","
        << (w ? std::to_string(w->inf_count) : "") << ",";
      if (w && w->worst.valid)
        o << w->worst.x << "," << w->worst.y << ","
          << (w->worst.channel >= 0 && w->worst.channel < 4 ? std::string(1, kChannels[w->worst.channel]) : "") << ","
          << num(w->worst.value, "%.9g") << "," << num(w->worst.reference, "%.9g") << ",";
      else
        o << ",,,,,";
      o << c.samples << "," << e.terms << "," << num(c.prepare_ms, "%.3f") << "," << num(c.reference_ms, "%.3f") << ","
        << num(c.wall_ms, "%.3f") << "," << num(e.setup_ms, "%.3f") << "," << num(e.render_ms, "%.3f") << ","
        << num(e.readback_ms, "%.3f") << "," << csvField(e.renderer) << "," << csvField(c.reproducer) << ","
        << csvField(e.reduced) << "," << csvField(e.outcome == Outcome::Pass ? "" : e.reason) << "\n";
    }
  return o.str();
}

std::string failuresText(const SweepResult& r) {
  std::ostringstream o;
  o << "# glparity sweep failures (give this file to --baseline): case, evaluator, outcome, detail; tab-separated\n";
  for (const CaseOutcome& c : r.cases)
    for (const EvaluatorResult& e : c.evaluators) {
      if (!failsSweep(e.outcome, false)) continue;
      std::string detail = e.outcome == Outcome::Deviation ? e.deviation
                           : e.failures.empty()            ? e.reason
                                                           : headlineFailure(e)->term;
      for (char& ch : detail)
        if (ch == '\t' || ch == '\n' || ch == '\r') ch = ' ';
      o << c.name << "\t" << e.evaluator << "\t" << outcomeName(e.outcome) << "\t" << detail << "\n";
    }
  return o.str();
}

std::vector<FailureEntry> parseFailures(const std::string& text, const std::string& path) {
  std::vector<FailureEntry> out;
  std::istringstream in(text);
  std::string line;
  for (size_t n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    size_t start = 0;
    for (;;) {
      const size_t tab = line.find('\t', start);
      f.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
      if (tab == std::string::npos) break;
      start = tab + 1;
    }
    if (f.size() < 3 || f[0].empty() || f[1].empty())
      throw InputError(path, "line " + std::to_string(n),
                       "expected case, evaluator, outcome[, detail] separated by tabs (a glparity sweep failures file)");
    out.push_back({f[0], f[1], f[2], f.size() > 3 ? f[3] : ""});
  }
  return out;
}

BaselineComparison compareWithBaseline(const SweepResult& r, const std::vector<FailureEntry>& baseline,
                                       bool allow_known_deviations) {
  std::set<std::pair<std::string, std::string>> before;
  for (const FailureEntry& e : baseline) before.insert({e.case_name, e.evaluator});
  BaselineComparison cmp;
  for (const CaseOutcome& c : r.cases)
    for (const EvaluatorResult& e : c.evaluators) {
      const std::pair<std::string, std::string> key{c.name, e.evaluator};
      const bool was = before.count(key) > 0;
      if (failsSweep(e.outcome, allow_known_deviations)) (was ? cmp.still_failing : cmp.new_failures).push_back(key);
      else if (was && e.outcome == Outcome::Pass) cmp.fixed.push_back(key);
    }
  return cmp;
}

}  // namespace glp::sweep
