// `glparity backends`'s cache of what each evaluator's probe said, so that listing them
// does not make a GL context per evaluator every time. Kept in
// $XDG_CACHE_HOME/glparity/backends.json (else ~/.cache/glparity/backends.json; none
// without either) and valid only while its key matches: this glparity (path, size,
// modification time, version), each GL library beside the libEGL it loaded and each
// DRI driver (path, size, modification time), and the environment variables that choose
// a driver or a library.
#pragma once
#include <map>
#include <optional>
#include <string>

namespace glp::cli {

/// Evaluator id -> the reason it is unavailable (nullopt: available).
using ProbeResults = std::map<std::string, std::optional<std::string>>;

/// Where the cache lives ("" when neither XDG_CACHE_HOME nor HOME is set).
std::string backendsCachePath();

/// The cached results, when the file exists and its key matches this machine now;
/// nothing otherwise (a damaged or stale file is ignored, never an error).
std::optional<ProbeResults> readBackendsCache();

/// Writes the results with the current key (atomically). Returns "" or why it could not
/// (the command goes on without a cache).
std::string writeBackendsCache(const ProbeResults& results);

}  // namespace glp::cli
