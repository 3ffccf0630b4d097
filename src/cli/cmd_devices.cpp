// glparity devices: the EGL devices the fixed-function evaluator can run on
// ("ff-egl-device:<name>"), each probed for a compatibility context.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/cli.hpp"
#include "gl/common_context.hpp"
#include "gl/common_devices.hpp"
#include "gl/common_worker.hpp"
#include "core/errors.hpp"

namespace glp::cli {
namespace {

int devicesCommand() {
  // EGL is initialized in a child: this process must not touch EGL before it forks
  // evaluators (src/gl/common_isolate.hpp).
  gl::IsolateOptions o;
  o.backend = "egl-device";
  o.timeout_s = 60;
  const std::string text = gl::runIsolatedText(o, [] {
    std::ostringstream out;
    const std::vector<gl::EglDeviceInfo> devices = gl::eglDeviceList();
    if (devices.empty()) return std::string("no EGL devices (EGL_EXT_device_enumeration missing, or none found)\n");
    char line[512];
    std::snprintf(line, sizeof line, "%-16s %-5s %-24s %s\n", "name", "index", "DRM device", "compatibility context");
    out << line;
    for (const gl::EglDeviceInfo& d : devices) {
      std::string probe;
      try {
        auto ctx = gl::createEglContext(gl::EglOptions{false, 0, 0, std::to_string(d.index)}, 4, 4);
        probe = ctx->renderer() + ", " + ctx->version();
      } catch (const std::exception& e) {
        probe = std::string("none: ") + e.what();
      }
      std::snprintf(line, sizeof line, "%-16s %-5d %-24s %s\n", d.name.c_str(), d.index,
                    d.drm_file.empty() ? "-" : d.drm_file.c_str(), probe.c_str());
      out << line;
    }
    out << "use one as evaluator ff-egl-device:<name> (e.g. glparity sweep --backends ff-egl-device:" << devices[0].name
        << ")\n";
    return out.str();
  });
  std::cout << text;
  return kExitPass;
}

GLP_REGISTER_COMMAND("devices", 91, [](CLI::App& app) -> std::function<int()> {
  app.add_subcommand("devices", "List the EGL devices (for the evaluator ff-egl-device:<name>) and probe each");
  return [] { return devicesCommand(); };
});

}  // namespace
}  // namespace glp::cli
