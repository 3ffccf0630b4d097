// The options of glparity-cases besides gtest's own (docs/runners.md "Options"): each a
// flag --glp-<name>=VALUE (or --glp-<name> VALUE) and an environment variable
// GLP_CASES_<NAME>; the flag wins over the variable, the variable over the default. An
// empty variable counts as unset.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/shard.hpp"

namespace glp::cases {

struct CasesOptions {
  std::string backends;                  // --glp-backends: ids or globs ("" = the sweep's defaults)
  std::vector<std::string> user_glsl;    // --glp-user-glsl: [NAME=]FILE, each user-glsl:<name>
  std::vector<std::string> include, exclude;  // --glp-include / --glp-exclude: case-name globs
  std::vector<std::string> scenes;       // --glp-scenes: folders or files; then only they run
  size_t random = 0;                     // --glp-random: random.* states
  uint64_t seed = 1;                     // --glp-seed (fixed: every listing of a runner agrees)
  std::string out_dir;  // --glp-out: reproducers under OUT/repro/; "" = not asked (defaultOutDir)
  bool allow_known_deviations = false;   // --glp-allow-known-deviations
  double timeout_s = 60;                 // --glp-timeout: seconds per render
  bool workers = true;                   // --glp-no-workers: a fresh child per render
  ShardFlags shard{"", "", "--glp-shard", "--glp-shard-count"};  // --glp-shard I/N, --glp-shard-count N
  bool help = false;                     // --glp-help
};

/// The options of `args` (what InitGoogleTest left, program name excluded) over those of
/// `env`. Throws InputError naming the flag or variable: an unknown --glp-* flag (with
/// the nearest name), a value missing or malformed, an argument that is no option.
CasesOptions parseCasesOptions(const std::vector<std::string>& args, const Environment& env = processEnvironment);

/// The text of --glp-help.
std::string casesOptionsHelp();

/// Where the reproducers go when --glp-out and GLP_CASES_OUT are not given: a folder
/// glparity-cases beside the report of `gtest_output` (gtest's --gtest_output, "xml:PATH"
/// or "json:PATH"; PATH ending in '/' is a folder), else glparity-cases-<pid> in the
/// temporary folder ($TMPDIR, /tmp). Never the working folder unasked; created only when a
/// failure writes its reproducer, whose path the failure names.
std::string defaultOutDir(const std::string& gtest_output);

}  // namespace glp::cases
