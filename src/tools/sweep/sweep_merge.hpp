// `glparity merge`: the shards of one sweep, run on several machines (or side by side),
// combined into the sweep that one unsharded run would have written: its cases in the
// unsharded order, its JUnit, CSV, failures file and summary, its reproducers and heat
// maps. Text and paths only: the CLI reads the documents and copies the files.
#pragma once
#include <string>
#include <vector>
#include "tools/sweep/sweep_json.hpp"

namespace glp::sweep {

/// One shard's document and where its files are now: `dir` holds what the shard wrote
/// under its --out folder (`sweep.json`, `repro/`, `images/`), wherever the folder was
/// copied to.
struct ShardInput {
  SweepDocument doc;
  std::string dir;     // the folder on this machine
  std::string source;  // the path the document was read from, for messages
};

/// A file of a shard to copy into the merged folder.
struct MergeCopy {
  std::string from, to;
  /// A text file (reproducer scene, C program) whose paths name the shard's --out
  /// folder `rewrite_from`: rewritten to `rewrite_to` (rewritePaths). Empty: copied as it is.
  std::string rewrite_from, rewrite_to;
  bool text = false;
  bool directory = false;  // a whole folder (a case's images: values, EXRs, heat maps, the reference)
};

struct MergeResult {
  SweepDocument doc;             // the merged sweep: shard 0 of 1, its source "merge of N shards"
  std::vector<MergeCopy> copies;
};

/// Merges the shards into `out_dir`. Throws InputError naming the file and the reason
/// when the shards do not form one complete sweep: a shard missing or given twice, a
/// case in two shards, shards of different sweeps (other evaluators, selection, seed,
/// shard count, tool version, tolerance profile or deviation policy), or a shard whose cases are not the
/// ones its index selects.
MergeResult mergeShards(const std::vector<ShardInput>& shards, const std::string& out_dir);

/// `text` with every path under `from` (a folder, "glparity-sweep") rewritten to the
/// same path under `to`.
std::string rewritePaths(const std::string& text, const std::string& from, const std::string& to);

}  // namespace glp::sweep
