// `sweep --json`: the whole sweep as one JSON document (docs/schemas/sweep.schema.json),
// and the way back from it, so that the shards of a sweep run on several machines can
// be merged (`glparity merge`) into the JUnit, CSV, failures file and summary that one
// unsharded sweep would have written.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "tools/sweep/sweep.hpp"
#include "tools/sweep/sweep_output.hpp"

namespace glp::sweep {

/// The schema version of `sweep --json`; it changes when a key is renamed, removed or
/// changes its meaning, not when one is added.
inline constexpr int kSweepJsonSchemaVersion = 1;

/// The document (keys sorted, non-finite numbers as null listed in "nonfinite"). The
/// caller adds the provenance keys (report.hpp putProvenance).
nlohmann::json sweepToJson(const SweepResult& r, const SweepRunInfo& info);

/// This sweep against its baseline: "new_failures", "still_failing", "fixed", each a list
/// of {"case", "evaluator"}, and "status" (fail when there is a new failure).
nlohmann::json baselineJson(const BaselineComparison& cmp);

/// A sweep document read back. Throws InputError naming `path` and the JSON path of the
/// first key that is missing or of the wrong type.
struct SweepDocument {
  SweepResult result;
  SweepRunInfo info;
  nlohmann::json provenance;  // schema_version, tool_version, timestamp, command, host
};
SweepDocument sweepFromJson(const nlohmann::json& doc, const std::string& path);

}  // namespace glp::sweep
