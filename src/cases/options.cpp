#include "cases/options.hpp"

#include <unistd.h>

#include <filesystem>

#include <cmath>
#include <map>

#include "core/errors.hpp"
#include "core/scene_json.hpp"

namespace glp::cases {
namespace {

enum class Kind { Text, List, Count, Seconds, Switch };
enum class Opt { Backends, UserGlsl, Include, Exclude, Scenes, Random, Seed, Out, AllowDeviations, Timeout, NoWorkers,
                 Shard, ShardCount, Help };

struct Spec {
  Opt opt;
  const char* flag;  // without "--glp-"
  const char* env;   // GLP_CASES_...
  Kind kind;
  const char* help;
};

// The order of --glp-help.
const Spec kSpecs[] = {
    {Opt::Backends, "backends", "GLP_CASES_BACKENDS", Kind::Text,
     "evaluators: ids or globs as for `glparity sweep --backends` (default: the sweep's default evaluators)"},
    {Opt::UserGlsl, "user-glsl", "GLP_CASES_USER_GLSL", Kind::List, "a user's GLSL vertex shader [NAME=]FILE, evaluator user-glsl:<name> (comma-separated)"},
    {Opt::Include, "include", "GLP_CASES_INCLUDE", Kind::List, "case-name globs to run (comma-separated; default all)"},
    {Opt::Exclude, "exclude", "GLP_CASES_EXCLUDE", Kind::List, "case-name globs to leave out"},
    {Opt::Scenes, "scenes", "GLP_CASES_SCENES", Kind::List,
     "scene folders (corpus.<stem>[.<variant>]) or files (file.<stem>[.<variant>]) to run instead of the case tree"},
    {Opt::Random, "random", "GLP_CASES_RANDOM", Kind::Count, "add N random states (random.s<seed>.*)"},
    {Opt::Seed, "seed", "GLP_CASES_SEED", Kind::Count, "seed of the random states (default 1)"},
    {Opt::Out, "out", "GLP_CASES_OUT", Kind::Text, "folder of the reproducers, OUT/repro/ (default: glparity-cases beside --gtest_output's file, else a temporary folder the failures name)"},
    {Opt::AllowDeviations, "allow-known-deviations", "GLP_CASES_ALLOW_KNOWN_DEVIATIONS", Kind::Switch,
     "a known, named deviation (docs/deviations.md) passes instead of failing"},
    {Opt::Timeout, "timeout", "GLP_CASES_TIMEOUT", Kind::Seconds, "seconds one render may take (default 60)"},
    {Opt::NoWorkers, "no-workers", "GLP_CASES_NO_WORKERS", Kind::Switch, "a fresh child process per render instead of persistent GL workers"},
    {Opt::Shard, "shard", nullptr, Kind::Text, "run shard I of N (I/N, I from 0); default from the CI's variables (docs/runners.md)"},
    {Opt::ShardCount, "shard-count", "GLP_SHARD_COUNT", Kind::Count, "the number of shards of a Kubernetes Indexed Job (JOB_COMPLETION_INDEX)"},
    {Opt::Help, "help", nullptr, Kind::Switch, "print these options"},
};

std::vector<std::string> splitComma(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t comma = s.find(',', start);
    const std::string item = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

size_t countOf(const std::string& where, const std::string& text) {
  if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(where, text, "expected a non-negative integer");
  return size_t(std::stoull(text));
}

double secondsOf(const std::string& where, const std::string& text) {
  size_t pos = 0;
  double v = 0;
  try {
    v = std::stod(text, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos == 0 || pos != text.size() || !std::isfinite(v) || v <= 0)
    throw InputError(where, text, "expected a positive number of seconds");
  return v;
}

bool switchOf(const std::string& where, const std::string& text) {
  if (text == "1" || text == "true" || text == "yes" || text == "on") return true;
  if (text == "0" || text == "false" || text == "no" || text == "off") return false;
  throw InputError(where, text, "expected 1 or 0 (true/false, yes/no, on/off)");
}

void apply(CasesOptions& o, Opt opt, const std::string& where, const std::string& value) {
  switch (opt) {
    case Opt::Backends: o.backends = value; break;
    case Opt::UserGlsl: o.user_glsl = splitComma(value); break;
    case Opt::Include: o.include = splitComma(value); break;
    case Opt::Exclude: o.exclude = splitComma(value); break;
    case Opt::Scenes: o.scenes = splitComma(value); break;
    case Opt::Random: o.random = countOf(where, value); break;
    case Opt::Seed: o.seed = countOf(where, value); break;
    case Opt::Out: o.out_dir = value; break;
    case Opt::AllowDeviations: o.allow_known_deviations = switchOf(where, value); break;
    case Opt::Timeout: o.timeout_s = secondsOf(where, value); break;
    case Opt::NoWorkers: o.workers = !switchOf(where, value); break;
    case Opt::Shard: o.shard.shard = value; break;
    case Opt::ShardCount: countOf(where, value); o.shard.shard_count = value; break;
    case Opt::Help: o.help = switchOf(where, value); break;
  }
}

}  // namespace

CasesOptions parseCasesOptions(const std::vector<std::string>& args, const Environment& env) {
  CasesOptions o;
  // The variables first, then the flags over them. (GLP_SHARD_COUNT is read by
  // resolveShard itself, after the flag.)
  for (const Spec& s : kSpecs) {
    if (!s.env || s.opt == Opt::ShardCount) continue;
    const std::optional<std::string> v = env(s.env);
    if (v && !v->empty()) apply(o, s.opt, s.env, *v);
  }
  std::vector<std::string_view> known;
  for (const Spec& s : kSpecs) known.emplace_back(s.flag);
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--glp-", 0) != 0)
      throw InputError(a, "", "not a gtest flag nor a glparity-cases flag (--glp-help lists them; gtest's: --help)");
    const size_t eq = a.find('=');
    const std::string name = a.substr(6, eq == std::string::npos ? std::string::npos : eq - 6);
    const Spec* spec = nullptr;
    for (const Spec& s : kSpecs)
      if (name == s.flag) spec = &s;
    if (!spec) {
      const std::string near = scene_detail::nearestName(name, known);
      throw InputError("--glp-" + name, "", "unknown flag" + (near.empty() ? std::string() : " (did you mean --glp-" + near + "?)"));
    }
    const std::string flag = "--glp-" + name;
    std::string value;
    if (eq != std::string::npos) {
      value = a.substr(eq + 1);
    } else if (spec->kind == Kind::Switch) {
      value = "1";
    } else if (i + 1 < args.size()) {
      value = args[++i];
    } else {
      throw InputError(flag, "", "needs a value");
    }
    if (value.empty() && spec->kind != Kind::Text && spec->kind != Kind::List) throw InputError(flag, "", "needs a value");
    apply(o, spec->opt, flag, value);
  }
  return o;
}

std::string casesOptionsHelp() {
  std::string out =
      "glparity-cases: the glparity sweep's cases as GoogleTest tests, one per case x evaluator "
      "(docs/runners.md).\nIts own flags, after or among gtest's (a flag wins over its variable):\n";
  for (const Spec& s : kSpecs) {
    std::string line = "  --glp-" + std::string(s.flag) + (s.kind == Kind::Switch ? "" : "=VALUE");
    if (s.env) line += "  (" + std::string(s.env) + ")";
    out += line + "\n      " + s.help + "\n";
  }
  out += "Shards: --glp-shard, else GTEST_SHARD_INDEX/GTEST_TOTAL_SHARDS (gtest's own), else "
         "CI_NODE_INDEX/CI_NODE_TOTAL, else JOB_COMPLETION_INDEX with --glp-shard-count or GLP_SHARD_COUNT.\n";
  return out;
}

std::string defaultOutDir(const std::string& gtest_output) {
  namespace fs = std::filesystem;
  const size_t colon = gtest_output.find(':');
  const std::string path = colon == std::string::npos ? std::string() : gtest_output.substr(colon + 1);
  if (!path.empty()) {
    if (path.back() == '/') return (fs::path(path) / "glparity-cases").string();
    const fs::path parent = fs::path(path).parent_path();
    return (parent.empty() ? fs::path("glparity-cases") : parent / "glparity-cases").string();
  }
  std::error_code ec;
  fs::path tmp = fs::temp_directory_path(ec);
  if (ec) tmp = "/tmp";
  return (tmp / ("glparity-cases-" + std::to_string(::getpid()))).string();
}

}  // namespace glp::cases
