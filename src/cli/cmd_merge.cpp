// glparity merge: the shards of one sweep into the outputs of one unsharded sweep.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/cli.hpp"
#include "core/errors.hpp"
#include "core/provenance.hpp"
#include "report/report.hpp"
#include "tools/sweep/sweep_baseline.hpp"
#include "tools/sweep/sweep_json.hpp"
#include "tools/sweep/sweep_merge.hpp"
#include "tools/sweep/sweep_output.hpp"

namespace glp::cli {
namespace {

namespace fs = std::filesystem;

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out_dir = "glparity-sweep", junit, csv, json, failures, baseline;
  bool quiet = false;
};

std::string readAll(const std::string& path, const std::string& what) { return readTextFile(path, what); }

sweep::ShardInput readShard(const std::string& input) {
  std::error_code ec;
  sweep::ShardInput s;
  if (fs::is_directory(input, ec)) {
    s.dir = input;
    s.source = (fs::path(input) / "sweep.json").string();
  } else {
    s.source = input;
    s.dir = fs::path(input).parent_path().string();
    if (s.dir.empty()) s.dir = ".";
  }
  const std::string text = readAll(s.source, "shard's sweep document (give the shard's --out folder or its sweep.json)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(s.source, "", std::string("not JSON: ") + e.what());
  }
  s.doc = sweep::sweepFromJson(j, s.source);
  return s;
}

int mergeCommand(const MergeArgs& a) {
  using namespace glp::sweep;
  if (a.inputs.empty()) throw InputError("glparity merge", "", "give the shards' --out folders (or their sweep.json)");
  std::vector<ShardInput> shards;
  for (const std::string& in : a.inputs) shards.push_back(readShard(in));
  std::vector<FailureEntry> baseline;
  if (!a.baseline.empty())
    baseline = doing("reading the baseline " + quotedPath(a.baseline),
                     [&] { return parseFailuresFile(readAll(a.baseline, "baseline failures file"), a.baseline); });
  for (const ShardInput& s : shards)
    if (fs::weakly_canonical(s.dir) == fs::weakly_canonical(a.out_dir))
      throw InputError("--out", a.out_dir, "is the folder of the shard " + s.source + ": merge into another one");
  MergeResult m = mergeShards(shards, a.out_dir);

  const std::string failures_path =
      a.failures.empty() ? (fs::path(a.out_dir) / "failures.txt").string() : a.failures;
  const std::string json_path = a.json.empty() ? (fs::path(a.out_dir) / "sweep.json").string() : a.json;
  checkOutputDir(a.out_dir, "--out");
  checkOutputFile(failures_path, a.failures.empty() ? "--out" : "--failures");
  checkOutputFile(json_path, a.json.empty() ? "--out" : "--json");
  if (!a.junit.empty()) checkOutputFile(a.junit, "--junit");
  if (!a.csv.empty()) checkOutputFile(a.csv, "--csv");
  // Every file is read before anything is written: a missing one writes nothing.
  std::vector<std::pair<std::string, std::string>> files;
  for (const MergeCopy& c : m.copies) {
    if (c.directory) {
      std::error_code ec;
      if (!fs::is_directory(c.from, ec)) throw InputError(c.from, "", "the shard's image folder (named in its sweep.json) is missing");
      for (const auto& e : fs::recursive_directory_iterator(c.from, ec))
        if (e.is_regular_file())
          files.emplace_back((fs::path(c.to) / fs::relative(e.path(), c.from)).string(),
                             readAll(e.path().string(), "shard's image"));
      if (ec) throw InputError(c.from, "", "cannot read the shard's image folder: " + ec.message());
      continue;
    }
    std::string content = readAll(c.from, "shard's file (named in its sweep.json)");
    if (c.text) content = rewritePaths(content, c.rewrite_from, c.rewrite_to);
    files.emplace_back(c.to, std::move(content));
  }
  for (const auto& [path, content] : files) {
    std::error_code ec;
    fs::create_directories(fs::path(path).parent_path(), ec);
    writeFileAtomic(path, content);
  }

  SweepRunInfo& info = m.doc.info;
  const SweepResult& res = m.doc.result;
  info.baseline = a.baseline;
  const BaselineComparison cmp = compareWithBaseline(res, baseline, info.allow_known_deviations);
  nlohmann::json j = sweepToJson(res, info);
  putProvenance(j, kSweepJsonSchemaVersion);
  j["baseline_comparison"] = a.baseline.empty() ? nlohmann::json(nullptr) : baselineJson(cmp);
  j["merged_from"] = nlohmann::json::array();
  for (const ShardInput& s : shards) {
    nlohmann::json p = s.doc.provenance;
    p["source"] = s.source;
    p["shard"] = {{"index", s.doc.info.shard_index}, {"count", s.doc.info.shard_count},
                  {"source", s.doc.info.shard_source}};
    j["merged_from"].push_back(p);
  }
  writeFileAtomic(json_path, j.dump(1) + "\n");
  writeFileAtomic(failures_path, failuresFileText(res, failures_path));
  // The JUnit's provenance: the merge's command and host, the sweep's tool version and start.
  SweepRunInfo junit_info = info;
  junit_info.command = commandLine();
  junit_info.host = hostName();
  if (!a.junit.empty()) writeFileAtomic(a.junit, junitXml(res, junit_info));
  if (!a.csv.empty()) writeFileAtomic(a.csv, csvText(res));

  if (!a.quiet) {
    std::ostringstream o;
    o << "glparity merge: " << shards.size() << " shards, " << res.cases.size() << " cases\n" << summaryTable(res);
    const auto& list = cmp.new_failures;
    if (!list.empty()) {
      o << "\n" << (a.baseline.empty() ? "failures" : "new failures (not in the baseline)") << " (" << list.size()
        << "):\n";
      size_t shown = 0;
      for (const auto& [cn, ev] : list) {
        if (++shown > 25) {
          o << "  ... and " << list.size() - 25 << " more (see " << failures_path << ")\n";
          break;
        }
        o << "  " << cn << " [" << ev << "]\n";
      }
    }
    if (!a.baseline.empty())
      o << "\nfixed: " << cmp.fixed.size() << ", still failing as in the baseline: " << cmp.still_failing.size()
        << "\n";
    o << "\nfailures file: " << failures_path << "\njson: " << json_path << "\n";
    if (!a.junit.empty()) o << "junit: " << a.junit << "\n";
    if (!a.csv.empty()) o << "csv: " << a.csv << "\n";
    if (!files.empty()) o << "reproducers and heat maps: " << files.size() << " files under " << a.out_dir << "\n";
    std::cout << o.str();
  }
  return cmp.new_failures.empty() ? kExitPass : kExitFail;
}

GLP_REGISTER_COMMAND("merge", 21, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<MergeArgs>();
  CLI::App* sub = app.add_subcommand(
      "merge", "Combine the shards of one sweep (their --out folders) into the outputs of one unsharded sweep");
  sub->add_option("shards", a->inputs, "The shards' --out folders (each with its sweep.json), or sweep.json files")
      ->required();
  sub->add_option("--out", a->out_dir, "Folder of the merged outputs, reproducers and heat maps")->capture_default_str();
  sub->add_option("--junit", a->junit, "Write the merged JUnit XML here");
  sub->add_option("--csv", a->csv, "Write the merged CSV here");
  sub->add_option("--json", a->json, "Write the merged sweep document here (default OUT/sweep.json)");
  sub->add_option("--failures", a->failures, "Write the merged failures file here (default OUT/failures.txt; a FILE ending in .csv is written in deqp-runner's failures.csv form)");
  sub->add_option("--baseline", a->baseline,
                  "A failures file of an earlier sweep (glparity's, or deqp-runner's failures.csv form for a .csv): only new "
                  "failures fail (exit 1), fixed ones are reported");
  sub->add_flag("-q,--quiet", a->quiet, "Print nothing but errors");
  return [a] { return mergeCommand(*a); };
});

}  // namespace
}  // namespace glp::cli
