// `glparity merge`: four shards of one sweep, run side by side, merge into what the
// unsharded sweep writes (timings aside): the cases in order, the failures file, the CSV,
// the JUnit's test cases, every reproducer; a missing, a duplicated or a foreign shard is
// an error that names it. And the sweep document reads back as it was written.
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "gl_skip.hpp"
#include "test_sweep_util.hpp"
#include "tools/sweep/sweep_json.hpp"
#include "tools/sweep/sweep_merge.hpp"

namespace glp::sweep_test {
namespace {

using nlohmann::json;

/// `j` without its timing keys ("..._ms") and what differs with every run.
json withoutTimings(const json& j) {
  if (j.is_object()) {
    json o = json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k.size() > 3 && k.compare(k.size() - 3, 3, "_ms") == 0) continue;
      if (k == "nonfinite") continue;
      o[k] = withoutTimings(it.value());
    }
    return o;
  }
  if (j.is_array()) {
    json a = json::array();
    for (const json& v : j) a.push_back(withoutTimings(v));
    return a;
  }
  return j;
}

/// CSV text without the timing columns.
std::string csvWithoutTimings(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cur;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      if (ch == ',' && !quoted) {
        f.push_back(cur);
        cur.clear();
      } else {
        cur += ch;
      }
    }
    f.push_back(cur);
    if (keep.empty())
      for (const std::string& name : f) keep.push_back(name.size() < 3 || name.compare(name.size() - 3, 3, "_ms") != 0);
    for (size_t i = 0; i < f.size(); ++i)
      if (i < keep.size() && keep[i]) out += f[i] + ",";
    out += "\n";
  }
  return out;
}

/// The <testcase ...> lines of a JUnit file without their time.
std::vector<std::string> junitCases(const std::string& xml) {
  std::vector<std::string> out;
  std::istringstream in(xml);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("<testcase ") == std::string::npos) continue;
    const size_t t = line.find(" time=\"");
    if (t != std::string::npos) line.erase(t, line.find('"', t + 7) + 1 - t);
    out.push_back(line);
  }
  return out;
}

/// Every file under `dir`, relative, with its text (paths to `dir` replaced by "<out>").
std::map<std::string, std::string> files(const fs::path& dir, const std::string& spelled) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel == "sweep.json" || rel == "failures.txt") continue;
    std::string text = readText(e.path());
    for (size_t at; (at = text.find(spelled + "/")) != std::string::npos;) text.replace(at, spelled.size(), "<out>");
    out[rel] = text;
  }
  return out;
}

using SweepMerge = TempDirTest;

TEST_F(SweepMerge, FourShardsSideBySideMergeIntoTheUnshardedSweep) {
  for (const char* id : {"ff-osmesa-llvmpipe", "glsl-vertex-llvmpipe"})
    if (auto why = unavailable(id)) GLP_SKIP_WITHOUT_GL(id << ": " << *why);
  // Passing cases, the failures of a planted bug (with reproducers and heat maps; the
  // reductions and the image budget are per sweep, so a shard would spend them on other
  // cases than the whole sweep does), random states.
  const std::string common =
      "sweep --include 'corpus.directional*,lighting.attenuation.*,lighting.spot.cutoff.*,random.*' --random 5 --seed 11 "
      "--backends ff-osmesa-llvmpipe,glsl-vertex-llvmpipe+bug-attenuation-off-ambient --jobs 1 --reduce none "
      "--images 100 -q";
  const CliRun whole = glparity(common + " --out '" + path("whole") + "' --csv '" + path("whole.csv") +
                                "' --junit '" + path("whole.xml") + "'");
  ASSERT_EQ(whole.code, 1) << whole.out;
  std::string shards;
  for (int i = 0; i < 4; ++i)
    shards += test::cliCommand(common + " --shard " + std::to_string(i) + "/4 --out '" + path("s" + std::to_string(i)) +
                               "' > '" + path("s" + std::to_string(i) + ".log") + "' 2>&1") +
              " & ";
  const CliRun ran = test::runShell(shards + "wait");
  ASSERT_EQ(ran.code, 0) << ran.out;
  const std::string all = "'" + path("s0") + "' '" + path("s1") + "' '" + path("s2") + "' '" + path("s3") + "'";
  const CliRun merged = glparity("merge " + all + " --out '" + path("merged") + "' --csv '" + path("merged.csv") +
                                 "' --junit '" + path("merged.xml") + "'");
  ASSERT_EQ(merged.code, 1) << merged.out;  // the planted bug's failures, as in the whole sweep

  const json w = json::parse(readText(dir_ / "whole" / "sweep.json"));
  const json m = json::parse(readText(dir_ / "merged" / "sweep.json"));
  ASSERT_GT(w.at("cases").size(), 10u);
  EXPECT_EQ(m.at("merged_from").size(), 4u);
  EXPECT_EQ(m.at("shard").at("count"), 1);
  EXPECT_EQ(m.at("status"), w.at("status"));
  EXPECT_EQ(m.at("summary"), w.at("summary"));
  EXPECT_EQ(m.at("selection"), w.at("selection"));
  // The cases, in the unsharded order, with the same results; their paths name the merged folder.
  std::string wc = withoutTimings(w.at("cases")).dump(), mc = withoutTimings(m.at("cases")).dump();
  for (auto [text, folder] : {std::pair<std::string*, std::string>{&wc, path("whole")}, {&mc, path("merged")}})
    for (size_t at; (at = text->find(folder)) != std::string::npos;) text->replace(at, folder.size(), "<out>");
  EXPECT_EQ(mc, wc);
  EXPECT_EQ(readText(dir_ / "merged" / "failures.txt"), readText(dir_ / "whole" / "failures.txt"));
  std::string wcsv = readText(path("whole.csv")), mcsv = readText(path("merged.csv"));
  for (auto [text, folder] : {std::pair<std::string*, std::string>{&wcsv, path("whole")}, {&mcsv, path("merged")}})
    for (size_t at; (at = text->find(folder)) != std::string::npos;) text->replace(at, folder.size(), "<out>");
  EXPECT_EQ(csvWithoutTimings(mcsv), csvWithoutTimings(wcsv));
  std::vector<std::string> wj = junitCases(readText(path("whole.xml"))), mj = junitCases(readText(path("merged.xml")));
  EXPECT_EQ(mj, wj);
  // Every reproducer and heat map, under the merged folder.
  const auto wf = files(dir_ / "whole", path("whole")), mf = files(dir_ / "merged", path("merged"));
  std::set<std::string> wn, mn;
  for (const auto& [k, v] : wf) wn.insert(k);
  for (const auto& [k, v] : mf) mn.insert(k);
  EXPECT_EQ(mn, wn);
  EXPECT_FALSE(wn.empty());
  // The text files alike (the images carry their creation date).
  for (const auto& [k, v] : wf) {
    const std::string ext = fs::path(k).extension().string();
    if ((ext == ".json" || ext == ".c") && mf.count(k)) {
      EXPECT_EQ(mf.at(k), v) << k;
    }
  }

  // A shard missing, given twice, or of another sweep: exit 2, naming it; nothing written.
  const CliRun missing = glparity("merge '" + path("s0") + "' '" + path("s1") + "' '" + path("s3") + "' --out '" +
                                  path("m2") + "'");
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_NE(missing.out.find("shard 2/4 missing"), std::string::npos) << missing.out;
  EXPECT_FALSE(fs::exists(path("m2")));
  const CliRun twice = glparity("merge " + all + " '" + path("s2") + "/sweep.json' --out '" + path("m3") + "'");
  EXPECT_EQ(twice.code, 2) << twice.out;
  EXPECT_NE(twice.out.find("shard 2/4 is given twice"), std::string::npos) << twice.out;
  const CliRun foreign = glparity("merge '" + path("s0") + "' '" + path("whole") + "' --out '" + path("m4") + "'");
  EXPECT_EQ(foreign.code, 2) << foreign.out;
  EXPECT_NE(foreign.out.find("another sweep"), std::string::npos) << foreign.out;
  const CliRun not_a_shard = glparity("merge '" + path("nowhere") + "' --out '" + path("m5") + "'");
  EXPECT_EQ(not_a_shard.code, 2) << not_a_shard.out;
  EXPECT_NE(not_a_shard.out.find("nowhere"), std::string::npos) << not_a_shard.out;
}

TEST(SweepJson, ReadsBackAsWritten) {
  sweep::SweepResult r;
  r.evaluators = {"a", "b"};
  sweep::CaseOutcome c;
  c.name = "lighting.spot.x";
  c.group = "lighting.spot";
  c.samples = 12;
  c.reproducer = "out/repro/lighting.spot.x.json";
  sweep::EvaluatorResult pass;
  pass.evaluator = "a";
  pass.renderer = "llvmpipe";
  pass.version = "2.1 Mesa 22.3.6";
  sweep::EvaluatorResult bad;
  bad.evaluator = "b";
  bad.outcome = Outcome::Fail;
  bad.reason = "light0.specular over";
  bad.worst_ratio = std::numeric_limits<double>::infinity();
  sweep::TermFailure f;
  f.term = "light0.specular";
  f.kind = TermKind::Specular;
  f.light = 0;
  f.max_abs = 0.25;
  f.tolerance = 1e-6;
  f.nan_count = 3;
  f.worst.valid = true;
  f.worst.x = 4;
  f.worst.y = 5;
  f.worst.channel = 1;
  f.worst.value = std::numeric_limits<double>::quiet_NaN();
  f.worst.reference = 0.5;
  f.carried = true;
  f.carried_from = "light1.diffuse";
  bad.failures.push_back(f);
  c.evaluators = {pass, bad};
  r.cases.push_back(c);
  sweep::SweepRunInfo info;
  info.random = 3;
  info.seed = 42;
  info.selected_cases = 1;
  info.started = "2026-12-18T15:31:26Z";
  json j = sweep::sweepToJson(r, info);
  j["schema_version"] = sweep::kSweepJsonSchemaVersion;
  for (const char* k : {"tool_version", "timestamp", "command", "host"}) j[k] = "x";
  EXPECT_EQ(j.at("evaluators").at(0).at("mesa_version"), "22.3.6");
  EXPECT_EQ(j.at("summary").at("fail"), 1);
  const sweep::SweepDocument d = sweep::sweepFromJson(json::parse(j.dump()), "s.json");
  ASSERT_EQ(d.result.cases.size(), 1u);
  const sweep::EvaluatorResult& e = d.result.cases[0].evaluators.at(1);
  EXPECT_EQ(e.outcome, Outcome::Fail);
  EXPECT_EQ(e.worst_ratio, std::numeric_limits<double>::infinity());
  ASSERT_EQ(e.failures.size(), 1u);
  EXPECT_EQ(e.failures[0].kind, TermKind::Specular);
  EXPECT_TRUE(std::isnan(e.failures[0].worst.value));
  EXPECT_EQ(e.failures[0].carried_from, "light1.diffuse");
  EXPECT_EQ(d.info.seed, 42u);
  EXPECT_EQ(sweep::failuresText(d.result), sweep::failuresText(r));
  EXPECT_EQ(sweep::csvText(d.result), sweep::csvText(r));
  // A document of another version, or with a key missing, is refused naming where.
  json other = j;
  other["schema_version"] = 2;
  EXPECT_THROW(sweep::sweepFromJson(other, "s.json"), InputError);
  json broken = j;
  broken["cases"][0]["evaluators"][1].erase("outcome");
  try {
    sweep::sweepFromJson(broken, "s.json");
    ADD_FAILURE() << "a missing outcome was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/cases/0/evaluators/1/outcome"), std::string::npos) << e.what();
  }
}

TEST(SweepMergePaths, RewritesPathsUnderTheShardsFolderOnly) {
  EXPECT_EQ(sweep::rewritePaths("glparity run s1/repro/a.json --backends x", "s1", "all"),
            "glparity run all/repro/a.json --backends x");
  EXPECT_EQ(sweep::rewritePaths("'s1/repro/a b.json'", "s1", "all"), "'all/repro/a b.json'");
  EXPECT_EQ(sweep::rewritePaths("xs1/repro/a.json", "s1", "all"), "xs1/repro/a.json");
  EXPECT_EQ(sweep::rewritePaths("repro/a.json and images/b.png", "", "all"), "all/repro/a.json and all/images/b.png");
  EXPECT_EQ(sweep::rewritePaths("s1/repro/a.json", "s1", ""), "repro/a.json");
}

}  // namespace
}  // namespace glp::sweep_test
