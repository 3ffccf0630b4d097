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

/// `text` wrapped at kWidth, continuation lines indented by `indent` spaces.
std::string wrap(const std::string& text, size_t indent) {
  std::istringstream words(text);
  std::string word, line, out;
  while (words >> word) {
    if (!line.empty() && width(line) + 1 + width(word) > kWidth) {
      out += line + "\n";
      line = std::string(indent, ' ') + word;
    } else {
      line += (line.empty() || line.back() == ' ' ? "" : " ") + word;
    }
  }
  return out + line + "\n";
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

std::string countsText(const CaseResult& c) {
  std::map<Outcome, size_t> n;
  for (const BackendStatus& b : c.backends) ++n[b.status];
  std::string s;
  for (auto [o, k] : n) s += (s.empty() ? "" : ", ") + std::to_string(k) + " " + outcomeName(o);
  return s;
}

}  // namespace

std::string formatSummaryReport(const std::vector<CaseResult>& cases) {
  std::ostringstream o;
  o << "glparity: GL 2.1 §2.14.1 lighting, term by term, against a double reference "
       "(--verbose: every term × evaluator)\n\n";
  size_t name_w = 4;
  for (const CaseResult& c : cases) name_w = std::max(name_w, width(c.scene_name));
  name_w = std::min<size_t>(name_w, 36);
  o << pad("case", name_w) << pad("samples", 7) << pad("result", 9) << pad("evaluators", 24)
    << "closest to its tolerance (error / tolerance)\n";
  for (const CaseResult& c : cases) {
    const TermComparison* closest = nullptr;
    double used = -1;
    for (const TermComparison& r : c.results)
      if (r.status == Outcome::Pass && toleranceUsed(r) > used) {
        used = toleranceUsed(r);
        closest = &r;
      }
    std::string line = pad(c.scene_name, name_w);
    const std::string samples = std::to_string(c.samples);
    line += std::string(samples.size() < 7 ? 7 - samples.size() : 0, ' ') + samples + " ";
    line += pad(caseStatusName(c), 9) + pad(countsText(c), 24);
    line += closest ? closest->backend + " " + closest->term.label() + " " + num(used, "%.2g") : "-";
    o << fit(line, kWidth) << "\n";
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
    o << fit(line, kWidth) << "\n";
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
