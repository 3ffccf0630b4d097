// The short text report `glparity run` prints by default (report.hpp formatSummaryReport).
#include <algorithm>
#include <map>
#include <sstream>

#include "core/format.hpp"
#include "report/report.hpp"

namespace glp {

namespace {

constexpr size_t kWidth = 120;         // no line is wider (code points)
constexpr size_t kMaxFailureLines = 15;

std::string num(double v, const char* f = "%.3g") { return fmt::formatted(v, f); }

/// Code points of UTF-8 text.
size_t width(const std::string& s) {
  size_t n = 0;
  for (unsigned char ch : s) n += (ch & 0xC0) != 0x80;
  return n;
}

/// `s` cut to `w` code points, the last one "…" when cut.
std::string fit(const std::string& s, size_t w) {
  if (width(s) <= w) return s;
  std::string r;
  size_t n = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(s[i]);
    if ((ch & 0xC0) != 0x80) {
      if (n + 1 == w) break;
      ++n;
    }
    r += s[i];
  }
  return r + "…";
}

std::string pad(const std::string& s, size_t w) {
  const std::string f = fit(s, w);
  return f + std::string(w + 1 - width(f), ' ');
}

/// `text` wrapped at kWidth (its leading spaces kept), continuation lines indented by
/// `indent` spaces; a word longer than a line is cut (fit).
std::string wrap(const std::string& text, size_t indent) {
  const size_t lead = text.find_first_not_of(' ');
  std::istringstream words(lead == std::string::npos ? std::string() : text.substr(lead));
  std::string word, out;
  std::string line(lead == std::string::npos ? 0 : lead, ' ');
  bool empty = true;
  while (words >> word) {
    if (!empty && width(line) + 1 + width(word) > kWidth) {
      out += line + "\n";
      line = std::string(indent, ' ');
      empty = true;
    }
    line += (empty ? "" : " ") + word;
    empty = false;
  }
  return out + fit(line, kWidth) + "\n";
}

/// How much of its tolerance a compared term uses: max over its channels of
/// max |error| / tolerance (0 when exact; infinite where the tolerance is 0).
double toleranceUsed(const TermComparison& r) {
  double u = 0;
  for (int c = 0; c < r.channel_count && c < 4; ++c) {
    const double e = r.channels[size_t(c)].max_abs, t = r.tolerance.abs[size_t(c)];
    if (e > 0) u = std::max(u, t > 0 ? e / t : INFINITY);
  }
  return u;
}

/// "2 pass, 1 n/a": how many cases gave each outcome.
std::string countsText(const std::map<Outcome, size_t>& n) {
  std::string s;
  for (auto [o, k] : n) s += (s.empty() ? "" : ", ") + std::to_string(k) + " " + outcomeName(o);
  return s;
}

/// An evaluator's verdict over the cases: fail (or crash, timeout) if any case gave it,
/// else deviation, else pass if any passed, else skip / n/a.
Outcome evaluatorVerdict(const std::map<Outcome, size_t>& n) {
  for (Outcome o : {Outcome::Crash, Outcome::Timeout, Outcome::Fail, Outcome::Deviation, Outcome::Pass, Outcome::Skip})
    if (n.count(o)) return o;
  return Outcome::NotApplicable;
}

}  // namespace

std::string colorOutcome(Outcome o, const std::string& text, bool color) {
  if (!color) return text;
  const char* code = o == Outcome::Pass                                   ? "32"    // green
                     : isFailure(o)                                       ? "1;31"  // bold red
                     : o == Outcome::Deviation || o == Outcome::Flake     ? "35"    // magenta
                                                                          : "33";   // yellow: skip, n/a
  return std::string("\x1b[") + code + "m" + text + "\x1b[0m";
}

std::string formatSummaryReport(const std::vector<CaseResult>& cases, bool color) {
  std::ostringstream o;
  o << "glparity: GL 2.1 §2.14.1 lighting, term by term, against a double reference "
       "(--verbose: every term × evaluator)\n";
  // The default profile adds nothing, so that the default report stays what it was.
  if (!cases.empty() && cases.front().tolerance_profile != "strict")
    o << "tolerance profile: " << cases.front().tolerance_profile << " (docs/tolerance-profiles.md)\n";
  o << "\n";
  // One line per evaluator, over every case.
  struct Row {
    std::string id;
    std::map<Outcome, size_t> cases;
    const TermComparison* worst = nullptr;
    const CaseResult* worst_case = nullptr;
    double used = -1;
    std::vector<std::string> deviations;
  };
  std::vector<Row> rows;
  auto rowOf = [&](const std::string& id) -> Row& {
    for (Row& r : rows)
      if (r.id == id) return r;
    rows.push_back(Row{id, {}, nullptr, nullptr, -1, {}});
    return rows.back();
  };
  for (const CaseResult& c : cases) {
    for (const BackendStatus& b : c.backends) ++rowOf(b.id).cases[b.status];
    for (const TermComparison& r : c.results) {
      if (!wasCompared(r.status)) continue;
      Row& row = rowOf(r.backend);
      const double u = toleranceUsed(r);
      if (u > row.used) {
        row.used = u;
        row.worst = &r;
        row.worst_case = &c;
      }
      if (!r.deviation.empty() && std::find(row.deviations.begin(), row.deviations.end(), r.deviation) == row.deviations.end())
        row.deviations.push_back(r.deviation);
    }
  }
  size_t id_w = 9;
  for (const Row& r : rows) id_w = std::max(id_w, width(r.id));
  id_w = std::min<size_t>(id_w, 52);
  o << cases.size() << (cases.size() == 1 ? " case" : " cases") << ", " << rows.size() << " evaluators\n";
  o << pad("evaluator", id_w) << pad("result", 9) << pad("cases", 18) << "worst term: error / tolerance"
    << (cases.size() > 1 ? " (case)" : "") << "\n";
  for (const Row& r : rows) {
    const Outcome verdict = evaluatorVerdict(r.cases);
    const std::string name = outcomeName(verdict);
    std::string line = pad(r.id, id_w) + name + std::string(9 + 1 - name.size(), ' ') + pad(countsText(r.cases), 18);
    if (r.worst)
      line += r.worst->term.label() + " " + num(r.used, "%.2g") + (cases.size() > 1 ? " (" + r.worst_case->scene_name + ")" : "");
    else
      line += "-";
    for (const std::string& d : r.deviations) line += "; deviation " + d;
    line = fit(line, kWidth);
    // The colour goes around the verdict after the line is laid out (escapes have no width).
    const size_t at = pad(r.id, id_w).size();
    if (color && line.compare(at, name.size(), name) == 0)
      line = line.substr(0, at) + colorOutcome(verdict, name, true) + line.substr(at + name.size());
    o << line << "\n";
  }

  // What did not run, or could not express the scene: one line per reason.
  std::map<std::pair<std::string, std::string>, std::pair<std::vector<std::string>, std::vector<std::string>>> notRun;
  for (const CaseResult& c : cases)
    for (const BackendStatus& b : c.backends) {
      if (b.status != Outcome::Skip && b.status != Outcome::NotApplicable && b.status != Outcome::Crash &&
          b.status != Outcome::Timeout)
        continue;
      auto& [ids, names] = notRun[{outcomeName(b.status), b.reason}];
      if (std::find(ids.begin(), ids.end(), b.id) == ids.end()) ids.push_back(b.id);
      if (std::find(names.begin(), names.end(), c.scene_name) == names.end()) names.push_back(c.scene_name);
    }
  if (!notRun.empty()) o << "\n";
  for (const auto& [key, who] : notRun) {
    const auto& [ids, names] = who;
    std::string evaluators, where;
    for (const std::string& id : ids) evaluators += (evaluators.empty() ? "" : ", ") + id;
    where = names.size() == cases.size() ? std::string("every case")
            : names.size() == 1          ? names.front()
                                         : std::to_string(names.size()) + " cases";
    o << wrap(key.first + " on " + where + (key.second.empty() ? "" : " (" + key.second + ")") + ": " + evaluators, 4);
  }

  // Every failing term × evaluator, worst first, up to kMaxFailureLines.
  struct Failing {
    const CaseResult* c;
    const TermComparison* r;
    double used;
  };
  std::vector<Failing> failing;
  for (const CaseResult& c : cases)
    for (const TermComparison& r : c.results)
      if (isFailure(r.status) || r.status == Outcome::Deviation) failing.push_back({&c, &r, toleranceUsed(r)});
  std::stable_sort(failing.begin(), failing.end(), [](const Failing& a, const Failing& b) { return a.used > b.used; });
  if (!failing.empty()) o << "\nfailing (case, evaluator, term: max |error| against the tolerance, worst pixel):\n";
  for (size_t k = 0; k < failing.size() && k < kMaxFailureLines; ++k) {
    const TermComparison& r = *failing[k].r;
    std::string line = "  " + failing[k].c->scene_name + " " + r.backend + " " + r.term.label() + ": ";
    if (wasCompared(r.status) && r.worst.valid)
      line += num(r.max_abs) + " vs " + num(r.tolerance.maxAbs()) + " (" + num(failing[k].used, "%.3g") + "x) at (" +
              std::to_string(r.worst.x) + "," + std::to_string(r.worst.y) + ")";
    else
      line += r.reason;
    if (!r.deviation.empty()) line += " [known deviation " + r.deviation + "]";
    o << wrap(line, 4);
  }
  if (failing.size() > kMaxFailureLines)
    o << "  ... and " << failing.size() - kMaxFailureLines << " more (--verbose, or --json)\n";

  bool first_warning = true;
  for (const CaseResult& c : cases)
    for (const std::string& w : exclusionWarnings(c)) {
      if (first_warning) o << "\n";
      first_warning = false;
      o << wrap(c.scene_name + ": " + w, 4);
    }
  o << "\n";
  return o.str();
}

}  // namespace glp
