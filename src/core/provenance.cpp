#include "core/provenance.hpp"

#include <unistd.h>

#include <ctime>

#include "core/shell_word.hpp"

#ifndef GLP_TOOL_VERSION
#define GLP_TOOL_VERSION "unknown"
#endif

namespace glp {
namespace {
std::string& storedCommandLine() {
  static std::string line;
  return line;
}
}  // namespace

std::string toolVersion() { return GLP_TOOL_VERSION; }

const std::string& commandLine() { return storedCommandLine(); }

void setCommandLine(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) line += (i ? " " : "") + shellWord(argv[i]);
  storedCommandLine() = line;
}

std::string utcTimestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

}  // namespace glp
