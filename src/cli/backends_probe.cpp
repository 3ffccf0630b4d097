#include "cli/backends_probe.hpp"

#include <algorithm>
#include <thread>

#include "cli/backends_cache.hpp"
#include "cli/cli.hpp"
#include "core/parallel.hpp"
#include "gl/common_isolate.hpp"

namespace glp::cli {

std::vector<std::optional<std::string>> probeBackends(const std::vector<std::unique_ptr<Backend>>& backends,
                                                      bool cacheable, ProbeMode& mode) {
  const bool use_cache = cacheable && !mode.no_cache;
  ProbeResults cached;
  if (use_cache && !mode.refresh)
    if (std::optional<ProbeResults> c = readBackendsCache()) cached = std::move(*c);
  std::vector<std::optional<std::string>> reasons(backends.size());
  std::vector<size_t> to_probe;
  for (size_t i = 0; i < backends.size(); ++i) {
    const auto it = cached.find(backends[i]->id());
    if (it != cached.end()) reasons[i] = it->second;
    else to_probe.push_back(i);
  }
  // Each probe makes a context in a child process of its own: side by side.
  parallelFor(to_probe.size(), gl::forkSafeThreads(std::max(1u, std::thread::hardware_concurrency())),
              [&](size_t k) { reasons[to_probe[k]] = backends[to_probe[k]]->unavailableReason(); });
  const std::string path = backendsCachePath();
  if (!use_cache) {
    mode.note = cacheable ? "probed now (--no-cache)" : "probed now (an --implementation is never cached)";
    return reasons;
  }
  if (to_probe.empty()) {
    mode.note = "from the cache " + quotedPath(path) +
                " (valid while glparity, the GL libraries and the driver variables are unchanged; --refresh probes again)";
    return reasons;
  }
  for (size_t i = 0; i < backends.size(); ++i) cached[backends[i]->id()] = reasons[i];
  const std::string why = writeBackendsCache(cached);
  mode.note = why.empty() ? "probed now; the answers are kept in " + quotedPath(path) + " for the next listing"
                          : "probed now; not cached: " + why;
  return reasons;
}

}  // namespace glp::cli
