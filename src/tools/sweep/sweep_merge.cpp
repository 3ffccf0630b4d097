#include "tools/sweep/sweep_merge.hpp"

#include <algorithm>
#include <filesystem>
#include <string>
#include <map>
#include <set>

#include "core/errors.hpp"

namespace glp::sweep {
namespace {

namespace fs = std::filesystem;

std::string describeShard(const ShardInput& s) {
  return "shard " + std::to_string(s.doc.info.shard_index) + "/" + std::to_string(s.doc.info.shard_count);
}

std::string joined(const std::vector<std::string>& v) {
  std::string o;
  for (const std::string& s : v) o += (o.empty() ? "" : ",") + s;
  return o;
}

/// What every shard of one sweep shares, as text for a message.
std::vector<std::pair<std::string, std::string>> identity(const SweepDocument& d) {
  return {{"evaluators", joined(d.result.evaluators)},
          {"--include", joined(d.info.include)},
          {"--exclude", joined(d.info.exclude)},
          {"--cases", d.info.case_list},
          {"--random", std::to_string(d.info.random)},
          {"--seed", d.info.random ? std::to_string(d.info.seed) : ""},
          {"the number of selected cases", std::to_string(d.info.selected_cases)},
          {"the shard count", std::to_string(d.info.shard_count)},
          {"--allow-known-deviations", d.info.allow_known_deviations ? "on" : "off"},
          {"--tolerance", d.info.tolerance_profile},
          {"tool_version", d.info.tool_version}};
}

}  // namespace

std::string rewritePaths(const std::string& text, const std::string& from, const std::string& to) {
  // The shard's paths were made as <from>/repro/..., <from>/images/... from --out as it
  // was given: match that spelling. An empty --out (the current folder) gave repro/...
  std::vector<std::string> prefixes;
  if (from.empty() || from == ".") {
    prefixes = {"repro/", "images/"};
  } else {
    prefixes = {from.back() == '/' ? from : from + "/"};
  }
  std::string target = to.empty() ? "" : (to.back() == '/' ? to : to + "/");
  std::string out;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t best = std::string::npos, len = 0;
    for (const std::string& p : prefixes) {
      size_t at = text.find(p, pos);
      // Only at the start of a path: not inside a longer name ("my-glparity-sweep/").
      while (at != std::string::npos && at > 0 &&
             std::string(" \t\n'\"=(:,").find(text[at - 1]) == std::string::npos)
        at = text.find(p, at + 1);
      if (at < best) best = at, len = p.size();
    }
    if (best == std::string::npos) break;
    const bool keep_name = from.empty() || from == ".";  // "repro/" itself stays, under the target
    out += text.substr(pos, best - pos) + target + (keep_name ? text.substr(best, len) : "");
    pos = best + len;
  }
  return out + text.substr(pos);
}

MergeResult mergeShards(const std::vector<ShardInput>& shards, const std::string& out_dir) {
  if (shards.empty()) throw InputError("glparity merge", "", "no shard given");
  const ShardInput& first = shards.front();
  const size_t count = first.doc.info.shard_count;
  const auto want = identity(first.doc);
  std::map<size_t, const ShardInput*> by_index;
  for (const ShardInput& s : shards) {
    const auto have = identity(s.doc);
    for (size_t k = 0; k < want.size(); ++k)
      if (have[k].second != want[k].second)
        throw InputError(s.source, want[k].first,
                         "this shard is of another sweep than " + first.source + ": " + want[k].first + " \"" +
                             have[k].second + "\" against \"" + want[k].second + "\"");
    const size_t i = s.doc.info.shard_index;
    if (i >= count) throw InputError(s.source, "/shard/index", "shard index " + std::to_string(i) + " of " +
                                                                   std::to_string(count) + " shards");
    if (const auto it = by_index.find(i); it != by_index.end())
      throw InputError(s.source, "/shard/index",
                       describeShard(s) + " is given twice: also " + it->second->source);
    by_index[i] = &s;
  }
  std::vector<std::string> missing;
  for (size_t i = 0; i < count; ++i)
    if (!by_index.count(i)) missing.push_back(std::to_string(i) + "/" + std::to_string(count));
  if (!missing.empty())
    throw InputError("glparity merge", "shards",
                     "shard" + std::string(missing.size() > 1 ? "s " : " ") + joined(missing) + " missing (" +
                         std::to_string(shards.size()) + " of " + std::to_string(count) + " given)");

  // The unsharded order: shard i ran the selection's positions i, i+N, ... (cases.hpp shardCases).
  const size_t selected = first.doc.info.selected_cases;
  for (const auto& [i, s] : by_index) {
    const size_t expect = selected > i ? (selected - i + count - 1) / count : 0;
    if (s->doc.result.cases.size() != expect)
      throw InputError(s->source, "/cases",
                       describeShard(*s) + " of " + std::to_string(selected) + " cases should hold " +
                           std::to_string(expect) + ", it holds " + std::to_string(s->doc.result.cases.size()));
  }
  MergeResult m;
  SweepResult& r = m.doc.result;
  r.evaluators = first.doc.result.evaluators;
  std::set<std::string> seen;
  for (size_t p = 0; p < selected; ++p) {
    const ShardInput& s = *by_index.at(p % count);
    CaseOutcome c = s.doc.result.cases[p / count];
    if (!seen.insert(c.name).second)
      throw InputError(s.source, "/cases/" + std::to_string(p / count), "case " + c.name + " is in two shards");
    const std::string from = s.doc.info.out_dir;
    auto move = [&](std::string& path, bool text) {
      if (path.empty()) return;
      const std::string moved = rewritePaths(path, from, out_dir);
      if (moved == path) return;  // not under the shard's folder: left as it is
      // Where the file is now: the same path under the shard's folder on this machine.
      const std::string rel = rewritePaths(path, from, "");
      m.copies.push_back({(fs::path(s.dir) / rel).string(), moved, from, out_dir, text});
      path = moved;
    };
    move(c.reproducer, true);
    for (EvaluatorResult& e : c.evaluators) {
      if (!e.reduced.empty()) {
        std::string c_file = e.reduced.substr(0, e.reduced.size() - 5) + ".c";  // ".json" -> ".c"
        if (e.reduced.size() > 5 && e.reduced.compare(e.reduced.size() - 5, 5, ".json") == 0) move(c_file, true);
      }
      move(e.reduced, true);
      e.replay = rewritePaths(e.replay, from, out_dir);
      e.reduced_note = rewritePaths(e.reduced_note, from, out_dir);
      for (TermFailure& f : e.failures) {
        if (f.error_image.empty()) continue;
        // The heat map's case folder (images/<case>/<evaluator>/<term>.error.png): all of it,
        // the values, EXRs and the reference beside the heat maps.
        std::string case_dir = fs::path(f.error_image).parent_path().parent_path().string();
        const std::string moved_dir = rewritePaths(case_dir + "/", from, out_dir);
        if (moved_dir != case_dir + "/") {
          m.copies.push_back({(fs::path(s.dir) / rewritePaths(case_dir + "/", from, "")).string(),
                              moved_dir.substr(0, moved_dir.size() - 1), "", "", false, true});
        }
        f.error_image = rewritePaths(f.error_image, from, out_dir);
      }
    }
    r.cases.push_back(std::move(c));
  }
  // Each file once (a reproducer is named by every evaluator of its case).
  std::sort(m.copies.begin(), m.copies.end(), [](const MergeCopy& a, const MergeCopy& b) { return a.to < b.to; });
  m.copies.erase(std::unique(m.copies.begin(), m.copies.end(),
                             [](const MergeCopy& a, const MergeCopy& b) { return a.to == b.to; }),
                 m.copies.end());
  for (const auto& [i, s] : by_index) {
    r.wall_ms = std::max(r.wall_ms, s->doc.result.wall_ms);
    r.total_ms = std::max(r.total_ms, s->doc.result.total_ms);
    r.workers_started += s->doc.result.workers_started;
    r.worker_jobs += s->doc.result.worker_jobs;
  }
  m.doc.info = first.doc.info;
  m.doc.info.shard_index = 0;
  m.doc.info.shard_count = 1;
  m.doc.info.shard_source = "merge of " + std::to_string(count) + " shards";
  m.doc.info.out_dir = out_dir;
  // The earliest start.
  for (const ShardInput& s : shards)
    if (!s.doc.info.started.empty() && s.doc.info.started < m.doc.info.started) m.doc.info.started = s.doc.info.started;
  return m;
}

}  // namespace glp::sweep
