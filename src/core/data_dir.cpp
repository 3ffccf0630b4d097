#include "core/data_dir.hpp"

#include <cstdlib>
#include <filesystem>

#ifndef GLP_DATA_INSTALL_REL
#define GLP_DATA_INSTALL_REL "../share/glparity"
#endif

namespace glp {

namespace fs = std::filesystem;

std::string executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string dataDir() {
  if (const char* env = std::getenv("GLP_DATA_DIR"); env && *env) return env;
  auto holdsData = [](const fs::path& d) {
    std::error_code ec;
    return fs::is_regular_file(d / "scenes" / "default.json", ec);
  };
  if (const std::string exe_dir = executableDir(); !exe_dir.empty()) {
    const fs::path installed = (fs::path(exe_dir) / GLP_DATA_INSTALL_REL).lexically_normal();
    if (holdsData(installed)) return installed.string();
  }
#ifdef GLP_SOURCE_DIR
  if (holdsData(GLP_SOURCE_DIR)) return GLP_SOURCE_DIR;
#endif
  return "";
}

}  // namespace glp
