// `glparity backends`: whether each evaluator can run here, from its probe (a GL context in
// a child process of its own, side by side) or from the cache of earlier probes
// (backends_cache.hpp).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/backend.hpp"

namespace glp::cli {

struct ProbeMode {
  bool refresh = false;   // probe all, rewrite the cache
  bool no_cache = false;  // probe all, leave the cache alone
  std::string note;       // set by probeBackends: where the answers came from, for the listing
};

/// The reason each of `backends` is unavailable (nullopt: available), in order. With
/// `cacheable` (no implementation of the user's named), answers come from the cache
/// where it holds them and its key matches; the evaluators it lacks are probed and the
/// cache rewritten.
std::vector<std::optional<std::string>> probeBackends(const std::vector<std::unique_ptr<Backend>>& backends,
                                                      bool cacheable, ProbeMode& mode);

}  // namespace glp::cli
