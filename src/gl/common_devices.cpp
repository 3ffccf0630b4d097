#include "gl/common_devices.hpp"

#include <filesystem>
#include <set>

#include "gl/common_context.hpp"
#include "core/errors.hpp"

namespace glp::gl {

std::vector<EglDeviceInfo> eglDeviceList() {
  std::vector<EglDeviceInfo> out;
#ifdef GLP_HAVE_EGL  // (none without EGL)
  std::set<std::string> taken;
  // listEglDevices(): "index: drm-file (extensions)", drm-file "(no DRM file)" when none.
  for (const std::string& line : listEglDevices()) {
    EglDeviceInfo d;
    const size_t colon = line.find(": ");
    d.index = std::stoi(line.substr(0, colon));
    std::string rest = line.substr(colon + 2);
    const size_t paren = rest.find(" (");
    const std::string drm = rest.substr(0, paren);
    if (paren != std::string::npos && rest.size() > paren + 2)
      d.extensions = rest.substr(paren + 2, rest.size() - paren - 3);
    if (drm != "(no DRM file)") d.drm_file = drm;
    if (!d.drm_file.empty()) d.name = std::filesystem::path(d.drm_file).filename().string();
    else if (d.extensions.find("EGL_MESA_device_software") != std::string::npos) d.name = "software";
    else d.name = "device" + std::to_string(d.index);
    if (taken.count(d.name)) d.name += "-" + std::to_string(d.index);
    taken.insert(d.name);
    out.push_back(std::move(d));
  }
#endif
  return out;
}

std::string eglDeviceSelector(const std::string& name) {
  const std::vector<EglDeviceInfo> devices = eglDeviceList();
  std::string names;
  for (const EglDeviceInfo& d : devices) {
    if (d.name == name || std::to_string(d.index) == name) return std::to_string(d.index);
    names += (names.empty() ? "" : ", ") + d.name;
  }
  throw BackendUnavailable("egl-device", "no EGL device named '" + name + "' (devices: " +
                                             (names.empty() ? std::string("none") : names) + ")");
}

}  // namespace glp::gl
